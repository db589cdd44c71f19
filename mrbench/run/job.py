"""One trial into its run folder: skip it when complete, resume it from its checkpoint,
checkpoint, tables, recording, progress and the matmul peak (`run.peak_every`) as it runs, and a
result line whatever happens."""

from __future__ import annotations

import signal
import sys
import threading
import time
import traceback
import uuid
from typing import Any, Final

import pandas as pd
from omegaconf import DictConfig

from mrbench.config import ConfigError
from mrbench.machine import choose_precision, cpu_info
from mrbench.machine.peak import PeakProbe, peak_dtypes
from mrbench.run.progress import Progress
from mrbench.run.stop import Interrupt, handle, leave_if_a_worker
from mrbench.store.code import CodeMismatch
from mrbench.store.runs import (
    Busy,
    CheckpointError,
    ConfigMismatch,
    MetaError,
    TrialFolder,
    now,
    trial_dir,
)
from mrbench.trial import loop as trial_lib
from mrbench.view.record import Recorder

# Seconds a checkpoint written on SIGTERM may take: docker stop waits 10 s before SIGKILL,
# SLURM's KillWait and Kubernetes' grace period 30 s.
STOP_WRITE_S: Final = 10


class StopAt(Exception):  # a planned stop, not an error
    """`run.stop_at` reached: the trial is checkpointed there, to resume later."""


class StoreHook(trial_lib.Hook):
    """Checkpoints, tables, the recording and the peak samples into the trial folder; progress
    on the terminal."""

    def __init__(
        self,
        folder: TrialFolder,
        cfg: DictConfig,
        progress: Progress,
        recorder: Recorder | None,
        probe: PeakProbe | None = None,
    ) -> None:
        self.folder, self.cfg, self.progress, self.recorder = folder, cfg, progress, recorder
        self.probe = probe
        self.interrupt = Interrupt()  # `execute` makes it the SIGTERM and SIGINT handler
        self.interrupt.defer = True  # a signal stops the trial at its step's end (on_step_end)
        self.saved_at, self.write_s = 0, 0.0  # the newest checkpoint's step and its write

    def on_stage(self, trial: trial_lib.Trial) -> None:
        if self.recorder is not None and trial.stage_step == 0:  # not again on a resume
            self.recorder.on_stage(
                trial.env_step, list(trial.stage.present), trial.obs, trial.infos
            )

    def on_step(self, trial: trial_lib.Trial, actions: dict, infos: dict) -> None:
        self.progress.update(trial.env_step)
        if self.probe is not None and trial.env_step % self.probe.every == 0:
            self.probe()
        if self.recorder is not None:
            self.recorder.on_step(trial.env_step, list(trial.stage.present), trial.obs, infos)

    def on_window(self, trial: trial_lib.Trial, row: dict) -> None:
        if self.recorder is not None:
            self.recorder.on_window(trial.env_step, row)

    def on_evaluate(self, trial: trial_lib.Trial) -> None:
        self.interrupt.defer = False  # a signal now stops the trial at once, unsaved

    def on_eval(self, trial: trial_lib.Trial, rows: list, trace: Any) -> None:
        self.interrupt.defer = True
        self.progress.evaluated()
        if trace is not None:
            self.folder.write_trace(trial.evaluations - 1, trace)
            if self.recorder is not None:
                self.recorder.on_eval(trial.evaluations - 1, trace)

    def on_checkpoint(self, trial: trial_lib.Trial) -> None:
        stop = trial.env_step == self.cfg.run.stop_at
        if trial.env_step % self.cfg.run.checkpoint_every and not stop:
            return
        self._save(trial)
        if stop:
            raise StopAt(trial.env_step)
        if self.recorder is not None:
            self.recorder.start(trial.env_step)

    def on_step_end(self, trial: trial_lib.Trial) -> None:
        """A signal noted during the step stops the trial here, checkpointed where the
        write fits in the time a scheduler waits after SIGTERM (STOP_WRITE_S)."""
        signum = self.interrupt.signum
        if signum is None:
            return
        if self.saved_at == trial.env_step:
            said = "its checkpoint is of this step"
        elif self.write_s > STOP_WRITE_S:
            said = (
                f"no checkpoint written (the last took {self.write_s:.0f} s, more than the "
                f"{STOP_WRITE_S} s a scheduler usually waits): it resumes from step "
                f"{self.saved_at:,}"
            )
        else:
            self._save(trial)
            said = f"checkpoint written in {self.write_s:.1f} s"
        print(
            f"mrbench: {self.progress.name}: stopped by signal {signum} at step "
            f"{trial.env_step:,}; {said}; the same command resumes it",
            file=sys.stderr,
        )
        raise KeyboardInterrupt(f"signal {signum}")

    def _save(self, trial: trial_lib.Trial) -> None:
        """The checkpoint, the tables and meta.json's progress, timed."""
        started = time.monotonic()
        if self.recorder is not None:
            self.recorder.close()  # the part up to here is on disk before the checkpoint is
        self.folder.save_checkpoint(trial.state_dict(), trial.env_step)
        self.folder.write_tables(trial.train_rows, trial.eval_rows)
        self.folder.write_meta(steps_done=trial.env_step, **self.peaks())
        self.saved_at, self.write_s = trial.env_step, time.monotonic() - started

    def peaks(self) -> dict[str, Any]:
        """meta.json's record of the matmul peak sampled during the trial (`run.peak_every`):
        the floor at the speed the machine had while this trial ran."""
        if self.probe is None:
            return {}
        return {
            "peak_gflops": self.probe.peaks(),
            "peak_samples": self.probe.samples,
            "peak_probe_s": self.probe.seconds,
            "peak_threads": int(self.cfg.threads),
        }


