"""Verdict (c) in each world, and what the stage tables say about why: the numbers that
bear on the curriculum, with and without it, paired by seed within each world (a seed draws
the same start poses and first networks in both conditions).

§4.2 gives the curriculum two reasons: the slow robot needs long to learn the walls, so it
learns alone first; and the fast robots learn better beside a slow robot whose policy does
not change. Each has a row, counted in the robots' own learning steps over the part of
training the curriculum changes (its fixed stages), beside (c)'s own measure, the way round
the robots drove, and which robot ended the late test runs. (c)'s measure is counted twice:
against three-robot steps, as the verdict counts it, and over the environment steps both
conditions evaluate all robots at, where the curriculum's stage alone is not free.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Final

import numpy as np
import pandas as pd

from mrbench.report import measures, stages
from mrbench.report.aggregate import Condition, Experiment, TrialData
from mrbench.report.collisions import JAMMED, counterclockwise_share, jammed_windows
from mrbench.report.settings import settings
from mrbench.report.stats import paired


@dataclass(frozen=True)
class Robots:
    """Who is slow and who is fast, each robot's learning steps in the curriculum's fixed
    stages (10,000 for the slow robot alone, 6,000 for the fast ones beside it), and the
    environment steps at which every trial of both conditions evaluates all robots."""

    slow: str
    fast: list[str]
    spans: dict[str, int]
    shared: tuple[int, int]  # first and last environment step, both included


@dataclass(frozen=True)
class Measure:
    what: str  # the row's name, with its unit
    value: Callable[[Condition, TrialData, Robots], float]  # per trial; NaN: not recorded


def _own(column: str, fast: bool) -> Callable[[Condition, TrialData, Robots], float]:
    """Per window over each robot's first learning steps (its span), averaged over robots."""

    def value(cond: Condition, trial: TrialData, robots: Robots) -> float:
        names = robots.fast if fast else [robots.slow]
        per_robot = []
        for a in names:
            values = stages.own_windows(cond, trial, a, robots.spans[a]).get(f"{column}_{a}")
            per_robot.append(np.nan if values is None else values.mean())  # None: not recorded
        return float(np.mean(per_robot))

    return value


def _late_ended_by_slow(cond: Condition, trial: TrialData, robots: Robots) -> float:
    """% of the late three-robot test runs the slow robot ended; NaN where the trials
    credited ends in a fixed order instead of to the robot that made the contact."""
    if "partner" not in trial.evals:
        return float("nan")
    means = measures.curve(cond, trial, measures.TEST_STEPS)
    late = means.index[-settings().late(len(means)) :]
    ev = trial.evals[trial.evals["eval"].isin(late)]
    return float(100 * stages.ended_by(ev, robots.slow).mean())


def _equal_env_steps(cond: Condition, trial: TrialData, robots: Robots) -> float:
    """(c)'s measure over the three-robot evaluations inside `robots.shared`: the two
    conditions compared at the same environment steps (NaN: none inside)."""
    means = measures.curve(cond, trial, measures.TEST_STEPS)
    first, last = robots.shared
    inside = means[(means["env_step"] >= first) & (means["env_step"] <= last)]
    return float(inside["value"].mean()) if len(inside) else float("nan")


MEASURES: Final = (
    Measure(
        "(c)'s measure: mean test-run steps over the three-robot evaluations",
        lambda cond, trial, robots: measures.own(cond, trial, measures.AREA),
    ),
    Measure(
        "(c)'s measure at equal environment steps: mean test-run steps over the three-robot "
        "evaluations inside the environment steps both conditions evaluate at",
        _equal_env_steps,
    ),
    Measure(
        "§4.2's first reason: the slow robot's wall collisions / window, its first learning steps",
        _own("wall", fast=False),
    ),
    Measure(
        "§4.2's second reason: the fast robots' wall collisions / window, their first "
        "learning steps",
        _own("wall", fast=True),
    ),
    Measure(
        "§4.2's second reason: the fast robots' robot contacts charged / window, their first "
        "learning steps",
        _own("robot", fast=True),
    ),
    Measure(
        "three-robot training windows with a robot driving counterclockwise, %",
        lambda cond, trial, robots: 100 * counterclockwise_share(trial),
    ),
    Measure("late three-robot test runs the slow robot ended, %", _late_ended_by_slow),
    Measure(
        f"training windows jammed (a robot colliding on ≥ {100 * JAMMED:.0f} % of their steps)",
        lambda cond, trial, robots: jammed_windows(trial),
    ),
)


