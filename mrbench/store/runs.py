"""The run store: one folder per trial, named from its config, written atomically, resumable.

    runs/<experiment>/<condition>/seed=<k>/
        config.yaml  overrides.yaml  meta.json  train.csv  eval.csv  checkpoints/

A folder is locked while a process writes it. A complete trial is skipped; an interrupted
one resumes from its newest readable checkpoint and ends bit-identical to an uninterrupted
one; a folder whose stored config differs from the new one is refused.
"""

from __future__ import annotations

import contextlib
import csv
import datetime as dt
import fcntl
import io
import json
import os
import platform
import socket
import tempfile
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path
from typing import Any, Final

import numpy as np
from omegaconf import DictConfig, OmegaConf

from mrbench.config.schema import PREDATES
from mrbench.machine import choose_precision, cpu_info
from mrbench.store.code import identity, resume_segments

CHECKPOINTS_KEPT: Final[int] = 2
_UMASK: Final[int] = os.umask(0o022)
os.umask(_UMASK)
PACKAGES: Final = ("mrbench", "torch", "pybullet", "numpy", "pandas", "hydra-core", "rerun-sdk")
NOT_CONDITION: Final = ("seed", "experiment", "run.", "hydra.", "hydra/")  # override prefixes


class Busy(RuntimeError):
    """Another process holds the trial folder's lock."""


class ConfigMismatch(ValueError):
    """The folder holds a trial of another config."""


class MetaError(ValueError):
    """A trial folder's meta.json exists but cannot be read: never guess what it held."""


class CheckpointError(RuntimeError):
    """No checkpoint of the folder can be read."""


# --- names -----------------------------------------------------------------------------


def condition_name(overrides: list[str], curriculum: str) -> str:
    """The condition from the non-seed choices: `curriculum=<name>` plus every other
    override a user gave (sorted), e.g. `arena=oval,curriculum=none,robots=equal`."""
    items = {"curriculum": f"curriculum={curriculum}"}
    for item in overrides:  # a key given twice: the last one counts, as in Hydra
        key = item.lstrip("+~").split("=", 1)[0]
        if key == "curriculum" or any(key.startswith(p) for p in NOT_CONDITION):
            continue
        items[key] = item.lstrip("+").replace("/", "_").replace(" ", "")
    return ",".join(sorted(items.values()))


def trial_dir(cfg: DictConfig, overrides: list[str]) -> Path:
    """The trial's folder: a pure function of its config and overrides."""
    condition = condition_name(overrides, str(cfg.curriculum.name))
    return Path(cfg.run.dir) / str(cfg.run.experiment) / condition / f"seed={cfg.seed}"


def stored_config(cfg: DictConfig) -> dict[str, Any]:
    """What must match for a folder to go on: the resolved config without `run`."""
    data = OmegaConf.to_container(cfg, resolve=True)
    assert isinstance(data, dict)
    data.pop("run", None)
    data.pop("hydra", None)
    return data


RETEST_DIR: Final = "retest"  # a trial folder's `mrbench retest` tables
RECORDING: Final = "recording.rrd"  # a trial folder's rerun recording (mrbench/view/record.py)
TRACES: Final = "trajectories"  # a trial folder's traced evaluations, one eval-<k>.npz each
AS_RUN: Final = "as-run"  # the table of a retest without overrides


# What a trial writes into its folder, by name: all `TrialFolder.clear` removes.
OWN_FILES: Final = (
    "config.yaml",
    "overrides.yaml",
    "meta.json",
    "train.csv",
    "eval.csv",
    RECORDING,
)
OWN_FOLDERS: Final = {
    "checkpoints": "*.pt",
    TRACES: "eval-*.npz",
    "recording.parts": "part-*.rrd",
    RETEST_DIR: "*.csv",
}


def trace_path(folder: Path, k: int) -> Path:
    """Where a trial folder keeps traced evaluation k."""
    return folder / TRACES / f"eval-{k:04d}.npz"


def traced(folder: Path) -> dict[int, Path]:
    """A trial folder's traced evaluations by number, in order."""
    return {int(p.stem.split("-")[1]): p for p in sorted((folder / TRACES).glob("eval-*.npz"))}


def retest_name(overrides: list[str]) -> str:
    """The file stem of a retest's table: its overrides, sorted, or `as-run`."""
    return ",".join(sorted(overrides)) or AS_RUN


