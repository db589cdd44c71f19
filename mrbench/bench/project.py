"""The paper experiment's cost from the bench's measured rates: its real job list, each
trial's steps, updates and evaluations, its compute floor, and what archived trials of the
same experiment measured (how long their test runs lasted, how long they took here)."""

from __future__ import annotations

import csv
import datetime as dt
import statistics
from collections import Counter
from pathlib import Path
from typing import Any

from mrbench.config import compose
from mrbench.config.curriculum import stages
from mrbench.machine import choose_precision, cpu_info
from mrbench.store.runs import TrialFolder, config_diff, stored_config
from mrbench.trial.loop import evaluation_steps, update_schedule

# keys that change how fast a trial runs, not what its test runs do
NOT_THE_EXPERIMENT = {"seed", "agent.precision", "device", "threads"}


def paper_jobs(overrides: list[str]) -> list[Any]:
    """The composed configs of the trials `mrbench run +experiment=paper_world` launches
    (`make reproduce`): the paper's comparison in the paper's world."""
    from mrbench.run.precheck import expand

    return [compose(j) for j in expand([*overrides, "+experiment=paper_world"], multirun=False)]


def casts(jobs: list[Any]) -> list[list[str]]:
    """Each set of robots some stage of `jobs` runs with, fewest first (the curriculum's
    first stage alone, then all of them)."""
    found = {
        tuple(stage.present)
        for c in jobs
        for stage in stages(c.curriculum, list(c.robots.agents), int(c.train.steps))
    }
    return [list(team) for team in sorted(found, key=len)]


def trial_seconds(
    c: Any,
    rates: dict[str, float],
    test_step_s: float,
    test_run_steps: float,
    update_s: float | None = None,
) -> float:
    """One trial of config `c` at the measured rates, its test runs lasting
    `test_run_steps` steps on average; `update_s` replaces the measured cost of one
    robot's update (what a trial would take if each update cost only that)."""
    seconds = 0.0
    for stage in stages(c.curriculum, list(c.robots.agents), int(c.train.steps)):
        n = len(stage.present)  # a team `casts` measured
        step_s = 1 / rates[f"{n}_robots"]
        measured = (1 / rates[f"{n}_robots_updates"] - step_s) / n  # one robot's update
        one = measured if update_s is None else update_s
        seconds += stage.steps * (step_s + one * len(stage.learning))
    runs = int(c.train.eval_runs)
    return seconds + len(evaluation_steps(c)) * runs * test_run_steps * test_step_s


def trial_updates(c: Any) -> int:
    """DQN updates in one trial of config `c`: one per learning robot and step, after each
    robot's first `agent.warmup` learning steps."""
    return int(update_schedule(c)[-1])


def floor_seconds(updates: int, gflop: float, peaks: dict[str, float], precision: str) -> float:
    """A trial's compute floor: its updates at the measured matmul peak of their precision.
    Under bf16 the online network's forward and backward (≈ 2/3 of an update's FLOPs) run
    in bf16, the target forward (≈ 1/3) in fp32."""
    if precision == "bf16":
        per_update = gflop * (2 / 3 / peaks["bf16"] + 1 / 3 / peaks["fp32"])
    else:
        per_update = gflop / peaks["fp32"]
    return updates * per_update


def archived(archive: Path | None, c: Any) -> list[TrialFolder]:
    """The complete trials under `archive` that ran config `c` but for its seed, precision,
    device and threads (`mrbench archive` keeps their config.yaml and meta.json)."""
    if archive is None or not (Path(archive) / str(c.run.experiment)).is_dir():
        return []
    want = stored_config(c)
    found = []
    for path in sorted((Path(archive) / str(c.run.experiment)).glob("*/seed=*/config.yaml")):
        folder = TrialFolder(path.parent)
        if folder.meta().get("status") != "complete":
            continue
        differ = set(config_diff(folder.stored(), want)) - NOT_THE_EXPERIMENT
        if not differ:
            found.append(folder)
    return found


def mean_test_run_steps(folders: list[TrialFolder]) -> float | None:
    """How many steps the folders' test runs lasted, on average over every test run."""
    steps = []
    for folder in folders:
        with open(folder.path / "eval.csv", newline="") as f:
            steps += [float(row["steps"]) for row in csv.DictReader(f)]
    return statistics.fmean(steps) if steps else None


def wall_seconds_here(folders: list[TrialFolder], precision: str) -> list[float]:
    """Start-to-end seconds of the folders' trials that ran in one go on this CPU (same
    model and flags) in `precision`: what a trial takes here, measured."""
    return [seconds for _, seconds in _timed_here(folders, precision)]


def _timed_here(folders: list[TrialFolder], precision: str) -> list[tuple[dict, float]]:
    here = cpu_info()
    timed = []
    for folder in folders:
        meta = folder.meta()
        if meta.get("cpu") != here or meta.get("precision") != precision or meta.get("resumed"):
            continue
        start, end = (dt.datetime.fromisoformat(meta[k]) for k in ("started", "ended"))
        timed.append((meta, (end - start).total_seconds()))
    return timed


