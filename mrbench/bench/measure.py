"""`mrbench bench`'s measurements, taken on the real code.

Every number comes from the modules a trial uses (the Q-network, the learner's update, the
evaluator, the world's camera), timed with `threads` (1) torch threads per process, as each
trial runs under the joblib launcher, alone and with every core running one.
`project` turns them into the paper experiment's cost.
"""

from __future__ import annotations

import multiprocessing
import os
import resource
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch.utils.flop_counter import FlopCounterMode

from mrbench.bench.project import casts, paper_jobs, project
from mrbench.config import CAMERA_BACKENDS, compose
from mrbench.env.multi_robot import MultiRobotEnv
from mrbench.env.spaces import observation_space_of
from mrbench.learn.dqn import DQNAgent, Mode
from mrbench.learn.group import LearnerGroup, update_all
from mrbench.learn.heap import keep_freed_memory
from mrbench.machine import choose_precision, cpu_info
from mrbench.machine.peak import PeakProbe, flop, operands, peak_dtypes, sync_of
from mrbench.sim.scene import images_of
from mrbench.trial.evaluate import Evaluator
from mrbench.trial.loop import together

# a small replay memory for the timings that do not need a full one (it fills in a moment)
SMALL = "agent.replay_capacity=1000"


def _round(fn: Callable[[], Any], repeat: int, sync: Callable[[], Any] | None) -> float:
    """Seconds per call over `repeat` calls (`sync`: wait for a GPU's queue first and last)."""
    if sync:
        sync()
    start = time.perf_counter()
    for _ in range(repeat):
        fn()
    if sync:
        sync()
    return (time.perf_counter() - start) / repeat


def _time(
    fn: Callable[[], Any],
    repeat: int,
    warmup: int = 3,
    sync: Callable[[], Any] | None = None,
    rounds: int = 5,
) -> float:
    """Seconds per call, the best of `rounds` rounds of `repeat` calls."""
    return _time_side_by_side({"fn": fn}, repeat, warmup, sync, rounds)["fn"]


def _time_side_by_side(
    fns: dict[str, Callable[[], Any]],
    repeat: int,
    warmup: int = 3,
    sync: Callable[[], Any] | None = None,
    rounds: int = 5,
) -> dict[str, float]:
    """Seconds per call of each, the best of `rounds` rounds taken in turn: the machine's
    timings vary by 10-30 % from moment to moment (a VM's neighbours), and alternating
    rounds lets that drift slow every function alike."""
    for fn in fns.values():
        for _ in range(warmup):
            fn()
    best = dict.fromkeys(fns, float("inf"))
    for _ in range(rounds):
        for name, fn in fns.items():
            best[name] = min(best[name], _round(fn, repeat, sync))
    return best


def cpu(cfg: Any) -> dict[str, Any]:
    """The CPU's model, its bf16 units (AMX tiles, AVX-512 BF16) and the precision the
    measured config takes here, with why."""
    info = cpu_info()
    precision, reason = choose_precision(str(cfg.agent.precision), str(cfg.device), info)
    return info | {"requested": str(cfg.agent.precision), "precision": precision, "why": reason}


def matmul_peak(
    dtype: torch.dtype, device: str = "cpu", sync: Callable[[], Any] | None = None
) -> float:
    """GFLOP/s of an n×n matmul on the device (n = 1024 on a CPU thread, 8192 on a GPU)."""
    a, b = operands(dtype, device)
    return flop(a) / _time(lambda: a @ b, 5, sync=sync) / 1e9


def _agent(cfg: Any, seed: int = 0) -> DQNAgent:
    """A learner of `cfg` whose replay memory holds a few batches of random transitions."""
    agent = DQNAgent.from_config(cfg, np.random.default_rng(seed))
    frame_shape = (int(cfg.camera.height), int(cfg.camera.width))
    rng = np.random.default_rng(seed)
    for t in range(int(cfg.agent.batch_size) * 4):
        frame = rng.integers(0, 256, frame_shape, dtype=np.uint8)
        action = int(rng.integers(agent.n_actions))
        agent.replay.add(frame, action, 10.0, bool(t % 50 == 49), t == 0)
    return agent