def _probe(cfg: DictConfig, meta: dict[str, Any], precision: str) -> PeakProbe | None:
    """The trial's peak sampler, carrying on a resumed trial's earlier samples."""
    every = int(cfg.run.peak_every)
    if not every:
        return None
    probe = PeakProbe(peak_dtypes(precision), str(cfg.device), every)
    for name, before in (meta.get("peak_samples") or {}).items():
        if name in probe.samples:
            probe.samples[name] = [float(x) for x in before]
    probe.seconds = float(meta.get("peak_probe_s") or 0.0)
    return probe


def _hook(cfg: DictConfig, folder: TrialFolder, state: dict | None, total: int) -> StoreHook:
    """What the loop reports to as it runs: the progress line, the recording (resumed
    where the checkpoint left it) and the matmul peak probe, in the precision chosen here."""
    name = folder.path.relative_to(cfg.run.dir).as_posix()
    start = (state or {}).get("env_step", 0)
    precision, reason = choose_precision(str(cfg.agent.precision), str(cfg.device), cpu_info())
    stop = cfg.run.stop_at
    progress = Progress(
        name,
        total if stop is None else min(total, stop),
        float(cfg.run.progress_every),
        start,
        trial_lib.update_schedule(cfg),
        trial_lib.evaluation_steps(cfg),
        f"precision {precision} ({reason})",
    )
    recorder = None
    if cfg.run.record_every:
        trial_id = str(uuid.uuid5(uuid.NAMESPACE_URL, f"mrbench/{name}"))  # resume: same
        recorder = Recorder(folder.path, cfg, trial_id)
        recorder.start(start)
    probe = _probe(cfg, folder.meta() if state else {}, precision)
    hook = StoreHook(folder, cfg, progress, recorder, probe)
    hook.saved_at = start
    return hook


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
            folder.clear_leftovers()
            if cfg.run.fresh:
                folder.clear()
            if folder.meta().get("status") == "complete":
                return _summary(folder, result | {"status": "skipped"})
            stop = cfg.run.stop_at
            if stop is not None and folder.resume_step() >= stop:
                return result | {"status": "skipped", "error": f"at step {stop:,} (run.stop_at)"}
            folder.write_config(cfg, overrides)
            state = folder.load_checkpoint(warn=_warn)
            total = trial_lib.total_steps(cfg)
            folder.start_meta(cfg, total)
            hook: StoreHook | None = None
            previous: dict = {}
            try:  # any error from here on, before the loop or in it, fails the trial
                hook = _hook(cfg, folder, state, total)
                main_thread = threading.current_thread() is threading.main_thread()
                signums = (signal.SIGTERM, signal.SIGINT) if main_thread else ()
                previous = handle(signums, hook.interrupt)
                outcome = trial_lib.run(cfg, hook, resume=state)
            except StopAt as stopped:
                folder.write_meta(status="stopped", ended=now())
                return result | {
                    "status": "stopped",
                    "error": f"at step {stopped.args[0]:,} (run.stop_at); run it again "
                    "without run.stop_at to go on",
                    "wall_s": time.monotonic() - started,
                }
            except Exception as err:
                error = f"{type(err).__name__}: {err}".splitlines()[0]
                folder.write_meta(
                    status="failed", ended=now(), error=error, traceback=traceback.format_exc()
                )
                return result | {"error": error, "wall_s": time.monotonic() - started}
            except KeyboardInterrupt:
                folder.write_meta(status="interrupted", ended=now())
                leave_if_a_worker(hook.interrupt.signum if hook is not None else None)
                raise
            finally:
                for signum, handler in previous.items():
                    signal.signal(signum, handler)
            folder.write_tables(outcome.train.to_dict("records"), outcome.evals.to_dict("records"))
            folder.finish(outcome.learners)
            if hook.recorder is not None:
                hook.recorder.finish()
            folder.write_meta(status="complete", ended=now(), steps_done=total, **hook.peaks())
            if hook.interrupt.signum is not None:  # it came after the last step: stop the run
                leave_if_a_worker(hook.interrupt.signum)
                raise KeyboardInterrupt(f"signal {hook.interrupt.signum}")
            return _summary(
                folder, result | {"status": "complete", "wall_s": time.monotonic() - started}
            )
    except Busy as err:
        return result | {"status": "busy", "error": str(err)}
    except (ConfigMismatch, CodeMismatch, ConfigError, MetaError) as err:
        return result | {"status": "refused", "error": str(err)}
    except OSError as err:  # the folder cannot be made or written
        return result | {"error": f"{type(err).__name__}: {err}"}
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
