"""`mrbench bench` reports every measurement the speed work needs (numbers not asserted)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mrbench.config import ConfigError, compose
from mrbench.learn.dqn import DQNAgent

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


def test_bf16_updates_keep_fp32_weights() -> None:
    cfg = compose(["agent.precision=bf16", "agent.replay_capacity=100", "agent.batch_size=4"])
    agent = DQNAgent.from_config(cfg, np.random.default_rng(0))
    rng = np.random.default_rng(1)
    for t in range(8):
        agent.replay.add(rng.integers(0, 256, (27, 48), dtype=np.uint8), 0, 10.0, False, t == 0)
    assert np.isfinite(agent.update())
    assert all(p.dtype.is_floating_point and p.dtype.itemsize == 4 for p in agent.q.parameters())


def test_an_unknown_precision_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"agent\.precision"):
        compose(["agent.precision=fp16"])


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


def test_bf16_is_the_online_networks_update_only() -> None:
    """agent.precision=bf16: acting and TD targets stay fp32 (all-bf16 learned worse)."""
    import torch
    import torch.nn.functional as F

    cfg = compose(["agent.precision=bf16", "agent.replay_capacity=100", "agent.batch_size=8"])
    agent = DQNAgent.from_config(cfg, np.random.default_rng(0))
    rng = np.random.default_rng(1)
    for t in range(20):
        agent.replay.add(rng.integers(0, 256, (27, 48), dtype=np.uint8), t % 5, 1.0, False, t == 0)
    obs = rng.integers(0, 256, (4, 2, 27, 48), dtype=np.uint8)
    with torch.no_grad():
        fp32 = agent.q(torch.from_numpy(obs)).argmax(dim=1).numpy()
    np.testing.assert_array_equal(agent.greedy(obs), fp32)
    state = agent.rng.bit_generator.state
    b = agent.replay.sample(8, agent.rng)
    agent.rng.bit_generator.state = state  # update() draws the same batch
    with torch.no_grad():
        q = agent.q(b.obs, bf16=True).gather(1, b.actions[:, None]).squeeze(1)
        y = b.rewards + cfg.agent.gamma * (1 - b.dones) * agent.target(b.next_obs).max(1).values
        expected = float(F.smooth_l1_loss(q, y))
        all_bf16 = agent.target(b.next_obs, bf16=True).max(1).values
    assert agent.update() == pytest.approx(expected, rel=1e-6)
    assert not torch.equal(all_bf16, agent.target(b.next_obs).max(1).values)  # it would differ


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