def update_flops(cfg: Any, crop: bool = True) -> float:
    """One update's FLOPs; `crop=False`: on the whole image, as the paper's network computes
    it (its pools drop the last rows and columns a cropped update leaves out)."""
    agent = _agent(cfg)
    agent.q.crop = agent.target.crop = crop
    with FlopCounterMode(display=False) as counter:
        agent.update()
    return counter.get_total_flops()


def convolutions(cfg: Any) -> tuple[Callable[[], None], float]:
    """One update's convolutions alone, at the shapes and in the precision it runs them,
    and their GFLOP: the online network's forward and backward (no input gradient for the
    first layer: the observation needs none) and the target network's forward. Whatever
    the update spends beyond their time is pooling, ReLU, the head, the loss and the
    optimizer."""
    agent = _agent(cfg)
    device, batch = agent.device, int(cfg.agent.batch_size)
    layers = [m for m in agent.q.features if isinstance(m, torch.nn.Conv2d)]
    targets = [m for m in agent.target.features if isinstance(m, torch.nn.Conv2d)]
    shapes: list[tuple[torch.Size, torch.Size]] = []
    hooks = [
        m.register_forward_hook(lambda m, a, y: shapes.append((a[0].shape, y.shape)))
        for m in layers
    ]
    agent.greedy(np.zeros((batch, *observation_space_of(cfg).shape), np.uint8))
    for hook in hooks:
        hook.remove()
    form = torch.channels_last if agent.q.channels_last else torch.contiguous_format
    out_dtype = torch.bfloat16 if agent.bf16 else torch.float32  # conv outputs under autocast
    inputs, grads = [], []
    for k, (x_shape, y_shape) in enumerate(shapes):
        x = torch.randn(x_shape, device=device).contiguous(memory_format=form)
        inputs.append(x.requires_grad_(k > 0))  # (B, C, H, W) float32
        grads.append(
            torch.randn(y_shape, device=device, dtype=out_dtype).contiguous(memory_format=form)
        )

    def run() -> None:
        with torch.autocast(device.type, dtype=torch.bfloat16, enabled=agent.bf16):
            for layer, x, g in zip(layers, inputs, grads, strict=True):
                layer.zero_grad(set_to_none=True)  # as the update's optimizer does
                x.grad = None
                layer(x).backward(g)
        with torch.no_grad():
            for layer, x in zip(targets, inputs, strict=True):
                layer(x)

    with FlopCounterMode(display=False) as counter:
        run()
    return run, counter.get_total_flops() / 1e9