def own_peak_ratios(
    folders: list[TrialFolder], precision: str, updates: int, gflop: float
) -> list[float]:
    """The measured floor ratio of each trial timed here (`wall_seconds_here`) that sampled
    the matmul peak while it ran (`run.peak_every`): its seconds, less the sampling's,
    over its updates at the peak of its own minutes, so the VM's drift is in both."""
    ratios = []
    for meta, seconds in _timed_here(folders, precision):
        own = meta.get("peak_gflops") or {}
        if "fp32" in own and (precision != "bf16" or "bf16" in own):
            work = seconds - float(meta.get("peak_probe_s") or 0.0)
            ratios.append(work / floor_seconds(updates, gflop, own, precision))
    return ratios


def project(
    results: dict[str, Any], cores: int, jobs: list[Any], archive: Path | None = None
) -> dict[str, Any]:
    """The paper experiment's wall time from the measured rates and its real job list; the
    test runs last as long as in the archive's trials of the same config (the full
    `test.max_steps` where there are none), and the archive's trials timed on this CPU
    give the measured floor ratio."""
    rates = results["trial_steps_per_s_all_cores"]  # every core busy, as under joblib
    test_step_s = rates["eval_ms_per_test_step"] / 1e3
    peaks = results["matmul_peak_gflops_per_core"]
    convolutions = results.get("update_convolutions")  # the update's convolutions alone
    out: dict[str, Any] = {k: {} for k in PROJECTION_KEYS}
    conditions = {str(c.curriculum.name): c for c in jobs}  # the seeds' trials cost the same
    for name, c in conditions.items():
        folders = archived(archive, c)
        worst = float(c.test.max_steps)
        steps = mean_test_run_steps(folders) or worst
        precision = choose_precision(str(c.agent.precision), str(c.device), cpu_info())[0]
        updates = trial_updates(c)
        # the floor: each update as the paper's network computes it, on the
        # whole image; floor_ratio_needed_work: on the part of it the Q-values depend on
        whole = results.get("update_gflop_whole_image", results["update_gflop"])
        floor = floor_seconds(updates, whole, peaks, precision)
        needed = floor_seconds(updates, results["update_gflop"], peaks, precision)
        seconds = trial_seconds(c, rates, test_step_s, steps)
        walls = wall_seconds_here(folders, precision)
        out["projected_trial_s"][name] = seconds
        out["projected_trial_worst_s"][name] = trial_seconds(c, rates, test_step_s, worst)
        out["test_run_steps"][name] = steps
        out["trial_updates"][name] = updates
        out["trial_floor_s"][name] = floor
        out["floor_ratio"][name] = seconds / floor
        during = results.get("matmul_peak_during_trials")  # the peak in the rates' minutes
        if during:
            then = floor_seconds(updates, whole, peaks | during, precision)
            out["floor_ratio_same_minutes"][name] = seconds / then
        out["floor_ratio_needed_work"][name] = seconds / needed
        if convolutions:  # the most any change can gain that keeps these conv kernels
            bound = trial_seconds(c, rates, test_step_s, steps, convolutions["ms"] / 1e3)
            out["floor_ratio_convolutions_only"][name] = bound / floor
        out["archived_trials"][name] = len(folders)
        out["measured_trial_s"][name] = walls
        out["measured_floor_ratio"][name] = statistics.median(walls) / floor if walls else None
        out["measured_floor_ratio_own_peak"][name] = own_peak_ratios(
            folders, precision, updates, whole
        )
        out["experiment_precision"] = precision
    counts = Counter(str(c.curriculum.name) for c in jobs)
    # joblib: one trial per core
    total = sum(out["projected_trial_s"][name] * n for name, n in counts.items()) / cores
    out["projected_full_experiment_s"] = total
    out["assumptions"] = (
        f"{len(jobs)} trials on {cores} processes of one thread (joblib), perfectly packed; "
        f"rates measured with {cores} short trials running at once, in the experiment's "
        f"precision; test runs last test_run_steps steps (the mean of the archive's trials "
        f"of the same config under {archive}, else the full {int(jobs[0].test.max_steps)}; "
        "projected_trial_worst_s takes the full length); update cost = measured difference "
        "between short trials with and without updates; floor_ratio_convolutions_only: the "
        "same with each update costing only its convolutions, timed alone; trial_floor_s: "
        "updates × update_gflop_whole_image (the paper's network on the whole image) at "
        "the matmul peak (the best the bench saw, at its start or in a sample beside the "
        "short trials; floor_ratio_same_minutes: at matmul_peak_during_trials, sampled "
        "between stretches of each short-trial process's steps, the harmonic mean); "
        "floor_ratio_needed_work: against updates × update_gflop (the image part the "
        "Q-values depend on, which is what the update computes); "
        "measured_trial_s: the archive's trials that ran in one go on this CPU model and "
        "flags in this precision, start to end; measured_floor_ratio_own_peak: each of "
        "those that sampled the matmul peak while it ran (run.peak_every) against the floor "
        "at that peak"
    )
    return out


PROJECTION_KEYS = (
    "projected_trial_s",
    "projected_trial_worst_s",
    "test_run_steps",
    "trial_updates",
    "trial_floor_s",
    "floor_ratio",
    "floor_ratio_same_minutes",
    "floor_ratio_needed_work",
    "floor_ratio_convolutions_only",
    "archived_trials",
    "measured_trial_s",
    "measured_floor_ratio",
    "measured_floor_ratio_own_peak",
)