def upgrade(config: Any) -> Any:
    """A stored config as the schema reads it now: each key the schema gained after the
    trial ran gets the value that keeps what it computed (`config.schema.PREDATES`; a
    stage's key goes into every stage), so its folder still resumes and pools with newer
    trials."""
    if not isinstance(config, dict):
        return config
    for dotted, value in PREDATES.items():
        *path, key = dotted.split(".")
        nodes = [config]
        for part in path:
            nodes = [n.get(part) for n in nodes if isinstance(n, dict)]
            nodes = [x for n in nodes for x in (n if isinstance(n, list) else [n])]
        for node in nodes:
            if isinstance(node, dict):
                node.setdefault(key, value)
    return config


def config_diff(old: Any, new: Any, prefix: str = "") -> list[str]:
    """Dotted keys whose values differ between two plain config trees."""
    if isinstance(old, dict) and isinstance(new, dict):
        keys = sorted(set(old) | set(new), key=str)
        return [d for k in keys for d in config_diff(old.get(k), new.get(k), f"{prefix}{k}.")]
    return [] if old == new else [prefix.rstrip(".")]


# --- files -----------------------------------------------------------------------------


def atomic_write(path: Path, data: bytes | str) -> None:
    """Write a whole file or nothing: a temp file in the same folder, then rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode() if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~_UMASK)  # mkstemp makes 0600; keep the user's usual mode
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def to_tensors(obj: Any) -> Any:
    """numpy arrays → tagged tensors, so `torch.load(weights_only=True)` can read them."""
    import torch  # only where checkpoints are read or written: `ls` stays quick

    if isinstance(obj, np.ndarray):
        return {"__ndarray__": torch.from_numpy(np.ascontiguousarray(obj))}
    if isinstance(obj, torch.Tensor) and obj.untyped_storage().nbytes() > obj.nbytes:
        return obj.clone()  # a learner of a group: save its slice, not the whole stack
    if isinstance(obj, dict):
        return {k: to_tensors(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return type(obj)(to_tensors(v) for v in obj)
    return obj


def from_tensors(obj: Any) -> Any:
    """The inverse of `to_tensors`."""

    if isinstance(obj, dict):
        if obj.keys() == {"__ndarray__"}:
            return obj["__ndarray__"].numpy()
        return {k: from_tensors(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return type(obj)(from_tensors(v) for v in obj)
    return obj


def _versions() -> dict[str, str]:
    out = {}
    for name in PACKAGES:
        with contextlib.suppress(metadata.PackageNotFoundError):
            out[name] = metadata.version(name)
    return out


def now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


# --- one trial folder ------------------------------------------------------------------


class TrialFolder:
    """Reads and writes one trial's folder; every write is atomic."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.checkpoints = self.path / "checkpoints"

    # metadata
    def meta(self) -> dict[str, Any]:
        """The folder's meta.json ({} where there is none); `MetaError` if unreadable."""
        path = self.path / "meta.json"
        try:
            meta = json.loads(path.read_text())
        except FileNotFoundError:
            held = [n for n in ("train.csv", "eval.csv") if (self.path / n).is_file()]
            held += [str(p.relative_to(self.path)) for p in sorted(self.checkpoints.glob("*.pt"))]
            if held:  # a trial ran here: going on would train it again from scratch
                raise MetaError(
                    f"{path} is missing, but the folder holds a trial's {', '.join(held)}; "
                    "restore meta.json, or add run.fresh=true to start the trial over"
                ) from None
            return {}
        except (OSError, ValueError) as err:
            raise MetaError(
                f"{path} cannot be read ({type(err).__name__}: {str(err).splitlines()[0]}); "
                "repair it, or add run.fresh=true to start the trial over"
            ) from None
        if not isinstance(meta, dict):
            raise MetaError(
                f"{path} is not a JSON object; repair it, or add run.fresh=true to start over"
            )
        return meta

    def live(self) -> bool:
        """Whether a process holds the folder's lock now (a trial is being written)."""
        if not (self.path / ".lock").is_file():
            return False
        try:
            with open(self.path / ".lock", "a+") as handle:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
                fcntl.flock(handle, fcntl.LOCK_UN)
        except BlockingIOError:
            return True
        except OSError:
            return False
        return False

    def clear_leftovers(self) -> list[Path]:
        """Remove the temporary files of writes killed half way (a checkpoint's is three
        replay memories, GBs); call it holding the lock. The paths removed."""
        left = sorted(self.path.glob(".*.tmp")) + sorted(self.checkpoints.glob(".*.tmp"))
        for path in left:
            with contextlib.suppress(FileNotFoundError):
                path.unlink()
        return left

    def resume_step(self) -> int:
        """The step a resumed trial would start from: its newest checkpoint's."""
        files = self._checkpoint_files()
        return int(files[-1].stem.split("-")[1]) if files else 0

    def write_meta(self, **changes: Any) -> dict[str, Any]:
        meta = self.meta() | changes
        atomic_write(self.path / "meta.json", json.dumps(meta, indent=2, sort_keys=True) + "\n")
        return meta

    def start_meta(self, cfg: DictConfig, total_steps: int) -> None:
        """meta.json at a trial's start or resume; a resume with other precision or other
        code is refused (`run.other_code=true` goes on and records the code's segments)."""
        precision, reason = choose_precision(str(cfg.agent.precision), str(cfg.device), cpu_info())
        git = identity()
        segments = resume_segments(
            self.meta(), git, self.resume_step(), bool(cfg.run.other_code), str(self.path)
        )
        before = self.meta().get("precision")
        if before is not None and before != precision and self.meta().get("steps_done"):
            raise ConfigMismatch(
                f"{self.path} was trained in {before} up to step {self.meta()['steps_done']:,}; "
                f"agent.precision={cfg.agent.precision} takes {precision} here ({reason}): "
                f"resume it where that takes {before}, or add run.fresh=true to start over"
            )
        self.write_meta(
            status="running",
            started=self.meta().get("started", now()),
            resumed=now() if self.meta() else None,
            ended=None,
            error=None,
            steps_done=self.meta().get("steps_done", 0),
            steps_total=total_steps,
            git=git,
            **({"segments": segments} if segments else {}),
            versions=_versions(),
            host=socket.gethostname(),
            cpu=cpu_info(),
            precision=precision,
            precision_reason=reason,
            python=platform.python_version(),
            threads=int(cfg.threads),
            device=str(cfg.device),
            pid=os.getpid(),
        )

    # config
    def stored(self) -> dict[str, Any] | None:
        try:
            return upgrade(OmegaConf.to_container(OmegaConf.load(self.path / "config.yaml")))
        except FileNotFoundError:
            return None

    def check_config(self, cfg: DictConfig) -> None:
        old = self.stored()
        if old is None:
            return
        diff = config_diff(old, stored_config(cfg))
        if diff:
            raise ConfigMismatch(
                f"{self.path} holds a trial of another config (differs in {', '.join(diff)}); "
                "add run.fresh=true to start it over"
            )

    def write_config(self, cfg: DictConfig, overrides: list[str]) -> None:
        atomic_write(self.path / "config.yaml", OmegaConf.to_yaml(stored_config(cfg)))
        atomic_write(self.path / "overrides.yaml", OmegaConf.to_yaml(OmegaConf.create(overrides)))

    def clear(self) -> None:
        """Start over: remove what an earlier trial (and `mrbench retest` of its networks)
        wrote, and nothing else: a user's own files in the folder stay (the lock too)."""
        self.clear_leftovers()
        for name in OWN_FILES:
            with contextlib.suppress(FileNotFoundError):
                (self.path / name).unlink()
        for folder, pattern in OWN_FOLDERS.items():
            where = self.path / folder
            for path in sorted(where.glob(pattern)) if where.is_dir() else []:
                if path.is_file():
                    path.unlink()
            with contextlib.suppress(OSError):  # kept where a user's file is left in it
                where.rmdir()

    # lock
    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        """Hold the folder's lock for the block; `Busy` if another process holds it."""
        self.path.mkdir(parents=True, exist_ok=True)
        with open(self.path / ".lock", "a+") as handle:
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise Busy(f"{self.path} is being written by another process") from None
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    # tables
    def write_tables(self, train_rows: list[dict], eval_rows: list[dict]) -> None:
        import pandas as pd

        for name, rows in (("train.csv", train_rows), ("eval.csv", eval_rows)):
            atomic_write(self.path / name, pd.DataFrame(rows).to_csv(index=False))

    def write_trace(self, k: int, trace: Any) -> Path:
        """Evaluation k's test runs step by step (poses, ends), for the report's drawings."""
        hits = [
            (j, t, trace.agents.index(a), kind)
            for j, c in enumerate(trace.collisions)
            for t, a, kind in c
        ]
        buffer = io.BytesIO()
        np.savez_compressed(
            buffer,
            agents=np.array(trace.agents),
            steps=trace.steps,
            poses=trace.poses,  # (R, T+1, N, 3) float32, NaN after a run's end
            hit_run=np.array([h[0] for h in hits], np.int64),
            hit_step=np.array([h[1] for h in hits], np.int64),
            hit_agent=np.array([h[2] for h in hits], np.int64),
            hit_kind=np.array([h[3] for h in hits], dtype="U5"),
        )
        path = trace_path(self.path, k)
        atomic_write(path, buffer.getvalue())
        return path

    # checkpoints
    def save_checkpoint(self, state: dict[str, Any], step: int) -> Path:
        """The trial's whole state at `step`; only the newest CHECKPOINTS_KEPT stay."""
        import torch

        buffer = io.BytesIO()
        torch.save(to_tensors(state), buffer)
        path = self.checkpoints / f"ckpt-{step:09d}.pt"
        atomic_write(path, buffer.getvalue())
        for old in self._checkpoint_files()[:-CHECKPOINTS_KEPT]:
            old.unlink()
        return path

    def _checkpoint_files(self) -> list[Path]:
        return sorted(self.checkpoints.glob("ckpt-*.pt")) if self.checkpoints.is_dir() else []

    def load_checkpoint(self, warn: Any = None) -> dict[str, Any] | None:
        """The newest readable checkpoint's state; an unreadable one falls back to the one
        before it (with a warning naming the file); None if there is none at all."""
        import torch  # only where checkpoints are read or written: `ls` stays quick

        files = self._checkpoint_files()
        errors = []
        for path in reversed(files):
            try:
                state = from_tensors(torch.load(path, weights_only=True))
                if not isinstance(state, dict) or "env_step" not in state:
                    raise ValueError("not a trial checkpoint")
            except Exception as err:  # torch raises many kinds for a truncated file
                errors.append(f"{path}: {type(err).__name__}: {str(err).splitlines()[0]}")
                if warn is not None:
                    warn(f"checkpoint {path} cannot be read ({errors[-1]}); trying an older one")
                continue
            return state
        if errors:
            raise CheckpointError("no readable checkpoint: " + "; ".join(errors))
        return None

    def finish(self, learners: dict[str, Any]) -> None:
        """Keep only the final networks (small); the resumable checkpoints go."""
        import torch  # only where checkpoints are read or written: `ls` stays quick

        buffer = io.BytesIO()
        torch.save({a: learner.q.state_dict() for a, learner in learners.items()}, buffer)
        atomic_write(self.checkpoints / "final.pt", buffer.getvalue())
        for old in self._checkpoint_files():
            old.unlink()


