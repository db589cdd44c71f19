"""`mrbench run`, in the order a command meets it: `precheck` (every job composed and
checked before Hydra starts), `help`, `app` (the Hydra application), `job` (one trial into
its folder), `progress` (the progress line and the sweep's table) and `stop` (SIGTERM and
Ctrl-C). `hydra_internals` wraps the parts of Hydra that are not its public API."""
