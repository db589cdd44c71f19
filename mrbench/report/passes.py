"""Verdict (b)'s confirmed passes counted again from a trial's traced test runs
(`trajectories/eval-*.npz`): how trials that ran before eval.csv had a `passes` column
are read with the same counter (`trial.metrics.Passes`)."""

from __future__ import annotations

import numpy as np
from omegaconf import OmegaConf

from mrbench.report.aggregate import TrialData
from mrbench.sim.arena import Arena
from mrbench.store.runs import traced
from mrbench.trial.metrics import Passes


def _infos(agents: list[str], poses: np.ndarray, met: set[str]) -> dict[str, dict]:
    """What `Passes` reads of one step: each pose (N, 3), and whom each robot touched."""
    return {
        a: {
            "pose": tuple(map(float, poses[i])),
            "touched": tuple(sorted(met - {a}) if a in met else ()),
        }
        for i, a in enumerate(agents)
    }


def count_run(counter: Passes, agents: list[str], poses: np.ndarray, met: set[str]) -> int:
    """The confirmed passes of one test run: its (T+1, N, 3) poses, and `met` the robots
    that ended it in a robot–robot contact (empty for a wall or the step limit)."""
    counter.reset(_infos(agents, poses[0], set()))
    for t in range(1, len(poses)):
        counter.update(_infos(agents, poses[t], met if t == len(poses) - 1 else set()))
    counter.close(_infos(agents, poses[-1], met))
    return counter.total


def last_traced(trial: TrialData, before: int | None = None) -> tuple[int, list[int]] | None:
    """The trial's last traced all-robot evaluation (at or before environment step
    `before`) and its passes per test run; None where none is traced."""
    cfg = OmegaConf.create(trial.config)
    agents = list(cfg.robots.agents)
    steps = trial.evals.groupby("eval")["env_step"].first()
    found = {
        k: path
        for k, path in traced(trial.path).items()
        if k in steps.index and (before is None or steps[k] <= before)
    }
    for k in sorted(found, reverse=True):
        trace = np.load(found[k])
        if [str(a) for a in trace["agents"]] != agents:
            continue  # a solo evaluation of the curriculum's first stage
        counter = Passes(
            {a: float(v) for a, v in cfg.robots.agents.items()},
            Arena.from_config(cfg.arena),
            float(cfg.robots.diameter),
        )
        counts = []
        for j, survived in enumerate(trace["steps"]):
            last = trace["hit_step"] == survived
            mine = (trace["hit_run"] == j) & last & (trace["hit_kind"] == "robot")
            met = {agents[i] for i in trace["hit_agent"][mine]}
            counts.append(count_run(counter, agents, trace["poses"][j, : survived + 1], met))
        return k, counts
    return None
