"""`mrbench bench` reports every measurement the speed work needs (numbers not asserted)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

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
    "cli_s",
    "measured_floor_ratio",
    "measured_floor_ratio_own_peak",
    "test_run_steps",
    "projected_full_experiment_s",
    "trial_updates",
    "trial_floor_s",
    "floor_ratio",
    "floor_ratio_same_minutes",
    "matmul_peak_during_trials",
    "matmul_peak_at_start",
    "update_in_loop",
    "floor_ratio_needed_work",
    "update_gflop_whole_image",
    "update_convolutions",
    "floor_ratio_convolutions_only",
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
    assert set(results["update"]) == {"fp32", "fp32_whole_image", "bf16", "fp32_together_3"}
    assert set(results["camera"]) == {"pybullet", "raycast"}
    # batch 32: fwd + bwd + target; on 25 × 45 of the 27 × 48 image (test_bench_flops_by_hand)
    assert results["update_gflop_whole_image"] == pytest.approx(1.312, abs=0.01)
    # 0.941 GFLOP of convolutions (test_the_updates_convolutions_are_timed_at_their_shapes)
    # and 0.013 of the head (192 → 256 → 5: forward and both gradients online, the target's forward)
    assert results["update_gflop"] == pytest.approx(0.953, abs=0.003)
    assert "projected_full_experiment_s" in proc.stdout
    peak, start = results["matmul_peak_gflops_per_core"], results["matmul_peak_at_start"]
    assert all(peak[k] >= v for k, v in start.items())
    assert all(peak[k] >= v for k, v in results["matmul_peak_during_trials"].items())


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
    from mrbench.bench.project import floor_seconds, trial_updates

    none = compose(["+experiment=paper_world", "curriculum=none"])
    # three robots learn for 30,000 steps, each after its 500 warm-up steps
    assert trial_updates(none) == 3 * (30_000 - 500) == 88_500
    slow_first = compose(["+experiment=paper_world", "curriculum=slow_first"])
    # slow: 10,000 alone − 500, frozen 6,000, then 24,000; each fast: 6,000 − 500 + 24,000
    assert trial_updates(slow_first) == (9_500 + 24_000) + 2 * (5_500 + 24_000) == 92_500
    peaks = {"fp32": 100.0, "bf16": 200.0}
    assert floor_seconds(1000, 1.0, peaks, "fp32") == 10.0
    assert abs(floor_seconds(1000, 1.0, peaks, "bf16") - 1000 * (2 / 3 / 200 + 1 / 3 / 100)) < 1e-9


def test_the_bench_measures_each_team_a_paper_stage_runs_with() -> None:
    from mrbench.bench.project import casts, paper_jobs

    # slow_first's first stage: the slow robot alone; every other stage: all three
    assert casts(paper_jobs([])) == [["slow"], ["slow", "fast_1", "fast_2"]]


def _archived_trial(root: Path, cfg: Any, seed: int, steps: list[int], **meta: Any) -> Path:
    """A folder as `mrbench archive` leaves it: config.yaml, meta.json, eval.csv."""
    from omegaconf import OmegaConf

    from mrbench.store.runs import stored_config

    folder = root / str(cfg.run.experiment) / f"curriculum={cfg.curriculum.name}" / f"seed={seed}"
    folder.mkdir(parents=True)
    OmegaConf.save(OmegaConf.create(stored_config(cfg)), folder / "config.yaml")
    rows = "".join(f"{k},{s}\n" for k, s in enumerate(steps))
    (folder / "eval.csv").write_text("eval,steps\n" + rows)
    base = {"status": "complete", "resumed": None, "precision": "fp32"}
    (folder / "meta.json").write_text(json.dumps(base | meta))
    return folder


def test_the_projection_takes_the_archives_test_runs_and_times_by_hand(tmp_path: Path) -> None:
    from mrbench.bench.project import project
    from mrbench.machine import cpu_info

    none = compose(["+experiment=paper_world", "curriculum=none"])
    hour = {"started": "2026-12-16T22:00:00+00:00", "ended": "2026-12-16T23:00:00+00:00"}
    here = {"cpu": cpu_info(), **hour}
    # test runs of 200 steps; the peak it sampled while it ran (run.peak_every), 36 s of it
    sampled = {"peak_gflops": {"fp32": 20.0}, "peak_probe_s": 36.0}
    _archived_trial(tmp_path, none, 0, [100, 300], **here, **sampled)
    _archived_trial(tmp_path, none, 1, [200], **here, resumed="2026-12-16T22:30:00+00:00")
    _archived_trial(tmp_path, none, 2, [200], **hour, cpu={"model": "elsewhere"})
    other = compose(["+experiment=paper_world", "curriculum=none", "arena.outer_width=2.5"])
    _archived_trial(tmp_path, other, 3, [500], **here)  # another arena: not this experiment
    results = {
        "matmul_peak_gflops_per_core": {"fp32": 40.0, "bf16": 80.0},
        "update_gflop": 0.5,
        "update_gflop_whole_image": 1.0,
        "trial_steps_per_s_all_cores": {"3_robots": 10.0, "3_robots_updates": 5.0}
        | {"eval_ms_per_test_step": 2.0},
    }
    out = project(results, 2, [none, none], tmp_path)
    assert out["archived_trials"]["none"] == 3
    assert out["test_run_steps"]["none"] == 200  # (100 + 300 + 200 + 200) / 4
    # 30,000 steps × (0.1 s + 3 updates × (0.2 − 0.1) / 3 s) + 60 evaluations × 10 × 200 × 2 ms
    assert out["projected_trial_s"]["none"] == pytest.approx(6_000 + 240)
    assert out["projected_trial_worst_s"]["none"] == pytest.approx(6_000 + 600)
    assert out["projected_full_experiment_s"] == pytest.approx(6_240)  # 2 trials, 2 cores
    floor = 88_500 * 1.0 / 40.0
    assert out["trial_floor_s"]["none"] == floor
    assert out["floor_ratio_needed_work"]["none"] == pytest.approx(6_240 / (floor / 2))
    assert out["measured_trial_s"]["none"] == [3600.0]  # seed 0 only: one go, this CPU
    assert out["measured_floor_ratio"]["none"] == pytest.approx(3600 / floor)
    # against the peak of its own minutes, half the bench's: the floor twice as long
    assert out["measured_floor_ratio_own_peak"]["none"] == [pytest.approx(3564 / (2 * floor))]
    assert out["floor_ratio_same_minutes"] == {}  # no peak measured beside the trials
    # the VM at half speed while the short trials ran: the floor then was twice as long
    then = project(results | {"matmul_peak_during_trials": {"fp32": 20.0}}, 2, [none], tmp_path)
    assert then["floor_ratio_same_minutes"]["none"] == pytest.approx(6_240 / (2 * floor))
    assert then["floor_ratio"]["none"] == pytest.approx(6_240 / floor)
    empty = project(results, 2, [none], tmp_path / "none")
    assert empty["test_run_steps"]["none"] == 500 and empty["measured_trial_s"]["none"] == []


def test_the_updates_convolutions_are_timed_at_their_shapes() -> None:
    from mrbench.bench.measure import convolutions, update_flops

    cfg = compose(["agent.precision=fp32", "agent.replay_capacity=1000"])
    run, gflop = convolutions(cfg)
    # batch 32; conv 1: 2 → 32 filters 8×8, 2·2·64 FLOPs per output, forward and weight
    # gradient online, forward in the target; conv 2: 32 → 32, forward, weight and input
    # gradient online, forward in the target. On the 25 × 45 the Q-values depend on, conv 1
    # has 18×38 outputs and conv 2 2×12; on the whole 27 × 48, 20×41 and 3×13.
    per_output = (2 * 2 * 64 * 32 * 32, 2 * 32 * 64 * 32 * 32)
    used = per_output[0] * 18 * 38 * 3 + per_output[1] * 2 * 12 * 4
    whole = per_output[0] * 20 * 41 * 3 + per_output[1] * 3 * 13 * 4
    assert gflop == pytest.approx(used / 1e9)
    assert used / 1e9 < update_flops(cfg) / 1e9 < used / 1e9 + 0.02  # + head and loss
    assert whole / 1e9 < update_flops(cfg, crop=False) / 1e9 < whole / 1e9 + 0.02
    run()  # runs at those shapes (a shape mismatch raises)


def test_the_convolutions_only_bound_replaces_each_updates_cost_by_hand() -> None:
    from mrbench.bench.project import trial_seconds

    none = compose(["+experiment=paper_world", "curriculum=none"])
    rates = {"3_robots": 10.0, "3_robots_updates": 5.0}
    # 30,000 steps × (0.1 s + 3 × 0.02 s) + 60 evaluations × 10 × 200 × 2 ms
    assert trial_seconds(none, rates, 0.002, 200, update_s=0.02) == pytest.approx(4_800 + 240)
    assert trial_seconds(none, rates, 0.002, 200) == pytest.approx(6_000 + 240)


def test_side_by_side_timing_runs_each_function_in_alternating_rounds() -> None:
    from mrbench.bench.measure import _time_side_by_side

    calls: list[str] = []
    times = _time_side_by_side(
        {"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}, repeat=2, warmup=1
    )
    assert set(times) == {"a", "b"} and all(t >= 0 for t in times.values())
    # one warm-up call each, then five rounds of two calls, a's round before b's
    assert calls == ["a", "b"] + ["a", "a", "b", "b"] * 5


def test_the_peak_beside_the_short_trials_is_sampled_between_their_steps(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from mrbench.bench import measure

    made: list[Any] = []

    class Probe:
        def __init__(self, dtypes: dict[str, Any], device: str) -> None:
            self.dtypes, self.calls = dtypes, 0
            made.append(self)

        def __call__(self) -> None:
            self.calls += 1

        def peaks(self) -> dict[str, float]:
            return dict.fromkeys(self.dtypes, 70.0)

        def best(self) -> dict[str, float]:
            return dict.fromkeys(self.dtypes, 80.0)

    def rates(*args: Any, probe: Any = None) -> dict[str, float]:
        assert probe is made[-1] and probe.calls == 1  # one sample before the first trial
        return {"3_robots": 1.0}

    monkeypatch.setattr(measure, "PeakProbe", Probe)
    monkeypatch.setattr(measure, "trial_rates", rates)
    got = measure.trial_rates_and_peaks([], 10, [["slow"]], "bf16", "cpu")
    assert got == ({"3_robots": 1.0}, {"fp32": 70.0, "bf16": 70.0}, {"fp32": 80.0, "bf16": 80.0})
    # fp32 trials: their floor needs no bf16 peak (slow to measure where it is emulated)
    assert measure.trial_rates_and_peaks([], 10, [], "fp32", "cpu")[1] == {"fp32": 70.0}


def test_the_peak_is_the_best_the_bench_saw() -> None:
    from mrbench.bench.measure import best_peaks

    start = {"fp32": 52.0, "bf16": 1.0}
    sampled = ({"fp32": 84.0}, {"fp32": 80.0})  # fp32 trials sample no bf16
    assert best_peaks(start, sampled) == {"fp32": 84.0, "bf16": 1.0}
    assert best_peaks({"fp32": 90.0, "bf16": 1.0}, sampled) == {"fp32": 90.0, "bf16": 1.0}


def test_the_peak_probe_takes_the_harmonic_mean_of_its_samples() -> None:
    import torch

    from mrbench.machine.peak import PeakProbe

    probe = PeakProbe({"fp32": torch.float32})
    probe()
    assert len(probe.samples["fp32"]) == 1 and probe.samples["fp32"][0] > 0
    probe.samples["fp32"] = [60.0, 100.0]  # the floor's time: 1/60 and 1/100 per GFLOP
    assert probe.peaks() == {"fp32": pytest.approx(75.0)}  # 2 / (1/60 + 1/100)
    assert probe.best() == {"fp32": 100.0}


def test_a_short_trial_leaves_its_probes_time_out(monkeypatch: pytest.MonkeyPatch) -> None:
    from types import SimpleNamespace

    from mrbench.bench import measure

    clock = [0.0]

    def perf_counter() -> float:  # one second per reading, so the loop's time is known
        clock[0] += 1
        return clock[0]

    class Probe:
        every, calls = 2, 0

        def __call__(self) -> None:
            self.calls += 1
            clock[0] += 100  # a probe's 100 s must not count

    monkeypatch.setattr(measure, "time", SimpleNamespace(perf_counter=perf_counter))
    probe = Probe()
    cfg = compose(["agent.replay_capacity=1000"])
    rate = measure._steps_per_s(cfg, ["slow"], False, 4, probe)  # type: ignore[arg-type]
    assert probe.calls == 2  # after steps 2 and 4
    # readings: start 1; pauses 2 → 103 and 104 → 205 (202 s paused); end 206: 3 s of steps
    assert rate == pytest.approx(4 / 3)


def test_the_update_in_the_loop_is_timed_beside_the_update_alone() -> None:
    from mrbench.bench.measure import update_in_loop

    got = update_in_loop(["agent.replay_capacity=1000", "agent.precision=fp32"], 2, 2)
    assert got["rounds"] == 2 and got["in_loop_ms"] > 0 and got["alone_ms"] > 0
    low, high = got["ratio_range"]
    assert low <= got["ratio"] <= high


def test_the_update_in_the_loop_is_counted_per_robot_and_round(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from types import SimpleNamespace

    from mrbench.bench import measure

    clock = [0.0]
    seen: list[int] = []

    def update_all(learners: list[Any], group: Any) -> None:
        # an update right after a step (learn_steps moved) costs 6 ms for the three
        # robots, one alone 3 ms: 2 and 1 ms per robot's update
        steps = learners[0].learn_steps
        clock[0] += 0.006 if not seen or steps != seen[-1] else 0.003
        seen.append(steps)

    monkeypatch.setattr(measure, "time", SimpleNamespace(perf_counter=lambda: clock[0]))
    monkeypatch.setattr(measure, "update_all", update_all)
    got = measure.update_in_loop(["agent.replay_capacity=1000", "agent.precision=fp32"], 3, 2)
    assert got["in_loop_ms"] == pytest.approx(2.0) and got["alone_ms"] == pytest.approx(1.0)
    assert got["ratio"] == pytest.approx(2.0) and got["rounds"] == 3
    assert len(seen) == (3 + 1) * 2 * 2  # a warm-up round, then 3, of 2 steps and 2 alone


def test_the_terminal_view_shows_a_whole_bench_result() -> None:
    """The fast half of test_bench_writes_every_key: the table `mrbench bench` prints, on
    the newest bench result committed with every key. Fails with a line that reads a key
    the bench no longer writes, or with the projection left out."""
    from mrbench.bench.table import table

    root = Path(__file__).resolve().parents[1] / "reports" / "dev"
    results = json.loads((root / "bench_epyc-avx2_2026-12-18_third.json").read_text())
    assert set(results) >= KEYS  # a whole result, as the bench writes it now
    lines = table(results).splitlines()
    assert lines[0].startswith(f"cpu: {results['cpu']['model']} (AMX bf16: False")
    hours = results["projected_full_experiment_s"] / 3600
    assert f"projected_full_experiment_s: 19608 ({hours:.1f} h)" in lines
    assert hours == pytest.approx(5.45, abs=0.01)  # 19,608 s
    assert sum(line.startswith("projected trial (") for line in lines) == len(
        results["projected_trial_s"]
    )
