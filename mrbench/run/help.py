"""`mrbench run --help` without Hydra's main: the same text, in half the time.

Hydra's `app_help` lists every config group, its own and its plugins' (launchers,
sweepers), for `$APP_CONFIG_GROUPS` and `$HYDRA_CONFIG_GROUPS` before it reads the help
template: ≈ 0.9 s of its 1.7 s here. Our template (`hydra.help` in conf/config.yaml) uses
neither; its `${mrbench_groups:}` lists our groups. So where the template names only
`$FLAGS_HELP` and `$CONFIG`, this module fills it in as `app_help` would; anything else
(another template, `--config-dir`, a config that does not compose) goes to Hydra's help.
A sweep (`-m seed=0,1 --help`), which Hydra's help cannot compose, shows its first job's.
"""

from __future__ import annotations

import string

from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf, flag_override

from mrbench.config import CONF_DIR
from mrbench.run.hydra_internals import args_parser, flags_help
from mrbench.run.precheck import first_job

FILLED = frozenset({"FLAGS_HELP", "CONFIG"})  # the template's $-names this module fills


def run_help(args: list[str]) -> str | None:
    """The text `@hydra.main`'s `--help` prints for `mrbench run ARGS`; None where ARGS do
    not ask for the app's help or Hydra's own `app_help` must answer it."""
    parser = args_parser()
    ns, unknown = parser.parse_known_intermixed_args(args)
    if not ns.help or unknown or ns.config_path or ns.config_dir or ns.config_name:
        return None
    try:
        first = first_job(ns.overrides)  # a sweep's help: its first job's config
        # Hydra's compose API, not mrbench.config.compose: its typed validation rewrites
        # the config Hydra's help prints (the test against Hydra's text fails with it)
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
            cfg = compose(config_name="config", overrides=first, return_hydra_config=True)
        template = string.Template(cfg.hydra.help.template)
        if set(template.get_identifiers()) - FILLED:
            return None
        with flag_override(cfg, ["struct", "readonly"], [False, False]):
            del cfg["hydra"]  # Hydra's get_sanitized_cfg(cfg, "job")
        return template.substitute(
            FLAGS_HELP=flags_help(parser),
            CONFIG=OmegaConf.to_yaml(cfg, resolve=ns.resolve),
        )
    except Exception:
        return None
