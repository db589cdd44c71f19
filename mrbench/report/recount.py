"""`report/passes.py`'s recount of confirmed passes from traced test runs, made fast for
`mrbench compare`: each run's ray positions in one call, each evaluation counted once per
trial. `report/passes.py` itself is the confirmatory plan's code and stays as the plan
committed it; tests/test_passes.py holds the two to the same counts on every archived
trial."""

from __future__ import annotations

from typing import Any

import numpy as np
from omegaconf import OmegaConf

from mrbench.report.aggregate import TrialData
from mrbench.sim.arena import Arena
from mrbench.store.runs import traced
from mrbench.trial.metrics import Passes


class TracedPasses(Passes):
    """`Passes` over a whole traced run: each step's `ray_arc` comes with its infos,
    computed for all the run's poses in one call rather than one step at a time (the same
    elementwise arithmetic, so the same floats: tests/test_passes.py)."""

    def _rays(self, infos: dict[str, dict]) -> dict[str, float]:
        return {a: info["ray"] for a, info in infos.items()}


def _infos(agents: list[str], rays: np.ndarray, met: set[str]) -> dict[str, dict]:
    """What `TracedPasses` reads of one step: each robot's ray position (N,), and whom
    each robot touched."""
    return {
        a: {"ray": float(rays[i]), "touched": tuple(sorted(met - {a}) if a in met else ())}
        for i, a in enumerate(agents)
    }


def count_run(counter: TracedPasses, agents: list[str], poses: np.ndarray, met: set[str]) -> int:
    """The confirmed passes of one test run: its (T+1, N, 3) poses, and `met` the robots
    that ended it in a robot–robot contact (empty for a wall or the step limit)."""
    rays = counter.arena.ray_arc(poses[..., :2])  # (T+1, N) float64
    counter.reset(_infos(agents, rays[0], set()))
    for t in range(1, len(poses)):
        counter.update(_infos(agents, rays[t], met if t == len(poses) - 1 else set()))
    counter.close(_infos(agents, rays[-1], met))
    return counter.total


def last_traced(trial: TrialData, before: int | None = None) -> tuple[int, list[int]] | None:
    """The trial's last traced all-robot evaluation (at or before environment step
    `before`) and its passes per test run; None where none is traced. Each evaluation is
    counted once per trial (a report and `mrbench compare` ask several times)."""
    agents = [str(a) for a in trial.config["robots"]["agents"]]
    steps = trial.evals.groupby("eval")["env_step"].first()
    found = {
        k: path
        for k, path in traced(trial.path).items()
        if k in steps.index and (before is None or steps[k] <= before)
    }
    counted = trial.passes
    for k in sorted(found, reverse=True):
        if k not in counted:
            counted[k] = _count(trial, agents, np.load(found[k]))
        if counted[k] is not None:
            return k, counted[k]
    return None


def _count(trial: TrialData, agents: list[str], trace: Any) -> list[int] | None:
    """Passes per test run of one traced evaluation; None for a solo evaluation (the
    curriculum's first stage)."""
    if [str(a) for a in trace["agents"]] != agents:
        return None
    counter = TracedPasses(
        {a: float(v) for a, v in trial.config["robots"]["agents"].items()},
        Arena.from_config(OmegaConf.create(trial.config["arena"])),
        float(trial.config["robots"]["diameter"]),
    )
    counts = []
    for j, survived in enumerate(trace["steps"]):
        last = trace["hit_step"] == survived
        mine = (trace["hit_run"] == j) & last & (trace["hit_kind"] == "robot")
        met = {agents[i] for i in trace["hit_agent"][mine]}
        counts.append(count_run(counter, agents, trace["poses"][j, : survived + 1], met))
    return counts