def bench(
    steps: int = 150,
    overrides: list[str] | tuple[str, ...] = (),
    archive: Path | None = None,
) -> dict[str, Any]:
    """Every measurement, on the config `overrides` compose (e.g. device=cuda);
    `steps` sets the length of the short trials; `archive` (e.g. results/) holds trials
    of the paper experiment already run, for its test-run lengths and measured times."""

    def conf(*extra: str) -> Any:
        return compose([*overrides, *extra])

    full = conf()
    torch.set_num_threads(int(full.threads))
    keep_freed_memory()  # as every trial does (trial.setup)
    device = str(full.device)
    sync = sync_of(device)
    cores = os.cpu_count() or 1
    results: dict[str, Any] = {
        "cores": cores,
        "torch_threads": int(full.threads),
        "device": device,
        "overrides": list(overrides),
        "cpu": cpu(full),
    }
    peak32, peak16 = (matmul_peak(t, device, sync) for t in (torch.float32, torch.bfloat16))
    results["matmul_peak_at_start"] = {"fp32": peak32, "bf16": peak16}
    jobs = paper_jobs(list(overrides))
    # in the precision the paper experiment runs in (its config pins one)
    precision = choose_precision(str(jobs[0].agent.precision), device, cpu_info())[0]
    results.update(_updates(conf, precision, sync))
    results.update(_acting(conf(SMALL), full))

    # the renderers: one world's step (3 images) and the evaluation's 10 worlds in one call
    results["camera"] = {b: _camera(conf(f"camera={b}")) for b in CAMERA_BACKENDS}
    reference = results["camera"]["pybullet"]["images_per_s"]
    for row in results["camera"].values():
        row["speedup_vs_pybullet"] = row["images_per_s"] / reference
        row["speedup_vs_pybullet_10_worlds"] = row["images_per_s_10_worlds"] / reference

    trial_conf = [o for o in overrides if not o.startswith("agent.precision=")]
    trial_conf.append(f"agent.precision={jobs[0].agent.precision}")
    trials, bests = _short_trials(trial_conf, steps, casts(jobs), precision, device, cores)
    torch.set_num_threads(int(full.threads))
    results.update(trials)
    results["matmul_peak_gflops_per_core"] = best_peaks(results["matmul_peak_at_start"], bests)
    _of_peak(results)
    results["update_in_loop"] = update_in_loop(trial_conf)
    results["cli_s"] = cli_seconds()
    results["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    results.update(project(results, cores, jobs, archive))
    return results


def _updates(conf: Callable[..., Any], precision: str, sync: Callable[[], Any] | None) -> dict:
    """The DQN update: what it computes, and its time in each precision, on the whole image,
    every robot's together (per robot) and its convolutions alone in `precision` (the paper
    experiment's), fp32, bf16 and the convolutions in alternating rounds."""
    cfg = conf(SMALL)
    flops = update_flops(cfg)
    out: dict[str, Any] = {
        "update_gflop": flops / 1e9,  # what an update computes (the used image part)
        "update_gflop_whole_image": update_flops(cfg, crop=False) / 1e9,  # the floor's
    }
    # fp32 on the part of the image the Q-values depend on (what a trial runs) and on the
    # whole image (the network as the paper draws it)
    cropped, whole = (_agent(conf(SMALL, "agent.precision=fp32")) for _ in range(2))
    whole.q.crop = whole.target.crop = False
    run_convolutions, conv_gflop = convolutions(conf(SMALL, f"agent.precision={precision}"))
    side = {
        "fp32": cropped.update,
        "fp32_whole_image": whole.update,
        "bf16": _agent(conf(SMALL, "agent.precision=bf16")).update,
        "convolutions": run_convolutions,
    }
    times = _time_side_by_side(side, 20, sync=sync)
    updates = {name: {"ms": 1e3 * times[name]} for name in side if name != "convolutions"}
    n = len(cfg.robots.agents)
    group = LearnerGroup([_agent(cfg, k) for k in range(n)])
    updates[f"fp32_together_{n}"] = {"ms": 1e3 * _time(group.update, 5, sync=sync) / n}
    for name, row in updates.items():
        gflop = out["update_gflop_whole_image"] if "whole" in name else flops / 1e9
        row["gflops"] = gflop / (row["ms"] / 1e3)
        row["speedup_vs_fp32"] = updates["fp32"]["ms"] / row["ms"]
    out["update"] = updates
    out["update_convolutions"] = {
        "ms": 1e3 * times["convolutions"],
        "gflop": conv_gflop,
        "gflops": conv_gflop / times["convolutions"],
        "precision": precision,
        "of_update": times["convolutions"] / times[precision],
    }
    return out


def _acting(cfg: Any, full: Any) -> dict[str, Any]:
    """The greedy forward pass, one test run and the evaluation's batch, and one whole
    evaluation with every replay memory of a full trial filled (its memory as a trial's)."""
    agent = _agent(cfg)
    runs = int(cfg.train.eval_runs)  # an evaluation's batch: one observation per test run
    batch = np.zeros((runs, *observation_space_of(cfg).shape), np.uint8)  # (R, FRAMES, H, W)
    greedy = {f"batch_{n}": 1e3 * _time(lambda n=n: agent.greedy(batch[:n]), 50) for n in (1, runs)}
    agents = list(full.robots.agents)
    learners = {a: _agent(full, i) for i, a in enumerate(agents)}
    for learner in learners.values():  # a full trial's memory: every replay memory full
        learner.replay.frames.fill(1)
    evaluator = Evaluator(full, agents, int(full.train.eval_runs))
    start = time.perf_counter()
    rows, _ = evaluator.run(0, learners)
    eval_s = time.perf_counter() - start
    eval_steps = sum(r["steps"] for r in rows)
    evaluator.close()
    return {
        "greedy_forward_ms": greedy,
        "evaluation": {
            "seconds": eval_s,
            "test_run_steps": eval_steps,
            "ms_per_test_step": 1e3 * eval_s / max(eval_steps, 1),
        },
    }


def _short_trials(
    trial_conf: list[str], steps: int, teams: list, precision: str, device: str, cores: int
) -> tuple[dict[str, Any], tuple[dict[str, float], ...]]:
    """Short real trials: env steps per second with and without the updates, alone, on
    every core at once (as the joblib launcher runs trials) with the matmul peak sampled
    beside them, and one trial on every core's thread; and each process's best peak, for
    `best_peaks`."""
    out: dict[str, Any] = {"trial_steps_per_s": trial_rates(trial_conf, steps, 1, teams)}
    with ProcessPoolExecutor(cores, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = [
            pool.submit(trial_rates_and_peaks, trial_conf, steps, teams, precision, device)
            for _ in range(cores)
        ]
        parallel, peaks, bests = zip(*(future.result() for future in futures), strict=True)
    out["trial_steps_per_s_all_cores"] = {
        key: float(np.mean([p[key] for p in parallel])) for key in parallel[0]
    }
    out["matmul_peak_during_trials"] = {
        key: float(np.mean([p[key] for p in peaks])) for key in peaks[0]
    }
    everyone = f"{len(teams[-1])}_robots_updates"
    one = trial_rates(trial_conf, steps, cores, teams[-1:], [everyone])
    out["launch"] = {
        f"1_process_x_{cores}_threads_steps_per_s": one[everyone],
        f"{cores}_processes_x_1_thread_steps_per_s": sum(p[everyone] for p in parallel),
        "note": "three-robot training steps with updates per second, the whole machine",
    }
    return out, bests


def trial_rates(
    overrides: list[str],
    steps: int,
    threads: int,
    teams: list[list[str]],
    keys: list[str] | None = None,
    probe: PeakProbe | None = None,
) -> dict[str, float]:
    """Steps per second of short real trials (each team of robots, with and without
    updates) and one evaluation's ms per test-run step, on `threads` torch threads;
    `probe` samples the matmul peak between their stretches (its time not counted).
    Top-level: worker processes run it too."""
    torch.set_num_threads(threads)
    keep_freed_memory()
    cfg = compose(overrides)
    agents = list(cfg.robots.agents)
    rates = {}
    for present in teams:
        for learn in (False, True):
            key = f"{len(present)}_robots{'_updates' if learn else ''}"
            if keys is None or key in keys:
                rates[key] = _steps_per_s(cfg, present, learn, steps, probe)
    if keys is None:
        learners = {a: _agent(cfg, i) for i, a in enumerate(agents)}
        evaluator = Evaluator(cfg, agents, int(cfg.train.eval_runs))
        start = time.perf_counter()
        rows, _ = evaluator.run(0, learners)
        rates["eval_ms_per_test_step"] = (
            1e3 * (time.perf_counter() - start) / max(sum(r["steps"] for r in rows), 1)
        )
        evaluator.close()
        if probe:
            probe()
    return rates


def trial_rates_and_peaks(
    overrides: list[str], steps: int, teams: list[list[str]], precision: str, device: str
) -> tuple[dict[str, float], dict[str, float], dict[str, float]]:
    """`trial_rates` on one thread, and the matmul peak of the dtypes the trial floor
    needs (fp32, and bf16 where the trial runs in it) sampled between the trials' stretches
    (`PeakProbe`): the samples' harmonic mean and their best. Top-level: worker processes
    run it."""
    torch.set_num_threads(1)
    probe = PeakProbe(peak_dtypes(precision), device)
    probe()
    rates = trial_rates(overrides, steps, 1, teams, probe=probe)
    return rates, probe.peaks(), probe.best()


def best_peaks(start: dict[str, float], sampled: tuple[dict[str, float], ...]) -> dict[str, float]:
    """Each dtype's peak: the best the bench saw, at its start or in any process's samples
    beside the short trials. A VM's speed drifts: a start in a slow second (52 against the
    84 GFLOP/s sampled a minute later, on the AVX2 EPYC) put the floor above the trials."""
    return {k: max([v, *(b[k] for b in sampled if k in b)]) for k, v in start.items()}


def _of_peak(results: dict[str, Any]) -> None:
    """Each update's and the convolutions' share of the peak of their precision."""
    peaks = results["matmul_peak_gflops_per_core"]
    for name, row in results["update"].items():
        row["of_peak"] = row["gflops"] / peaks["bf16" if name == "bf16" else "fp32"]
    conv = results["update_convolutions"]
    conv["of_peak"] = conv["gflops"] / peaks[conv["precision"]]


def update_in_loop(overrides: list[str], rounds: int = 12, steps: int = 10) -> dict[str, Any]:
    """One robot's update inside the three-robot training loop against the same learners'
    updates alone, in alternating rounds of `steps` steps (each update timed directly): what
    the loop around an update (acting, the environment, the other learners) costs it, with
    the VM's drift shared by both. On the torch threads the caller set (a trial's)."""
    cfg = compose(overrides)
    present = list(cfg.robots.agents)
    env, obs, learners, group = _stage(cfg, present)
    sync = sync_of(str(cfg.device))

    def timed_update() -> float:
        return _round(lambda: update_all(learners, group), 1, sync)

    in_loop, alone = [], []
    for r in range(rounds + 1):  # round 0 warms both up
        seconds = 0.0
        for _ in range(steps):
            obs = _act_and_step(env, learners, present, obs, learn=True)
            seconds += timed_update()
        by_itself = sum(timed_update() for _ in range(steps))
        if r:
            in_loop.append(1e3 * seconds / (steps * len(learners)))  # ms per robot's update
            alone.append(1e3 * by_itself / (steps * len(learners)))
    env.close()
    ratios = [a / b for a, b in zip(in_loop, alone, strict=True)]
    return {
        "in_loop_ms": float(np.median(in_loop)),
        "alone_ms": float(np.median(alone)),
        "ratio": float(np.median(ratios)),
        "ratio_range": [min(ratios), max(ratios)],
        "rounds": rounds,
    }


# bad input each command refuses (exit 2) before it loads torch, the simulator, rerun or
# matplotlib: a bad override, a folder that is not there
CLI_REFUSALS: tuple[tuple[str, ...], ...] = (
    ("run", "agent.gamma=abc"),
    ("arena", "arena=hexagon"),
    ("bench", "arena=hexagon"),
    ("report", "no-such-folder"),
    ("video", "no-such-folder"),
    ("view", "no-such-folder"),
    ("retest", "no-such-folder"),
    ("archive", "no-such-folder", "no-such-archive"),
    ("compare", "no-such-folder", "no-such-folder"),
)
# what a user types and expects at once: help, the refusals, the store's listing
CLI_COMMANDS: tuple[tuple[str, ...], ...] = (
    ("--help",),
    ("run", "--help"),
    ("ls",),
    ("report", "--help"),
    ("view", "--help"),
    ("retest", "--help"),
    *CLI_REFUSALS,
)


def cli_seconds(repeat: int = 3) -> dict[str, float]:
    """Wall seconds of each of CLI_COMMANDS in a fresh interpreter, the best of `repeat`
    (the interpreter's start and every import included, as a user waits for them)."""
    import subprocess
    import sys

    seconds = {}
    for args in CLI_COMMANDS:
        best = float("inf")
        for _ in range(repeat):
            start = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "mrbench.cli", *args], capture_output=True, check=False
            )
            best = min(best, time.perf_counter() - start)
        seconds["mrbench " + " ".join(args)] = best
    return seconds