def _robots(without: Condition, cond: Condition) -> Robots | None:
    """The robots and the spans the curriculum condition `cond` gives them (None without
    fixed stages), and the environment steps both conditions evaluate all robots at."""
    config = cond.trials[0].config
    order = stages.by_speed(config["robots"]["agents"])
    plan = list(zip(config["curriculum"]["stages"], stages.fixed_lengths(config), strict=True))
    spans = {a: sum(n for s, n in plan if n and stages.learns(s, a)) for a in order}
    if not all(spans.values()):
        return None
    evaluated = [
        measures.curve(c, t, measures.TEST_STEPS)["env_step"]
        for c in (without, cond)
        for t in c.trials
    ]
    shared = (max(int(e.min()) for e in evaluated), min(int(e.max()) for e in evaluated))
    return Robots(order[0], order[1:], spans, shared)


def _per_seed(cond: Condition, measure: Measure, robots: Robots) -> dict[int, float]:
    return {t.seed: measure.value(cond, t, robots) for t in cond.trials}


def _cell(values: dict[int, float]) -> str:
    recorded = [v for v in values.values() if not np.isnan(v)]
    return f"{stages.band(recorded)} (n = {len(recorded)})" if recorded else "–"


def _difference(with_c: dict[int, float], without: dict[int, float]) -> str:
    seeds = sorted(s for s in set(with_c) & set(without) if not np.isnan(with_c[s] + without[s]))
    if not seeds:
        return "–"
    if len(seeds) < 2:
        return "– (needs 2 paired seeds)"
    comp = paired(np.array([with_c[s] for s in seeds]), np.array([without[s] for s in seeds]))
    d = comp.difference
    return f"{d.value:+.1f} [{d.low:+.1f}, {d.high:+.1f}], higher on {comp.wins} of {len(seeds)}"


@dataclass(frozen=True)
class Conditions:
    """One experiment's two paper conditions, and its robots' spans (a curriculum with
    fixed stages)."""

    exp: Experiment
    robots: Robots
    without: Condition
    with_c: Condition


def usable(exps: dict[str, Experiment]) -> dict[str, Conditions]:
    """The experiments whose reasons for (c) can be read, by name: both of the paper's
    conditions, and a curriculum with fixed stages."""
    found = {}
    for name, exp in exps.items():
        without, with_c = exp.without_curriculum(), exp.with_curriculum()
        if without is None or with_c is None:
            continue
        robots = _robots(without, with_c)
        if robots is not None:
            found[name] = Conditions(exp, robots, without, with_c)
    return found


def table(worlds: dict[str, Conditions]) -> pd.DataFrame:
    """One row per measure and world, with and without curriculum, paired by seed."""
    rows = []
    for measure in MEASURES:
        for name, w in worlds.items():
            off, on = (
                _per_seed(w.without, measure, w.robots),
                _per_seed(w.with_c, measure, w.robots),
            )
            rows.append(
                {
                    "measure": measure.what,
                    "world": f"`{name}`",
                    "without curriculum": _cell(off),
                    "with curriculum": _cell(on),
                    "with − without, paired": _difference(on, off),
                }
            )
    return pd.DataFrame(rows)


def rho(world: Conditions, finals: dict[str, dict[int, float]]) -> str:
    """Spearman ρ between the score of the network the slow robot is frozen with and the
    trial's final score, over the seeds of the world's curriculum condition (`finals`:
    condition → seed → final score)."""
    table = stages.hand_over(world.exp, world.robots.slow, finals)
    if not table.empty:
        table = table[table["condition"] == world.with_c.name]
    if (found := stages.hand_over_rho(table)) is None:
        return f"needs 3 seeds that differ (n = {len(table)})"
    return f"{found[0]:.2f} (p = {found[1]:.3f}, n = {len(table)})"
