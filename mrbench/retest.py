"""Test a finished trial's final networks again under a changed test protocol.

`mrbench retest RUNS_DIR test.heading=counterclockwise` reruns evaluations 0 … n − 1 (the
starts, jitters and noise of the trial's own first evaluations: `evaluate.eval_seed`) with
every robot present, greedy with the networks of `checkpoints/final.pt`, and writes one row
per test run to `retest/<overrides>.csv` in the trial's folder, which `mrbench archive`
keeps and the report compares. Only `test.*` keys may change: with any other, the networks
would no longer be the trial's own under another test. Without overrides it tests the
trial's protocol again (`retest/as-run.csv`), the baseline the others are compared with.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from omegaconf import DictConfig, OmegaConf

from mrbench.config import TestCfg, validate
from mrbench.errors import ConfigError
from mrbench.store.runs import (
    RETEST_DIR,
    atomic_write,
    complete,
    retest_name,
    trial_folders,
    upgrade,
)


def retest_config(folder: Path, overrides: list[str]) -> DictConfig:
    """The config a trial folder stored, with `test.*` overrides applied and validated."""
    keys = set(TestCfg.__dataclass_fields__)
    for item in overrides:
        key, sep, _ = item.partition("=")
        section, _, name = key.partition(".")
        if not sep or section != "test" or name not in keys:
            raise ConfigError(
                f"retest: override {item!r} is not allowed: only test.KEY=VALUE with KEY "
                f"one of {', '.join(sorted(keys))} (the test protocol of a trained trial)"
            )
    stored = upgrade(yaml.safe_load((folder / "config.yaml").read_text()))
    cfg = OmegaConf.merge(OmegaConf.create(stored), OmegaConf.from_dotlist(overrides))
    assert isinstance(cfg, DictConfig)
    return validate(cfg)


class NetworksError(ValueError):
    """A trial's checkpoints/final.pt cannot be read as its robots' networks."""


def trained_trials(runs_dir: Path) -> tuple[list[Path], list[Path]]:
    """The complete trials under `runs_dir` that kept their final networks, and the
    complete ones that did not (said, not skipped in silence)."""
    if not runs_dir.is_dir():
        raise ConfigError(f"RUNS_DIR {runs_dir}: no such folder")
    done = [f for f in trial_folders(runs_dir) if complete(f)]
    found = [f for f in done if (f / "checkpoints" / "final.pt").is_file()]
    if not found:
        raise ConfigError(
            f"RUNS_DIR {runs_dir}: no complete trial with checkpoints/final.pt "
            "(an archive keeps no networks: retest the run store the trials ran in)"
        )
    committed = [f for f in found if _committed(f)]
    if committed:
        raise ConfigError(
            f"RUNS_DIR {runs_dir}: {committed[0]} is committed to git (an archive): retest a "
            f"copy, e.g. `mrbench archive {runs_dir} mine && mrbench retest mine`"
        )
    return found, [f for f in done if f not in found]


def _committed(folder: Path) -> bool:
    """Whether the trial folder's meta.json is tracked by git (retest writes into it)."""
    import subprocess

    try:
        done = subprocess.run(
            ["git", "ls-files", "--error-unmatch", "meta.json"],
            cwd=folder,
            capture_output=True,
            check=False,
        )
    except OSError:  # no git on this machine
        return False
    return done.returncode == 0


def retest(folder: Path, overrides: list[str], evaluations: int) -> pd.DataFrame:
    """The trial in `folder`, tested `evaluations` times (test runs of `train.eval_runs`
    each) under `overrides`: one row per test run, as in eval.csv."""
    import torch

    from mrbench.learn.determinism import use_deterministic_algorithms
    from mrbench.learn.dqn import DQNAgent
    from mrbench.trial.evaluate import Evaluator

    if evaluations < 1:
        raise ConfigError(f"--evals={evaluations} is not allowed: >= 1")
    cfg = retest_config(folder, overrides)
    torch.set_num_threads(int(cfg.threads))
    use_deterministic_algorithms()
    agents = list(cfg.robots.agents)
    learners = {}
    try:  # torch raises many kinds for a truncated, foreign or garbage file
        networks = torch.load(folder / "checkpoints" / "final.pt", weights_only=True)
        for a in agents:
            learner = DQNAgent.from_config(cfg, np.random.default_rng(0))  # greedy: no draws
            learner.q.load_state_dict(networks[a])
            learners[a] = learner
    except Exception as err:
        why = f"{type(err).__name__}: {str(err).strip().splitlines()[0] if str(err) else ''}"
        raise NetworksError(
            f"{folder}: checkpoints/final.pt is not this trial's networks ({why[:200]})"
        ) from None
    evaluator = Evaluator(cfg, agents, int(cfg.train.eval_runs))
    rows = []
    try:
        for k in range(evaluations):
            runs, _ = evaluator.run(k, learners)
            rows += [{"eval": k, "present": ",".join(agents), **r} for r in runs]
    finally:
        evaluator.close()
    return pd.DataFrame(rows)


def write_retest(folder: Path, overrides: list[str], table: pd.DataFrame) -> Path:
    """`retest/<name>.csv` in the trial's folder, written atomically."""
    path = folder / RETEST_DIR / f"{retest_name(overrides)}.csv"
    buffer = io.StringIO()
    table.to_csv(buffer, index=False)
    atomic_write(path, buffer.getvalue())
    return path
