"""Before Hydra starts: every trial a `mrbench run` command would launch, composed and
checked, so bad input is one line and exit code 2 before anything is written under runs/.

The command line is read by Hydra's own argument parser and its sweeps are expanded by
Hydra's own basic sweeper (`hydra_internals.sweep_jobs`), so the check sees the jobs
Hydra will launch. Light on purpose: no torch, no simulator, no recorder.
"""

from __future__ import annotations

import argparse
import importlib.resources
import os
import tempfile
from pathlib import Path
from typing import Any, NamedTuple

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.types import RunMode

from mrbench.config import compose
from mrbench.errors import ConfigError
from mrbench.run.hydra_internals import args_parser, sweep_jobs
from mrbench.store.runs import MetaError, TrialFolder, trial_dir


class Args(NamedTuple):
    """A `mrbench run` command line as Hydra's own argument parser reads it."""

    overrides: list[str]
    multirun: bool
    runs: bool  # False for --help, --cfg, --info, …: nothing is trained


def split_args(args: list[str]) -> Args:
    """Parse with Hydra's parser (`hydra_internals.args_parser`, what `@hydra.main`
    uses); an unknown flag is a ConfigError naming it, not a misread override."""
    parser = args_parser()
    parser.exit_on_error = False
    try:
        ns, unknown = parser.parse_known_intermixed_args(args)
    except argparse.ArgumentError as err:
        raise ConfigError(f"{err}; see `mrbench run --help`") from None
    if unknown:
        raise ConfigError(
            f"unknown option {unknown[0]}; Hydra's flags: {', '.join(_flags(parser))}"
        )
    quiet = ns.help or ns.hydra_help or ns.cfg or ns.info or ns.shell_completion
    overrides = list(ns.overrides)
    if ns.config_dir:  # Hydra adds it to the search path; the checks compose as Hydra will
        folder = Path(ns.config_dir).expanduser().absolute()
        if not folder.is_dir():
            raise ConfigError(f"--config-dir {ns.config_dir}: no such folder")
        overrides = _with_search_path(overrides, folder)
    _check_search_path(overrides)
    return Args(overrides, bool(ns.multirun), not quiet)


def hydra_order(args: list[str]) -> list[str]:
    """`args` with Hydra's flags first and the overrides after them: `@hydra.main`'s parser
    takes overrides only in one run (`A --config-dir D B` would leave B unrecognised)."""
    parser = args_parser()
    parser.exit_on_error = False
    ns, _ = parser.parse_known_intermixed_args(args)
    overrides = list(ns.overrides)
    flags, left = [], list(overrides)
    for a in args:
        if left and a == left[0]:
            left.pop(0)
        else:
            flags.append(a)
    return [*flags, *overrides]


def _with_search_path(overrides: list[str], folder: Path) -> list[str]:
    """`overrides` with `folder` in `hydra.searchpath` (first, as `--config-dir` puts it)."""
    for n, item in enumerate(overrides):
        key, sep, value = item.partition("=")
        if key.lstrip("+") == "hydra.searchpath" and sep:
            rest = value.strip().strip("[]")
            joined = f"file://{folder}" + (f",{rest}" if rest else "")
            return [*overrides[:n], f"hydra.searchpath=[{joined}]", *overrides[n + 1 :]]
    return [*overrides, f"hydra.searchpath=[file://{folder}]"]


def _check_search_path(overrides: list[str]) -> None:
    """Each entry of a `hydra.searchpath=[…]` override is there: a `file://` (or plain)
    folder, a `pkg://` importable package (Hydra itself only warns, and trains with the
    defaults)."""
    for item in overrides:
        key, sep, value = item.partition("=")
        if key.lstrip("+") != "hydra.searchpath" or not sep:
            continue
        for entry in value.strip().strip("[]").split(","):
            entry = entry.strip().strip("'\"")
            scheme, colon, where = entry.partition("://")
            if not colon:
                scheme, where = "file", entry
            if scheme == "file" and not Path(where).expanduser().is_dir():
                raise ConfigError(f"hydra.searchpath: {entry}: no such folder")
            if scheme == "pkg" and not _package(where):
                raise ConfigError(
                    f"hydra.searchpath: {entry}: no such package (importable, with an __init__.py)"
                )
            if scheme not in ("file", "pkg"):
                raise ConfigError(
                    f"hydra.searchpath: {entry}: allowed: file://FOLDER or pkg://PACKAGE"
                )


