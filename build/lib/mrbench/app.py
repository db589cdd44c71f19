"""`mrbench run`: the Hydra application. compose → validate → one trial into its run folder.

`main` is a plain `@hydra.main`, so every Hydra flag works (`-m`, `--cfg job`, `--info`,
`hydra/launcher=…`). Before Hydra starts, `check_args` composes every trial the command
would launch with the compose API, so a bad value or a folder of another config is one
line and exit code 2 before anything is written under runs/.
"""

from __future__ import annotations

import os
import sys
import time
import traceback
import uuid
from itertools import product
from pathlib import Path
from typing import Any

import hydra
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from mrbench import trial as trial_lib
from mrbench.config import CONF_DIR, ConfigError, compose, validate
from mrbench.progress import Progress, append_result
from mrbench.record import Recorder
from mrbench.runs import Busy, CheckpointError, ConfigMismatch, TrialFolder, now, trial_dir

# Hydra flags that take a value (the value is not an override).
_VALUE_FLAGS = {"-c", "--cfg", "-p", "--package", "-cn", "--config-name", "-cp", "--config-path"}
_VALUE_FLAGS |= {"-cd", "--config-dir", "--experimental-rerun"}
_INFO_VALUES = {"all", "config", "defaults", "defaults-tree", "plugins", "searchpath"}
_NO_RUN = {
    "-h",
    "--help",
    "-hh",
    "--hydra-help",
    "--info",
    "--version",
    "--shell-completion",
    "-sc",
}


# --- before Hydra: every trial of the command, composed and checked --------------------


def split_args(args: list[str]) -> tuple[list[str], bool, bool]:
    """(overrides, multirun flag given, the command runs trials at all)."""
    overrides, multirun, runs = [], False, True
    i = 0
    while i < len(args):
        arg = args[i]
        if arg in ("-m", "--multirun"):
            multirun = True
        elif arg in _NO_RUN or arg.startswith("--info=") or arg in ("-c", "--cfg"):
            runs = False
            value = args[i + 1] if i + 1 < len(args) else None
            if arg in ("-c", "--cfg") or (arg == "--info" and value in _INFO_VALUES):
                i += 1
        elif arg in _VALUE_FLAGS:
            i += 1
        elif not arg.startswith("-"):
            overrides.append(arg)
        i += 1
    return overrides, multirun, runs


def expand(overrides: list[str], multirun: bool) -> list[list[str]]:
    """The override list of each job Hydra's basic sweeper would launch."""
    parser = OverridesParser.create()
    try:
        parsed = parser.parse_overrides(overrides)
    except Exception as err:  # hydra's parser raises its own exception types
        raise ConfigError(str(err).splitlines()[0]) from None
    first = [
        f"{o.get_key_element()}={next(iter(o.sweep_string_iterator()))}"
        if o.is_sweep_override()
        else o.input_line
        for o in parsed
    ]
    head = compose(first, hydra=True)
    multirun = multirun or head.hydra.mode == RunMode.MULTIRUN
    if not multirun:
        if any(o.is_sweep_override() for o in parsed):
            raise ConfigError(f"a sweep ({', '.join(overrides)}) needs -m (--multirun)")
        return [overrides]
    params = head.hydra.sweeper.params or {}
    items = [f"{k}={v}" for k, v in params.items()] + overrides
    by_key: dict[str, list[str]] = {}
    for o in parser.parse_overrides(items):
        key = o.get_key_element()
        if o.is_sweep_override():
            by_key[key] = [f"{key}={v}" for v in o.sweep_string_iterator()]
        else:
            by_key[key] = [o.input_line]
    return [list(job) for job in product(*by_key.values())]


def check_args(args: list[str]) -> int:
    """Compose and check every trial; raise ConfigError (or ConfigMismatch) on the first bad one."""
    overrides, multirun, runs = split_args(args)
    if not runs:
        return 0
    jobs = expand(overrides, multirun)
    for job in jobs:
        cfg = compose(job)
        if not cfg.run.fresh:
            TrialFolder(trial_dir(cfg, _task_overrides(job))).check_config(cfg)
    return len(jobs)


def _task_overrides(overrides: list[str]) -> list[str]:
    return [o for o in overrides if not o.lstrip("+~").startswith("hydra")]


# --- inside Hydra: one trial ------------------------------------------------------------


