"""`mrbench bench` reports every measurement the speed work needs (numbers not asserted)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from mrbench.config import compose

KEYS = {
    "matmul_peak_gflops_per_core",
    "update_gflop",
    "update",
    "greedy_forward_ms",
    "evaluation",
    "camera",
    "trial_steps_per_s",
    "peak_rss_mb",
    "projected_full_experiment_s",
    "trial_updates",
    "trial_floor_s",
    "floor_ratio",
    "assumptions",
}


@pytest.mark.slow  # the whole bench: minutes where bf16 is emulated (304 ms per update)
def test_bench_writes_every_key(tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    proc = subprocess.run(
        [sys.executable, "-m", "mrbench.cli", "bench", "--steps", "5", "--json", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    results = json.loads(out.read_text())
    assert set(results) >= KEYS
    assert set(results["update"]) == {"fp32", "bf16", "fp32_together_3"}
    assert set(results["camera"]) == {"pybullet", "raycast"}
    assert results["update_gflop"] == pytest.approx(1.312, abs=0.01)  # batch 32: fwd + bwd + target
    assert "projected_full_experiment_s" in proc.stdout


def test_a_bad_override_or_an_absent_gpu_is_a_clear_error() -> None:
    import torch

    for override, key in [("agent.precision=fp8", "agent.precision"), ("device=cuda", "device")]:
        if override == "device=cuda" and torch.cuda.is_available():
            continue
        proc = subprocess.run(
            [sys.executable, "-m", "mrbench.cli", "bench", override],
            capture_output=True,
            text=True,
            check=False,
        )
        assert proc.returncode == 2, proc.stderr[-2000:]
        assert key in proc.stderr and "Traceback" not in proc.stderr


def test_a_trials_updates_are_counted_by_hand() -> None:
    from mrbench.bench import floor_seconds, trial_updates

    none = compose(["+experiment=curriculum", "curriculum=none"])
    # three robots learn for 30,000 steps, each after its 500 warm-up steps
    assert trial_updates(none) == 3 * (30_000 - 500) == 88_500
    slow_first = compose(["+experiment=curriculum", "curriculum=slow_first"])
    # slow: 10,000 alone − 500, frozen 6,000, then 24,000; each fast: 6,000 − 500 + 24,000
    assert trial_updates(slow_first) == (9_500 + 24_000) + 2 * (5_500 + 24_000) == 92_500
    peaks = {"fp32": 100.0, "bf16": 200.0}
    assert floor_seconds(1000, 1.0, peaks, "fp32") == 10.0
    assert abs(floor_seconds(1000, 1.0, peaks, "bf16") - 1000 * (2 / 3 / 200 + 1 / 3 / 100)) < 1e-9


def test_the_bench_measures_each_team_a_paper_stage_runs_with() -> None:
    from mrbench.bench import casts, paper_jobs

    # slow_first's first stage: the slow robot alone; every other stage: all three
    assert casts(paper_jobs([])) == [["slow"], ["slow", "fast_1", "fast_2"]]