def _package(name: str) -> bool:
    """Whether `name` is a package Hydra can search: importable, with an `__init__.py`
    (Hydra's own test, importlib_resources_config_source.py)."""
    try:
        files = importlib.resources.files(name.replace("/", ".").rstrip("."))
        return any(f.name == "__init__.py" and f.is_file() for f in files.iterdir())
    except (ImportError, ValueError, TypeError, OSError):
        return False


def _flags(parser: argparse.ArgumentParser) -> list[str]:
    return [max(a.option_strings, key=len) for a in parser._actions if a.option_strings]


def expand(overrides: list[str], multirun: bool) -> list[list[str]]:
    """The override list of each job Hydra's basic sweeper would launch."""
    parser = OverridesParser.create()
    parsed = _parse(parser, overrides)
    head = compose(_first_values(parsed), hydra=True)
    multirun = multirun or head.hydra.mode == RunMode.MULTIRUN
    if not multirun:
        if any(o.is_sweep_override() for o in parsed):
            raise ConfigError(f"a sweep ({', '.join(overrides)}) needs -m (--multirun)")
        return [overrides]
    params = head.hydra.sweeper.params or {}
    items = [f"{k}={v}" for k, v in params.items()] + overrides  # as BasicSweeper joins them
    jobs = sweep_jobs(parser.parse_overrides(items))
    return [list(job) for job in jobs]


def first_job(overrides: list[str]) -> list[str]:
    """`overrides` with each sweep (`seed=0,1`) at its first value: the first job's."""
    return _first_values(_parse(OverridesParser.create(), overrides))


def _first_values(parsed: list[Any]) -> list[str]:
    return [
        f"{o.get_key_element()}={next(iter(o.sweep_string_iterator()))}"
        if o.is_sweep_override()
        else o.input_line
        for o in parsed
    ]


def _parse(parser: OverridesParser, overrides: list[str]) -> list[Any]:
    try:
        return parser.parse_overrides(overrides)
    except Exception as err:  # hydra's parser raises its own exception types
        for item in overrides:  # which one, and how to write it
            key, sep, value = item.partition("=")
            try:
                parser.parse_overrides([item])
            except Exception:  # the same parser's error, now for this one item
                if sep and not value.startswith(("'", '"', "[", "{")):
                    raise ConfigError(
                        f"{item}: Hydra cannot read this value unquoted; quote it: "
                        f"'{key}=\"{value}\"'"
                    ) from None
                break
        raise ConfigError(str(err).splitlines()[0]) from None


def check_args(args: list[str]) -> int:
    """Compose and check every trial; raise ConfigError (or ConfigMismatch) on the first bad one."""
    overrides, multirun, runs = split_args(args)
    if not runs:
        return 0
    jobs = expand(overrides, multirun)
    for job in jobs:
        cfg = compose(job)
        folder = TrialFolder(trial_dir(cfg, task_overrides(job)))
        check_writable(Path(cfg.run.dir))
        if not cfg.run.fresh:
            folder.check_config(cfg)
            try:
                folder.meta()
            except MetaError as err:
                raise ConfigError(str(err)) from None
    return len(jobs)


def check_writable(path: Path) -> None:
    """`run.dir` must be a folder this process can create entries in; proven by making and
    removing an empty temporary folder in its nearest existing ancestor (nothing is left)."""
    ancestor = path.absolute()
    while not ancestor.exists():
        ancestor = ancestor.parent
    why = None if ancestor.is_dir() else f"{ancestor} is not a folder"
    if why is None:
        try:
            os.rmdir(tempfile.mkdtemp(dir=ancestor, prefix=".mrbench-check-"))
        except OSError as err:
            why = f"no folder can be made in {ancestor}: {err.strerror or err}"
    if why:
        raise ConfigError(f"run.dir={path}: cannot write trials there ({why}); a writable folder")


def task_overrides(overrides: list[str]) -> list[str]:
    """The overrides that name a trial (Hydra's own settings do not)."""
    return [o for o in overrides if not o.lstrip("+~").startswith("hydra")]