def _camera(cfg: Any) -> dict[str, float]:
    """Images per second, alone and for 10 worlds at once, and one env step's cost."""
    agents = list(cfg.robots.agents)
    envs = [MultiRobotEnv(cfg, mode="train") for _ in range(int(cfg.train.eval_runs))]
    for j, env in enumerate(envs):
        env.reset(seed=j)
    scenes = [env.scene for env in envs]
    per_world = _time(scenes[0].images, 100)
    per_all = _time(lambda: images_of(scenes), 50)
    rng, n_actions = np.random.default_rng(0), len(cfg.robots.actions)
    step = _time(lambda: envs[0].step({a: int(rng.integers(n_actions)) for a in agents}), 100)
    for env in envs:
        env.close()
    return {
        "images_per_s": len(agents) / per_world,
        "images_per_s_10_worlds": len(agents) * len(scenes) / per_all,
        "ms_per_env_step": 1e3 * step,
    }


def _stage(
    cfg: Any, present: list[str]
) -> tuple[MultiRobotEnv, dict[str, np.ndarray], list[DQNAgent], LearnerGroup | None]:
    """A fresh stage of the robots `present`: its world, first observations, and learners
    past the warm-up (ε-greedy, updating), grouped where `agent.update_together` says so."""
    env = MultiRobotEnv(cfg, mode="train", agents=present)
    obs, _ = env.reset(seed=0)
    learners = [_agent(cfg, i) for i in range(len(present))]
    for learner in learners:
        learner.learn_steps = int(cfg.agent.warmup)
    return env, obs, learners, together(cfg, learners)