# --- the whole store -------------------------------------------------------------------


def trial_folders(runs_dir: Path) -> list[Path]:
    """Every trial folder (…/seed=<k>/ with a meta.json) under runs_dir, sorted."""
    return sorted(m.parent for m in runs_dir.rglob("meta.json") if m.parent.name[:5] == "seed=")


def complete(folder: Path) -> bool:
    """Whether the trial in `folder` ran to its end."""
    return TrialFolder(folder).meta().get("status") == "complete"


def list_trials(runs_dir: Path) -> list[tuple[str, str, str, str, str]]:
    """(trial, status, steps, last evaluation, age) of every trial folder under runs_dir."""
    rows = []
    for meta_path in sorted(Path(runs_dir).rglob("meta.json")):
        folder = TrialFolder(meta_path.parent)
        try:
            meta = folder.meta()
        except MetaError:
            meta = {"status": "unreadable meta.json"}
        status = str(meta.get("status", "?"))
        if status == "running" and not folder.live():
            status = "interrupted"  # killed: no process holds its lock
        if status in ("interrupted", "stopped"):
            status += f" (resumes at step {folder.resume_step():,})"
        last = "-"
        with contextlib.suppress(FileNotFoundError, KeyError, ValueError):
            with open(folder.path / "eval.csv", newline="") as f:
                table = list(csv.DictReader(f))  # the csv module: no pandas for `ls`
            k = max(int(r["eval"]) for r in table)
            steps = [float(r["steps"]) for r in table if int(r["eval"]) == k]
            last = f"#{k}: {sum(steps) / len(steps):.1f}"
        stamp = meta.get("ended") or meta.get("resumed") or meta.get("started")
        age = "-"
        if stamp:
            seconds = (dt.datetime.now(dt.UTC) - dt.datetime.fromisoformat(stamp)).total_seconds()
            age = _age(seconds)
        steps = f"{meta.get('steps_done', 0):,}/{meta.get('steps_total', 0):,}"
        name = meta_path.parent.relative_to(runs_dir).as_posix()
        rows.append((name, status, steps, last, age))
    return rows


def _age(seconds: float) -> str:
    for unit, size in (("d", 86400), ("h", 3600), ("m", 60)):
        if seconds >= size:
            return f"{seconds / size:.0f}{unit}"
    return f"{seconds:.0f}s"