class StoreHook(trial_lib.Hook):
    """Checkpoints, tables and the recording into the trial folder; progress on the terminal."""

    def __init__(
        self, folder: TrialFolder, cfg: DictConfig, progress: Progress, recorder: Recorder | None
    ) -> None:
        self.folder, self.cfg, self.progress, self.recorder = folder, cfg, progress, recorder

    def on_step(self, trial: trial_lib.Trial, actions: dict, infos: dict) -> None:
        self.progress.update(trial.env_step)
        if self.recorder is not None:
            self.recorder.on_step(trial.env_step, list(trial.stage.present), trial.obs, infos)

    def on_window(self, trial: trial_lib.Trial, row: dict) -> None:
        if self.recorder is not None:
            self.recorder.on_window(trial.env_step, row)

    def on_eval(self, trial: trial_lib.Trial, rows: list, trace: Any) -> None:
        if trace is not None:
            self.folder.write_trace(trial.evaluations - 1, trace)
            if self.recorder is not None:
                self.recorder.on_eval(trial.evaluations - 1, trace)

    def on_checkpoint(self, trial: trial_lib.Trial) -> None:
        if trial.env_step % self.cfg.run.checkpoint_every:
            return
        if self.recorder is not None:
            self.recorder.close()  # the part up to here is on disk before the checkpoint is
        self.folder.save_checkpoint(trial.state_dict(), trial.env_step)
        self.folder.write_tables(trial.train_rows, trial.eval_rows)
        self.folder.write_meta(steps_done=trial.env_step)
        if self.recorder is not None:
            self.recorder.start(trial.env_step)


def execute(cfg: DictConfig, overrides: list[str]) -> dict[str, Any]:
    """Run (or skip, or resume) the trial of `cfg` in its folder; never raises for the
    trial's own failure: the result says `complete`, `skipped`, `busy`, `failed` or `refused`."""
    folder = TrialFolder(trial_dir(cfg, overrides))
    result: dict[str, Any] = {"trial": str(folder.path), "status": "failed"}
    started = time.monotonic()
    try:
        if not cfg.run.fresh:
            folder.check_config(cfg)
        with folder.lock():
            if cfg.run.fresh:
                folder.clear()
            if folder.meta().get("status") == "complete":
                return _summary(folder, result | {"status": "skipped"})
            folder.write_config(cfg, overrides)
            state = folder.load_checkpoint(warn=_warn)
            total = trial_lib.total_steps(cfg)
            folder.start_meta(cfg, total)
            name = folder.path.relative_to(cfg.run.dir).as_posix()
            progress = Progress(
                name, total, float(cfg.run.progress_every), (state or {}).get("env_step", 0)
            )
            recorder = None
            if cfg.run.record_every:
                trial_id = str(uuid.uuid5(uuid.NAMESPACE_URL, f"mrbench/{name}"))  # same on resume
                recorder = Recorder(folder.path, cfg, trial_id)
                recorder.start((state or {}).get("env_step", 0))
            hook = StoreHook(folder, cfg, progress, recorder)
            try:
                outcome = trial_lib.run(cfg, hook, resume=state)
            except Exception as err:
                error = f"{type(err).__name__}: {err}".splitlines()[0]
                folder.write_meta(
                    status="failed", ended=now(), error=error, traceback=traceback.format_exc()
                )
                return result | {"error": error, "wall_s": time.monotonic() - started}
            except KeyboardInterrupt:
                folder.write_meta(status="interrupted", ended=now())
                raise
            folder.write_tables(outcome.train.to_dict("records"), outcome.evals.to_dict("records"))
            folder.finish(outcome.learners)
            if recorder is not None:
                recorder.finish()
            folder.write_meta(status="complete", ended=now(), steps_done=total)
            return _summary(
                folder, result | {"status": "complete", "wall_s": time.monotonic() - started}
            )
    except Busy as err:
        return result | {"status": "busy", "error": str(err)}
    except (ConfigMismatch, ConfigError) as err:
        return result | {"status": "refused", "error": str(err)}
    except CheckpointError as err:
        folder.write_meta(status="failed", ended=now(), error=str(err))
        return result | {"error": f"{err} (add run.fresh=true to start over)"}


def _summary(folder: TrialFolder, result: dict[str, Any]) -> dict[str, Any]:
    """Add the final mean test-run steps and the last window's collisions from the CSVs."""
    try:
        evals = pd.read_csv(folder.path / "eval.csv")
        train = pd.read_csv(folder.path / "train.csv")
    except (FileNotFoundError, pd.errors.EmptyDataError):
        return result
    if len(evals):
        result["final_test_steps"] = float(
            evals[evals["eval"] == evals["eval"].max()]["steps"].mean()
        )
    if len(train):
        result["last_collisions"] = int(train.iloc[-1]["wall"] + train.iloc[-1]["robot"])
    return result


def _warn(message: str) -> None:
    print(f"mrbench: warning: {message}", file=sys.stderr)


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def main(cfg: DictConfig) -> None:
    hc = HydraConfig.get()
    if os.getcwd() != hc.runtime.cwd:  # a remote worker (ray, submitit): paths are relative
        os.chdir(hc.runtime.cwd)
    overrides = _task_overrides(list(hc.overrides.task))
    results = Path(hc.sweep.dir if hc.mode == RunMode.MULTIRUN else hc.run.dir)
    try:
        cfg = validate(cfg)
    except ConfigError as err:
        append_result(
            results, {"trial": " ".join(overrides), "status": "refused", "error": str(err)}
        )
        return
    OmegaConf.set_readonly(cfg, True)
    append_result(results, execute(cfg, overrides))