def _act_and_step(
    env: MultiRobotEnv,
    learners: list[DQNAgent],
    present: list[str],
    obs: dict[str, np.ndarray],
    learn: bool,
) -> dict[str, np.ndarray]:
    """A training step as the trial takes it, up to the update: act, step the world, and
    (`learn`) store each robot's transition. Returns the next observations."""
    actions = {a: learners[i].act(obs[a], Mode.LEARNING) for i, a in enumerate(present)}
    nxt, rewards, _, _, infos = env.step(actions)
    if learn:
        for i, a in enumerate(present):
            hit = infos[a]["collision"] is not None
            learners[i].remember(obs[a][0], actions[a], rewards[a], hit, hit)
    return nxt


def _steps_per_s(
    cfg: Any, present: list[str], learn: bool, steps: int, probe: PeakProbe | None = None
) -> float:
    """A stage's loop as the trial runs it: act, step, remember, update (together where
    `agent.update_together` says so); `probe` runs every `probe.every` steps, untimed."""
    env, obs, learners, group = _stage(cfg, present)
    paused = 0.0
    start = time.perf_counter()
    for k in range(steps):
        obs = _act_and_step(env, learners, present, obs, learn)
        if learn:
            update_all(learners, group)
        if probe and (k + 1) % probe.every == 0:
            pause = time.perf_counter()
            probe()
            paused += time.perf_counter() - pause
    seconds = time.perf_counter() - start - paused
    env.close()
    return steps / seconds
