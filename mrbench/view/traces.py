"""A traced test run as the trial stored it (`trajectories/eval-*.npz`): what `mrbench
video` and the report draw. Light on purpose (numpy, omegaconf), so a bad `RUN_DIR`,
`--eval` or `--run` is refused before the painter's OpenCV and ray-cast camera load.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf

from mrbench.errors import ConfigError
from mrbench.store.runs import traced


@dataclass
class TestRun:
    """One test run of one traced evaluation."""

    cfg: DictConfig
    agents: list[str]
    evaluation: int
    run: int
    poses: np.ndarray  # (T+1, N, 3) float32 x, y, yaw; T the steps survived
    hits: list[tuple[int, int, str]]  # (step, robot index, wall/robot)


def load_run(run_dir: Path, evaluation: int | None = None, run: int | None = None) -> TestRun:
    """Test run `run` (default: the longest) of traced evaluation `evaluation` (default:
    the last traced one) of the trial in `run_dir`."""
    if not run_dir.is_dir():
        raise ConfigError(f"RUN_DIR {run_dir}: no such folder")
    found = traced(run_dir)
    evaluations = list(found)
    if not (run_dir / "config.yaml").is_file() or not evaluations:
        raise ConfigError(f"RUN_DIR {run_dir}: no traced evaluation (trajectories/eval-*.npz)")
    k = evaluations[-1] if evaluation is None else evaluation
    if k not in evaluations:
        raise ConfigError(f"--eval {k}: not traced in {run_dir}; one of {evaluations}")
    trace = np.load(found[k])
    steps = trace["steps"]
    j = int(np.argmax(steps)) if run is None else run
    if not 0 <= j < len(steps):
        raise ConfigError(f"--run {j}: evaluation {k} has test runs 0 to {len(steps) - 1}")
    hits = [
        (int(t), int(i), str(kind))
        for r, t, i, kind in zip(
            trace["hit_run"], trace["hit_step"], trace["hit_agent"], trace["hit_kind"], strict=True
        )
        if r == j
    ]
    cfg = OmegaConf.load(run_dir / "config.yaml")
    assert isinstance(cfg, DictConfig)
    poses = trace["poses"][j, : int(steps[j]) + 1]
    return TestRun(cfg, [str(a) for a in trace["agents"]], k, j, poses, hits)
