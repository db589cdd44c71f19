"""The screen of the paper's readings of the world (conf/world/, `+experiment=screen`):
each reading against the first world's no-curriculum trials on the same seeds.

A seed fixes the start poses' draws and every robot's first network in each world, so the
comparison is per seed (paired), as for the curriculum variants.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from mrbench.report import collisions, measures, stages, verdicts
from mrbench.report.aggregate import Condition, Experiment
from mrbench.report.stats import Paired, paired
from mrbench.report.verdicts import Verdict

Finals = dict[str, dict[int, float]]  # condition → seed → final score (measures.finals_by_seed)


def _row(name: str, cond: Condition, seeds: list[int], finals: dict[int, float]) -> dict:
    trials = [t for t in cond.trials if t.seed in seeds]
    thirds = np.array([measures.by_third(cond, t, measures.CONTACTS) for t in trials])  # (S, 3)
    return {
        "world": name,
        "n": len(trials),
        "counterclockwise windows %": stages.band(
            [100 * collisions.counterclockwise_share(t) for t in trials]
        ),
        "robot contacts / window, thirds": " / ".join(f"{v:.1f}" for v in thirds.mean(axis=0)),
        "walls / window, last third": stages.band(
            [measures.by_third(cond, t, measures.WALL)[2] for t in trials]
        ),
        "final score": stages.band([finals[t.seed] for t in trials]),
    }


@dataclass(frozen=True)
class Reading:
    """One reading of the world against the first world on the seeds both ran."""

    name: str  # the condition's overrides, e.g. world=paper
    walls: Verdict  # verdict (a) on the reading's own trials
    seeds: list[int]
    final: Paired | None  # reading − first world, paired by seed (None: below 2 seeds)
    counterclockwise: Paired | None  # the same for the counterclockwise windows' share


def baseline(first_world: Experiment | None) -> Condition | None:
    """The first world's no-curriculum trials the readings are set against."""
    return first_world.without_curriculum() if first_world is not None else None


def table(
    screen: Experiment, first_world: Experiment | None, finals: Finals, first_finals: Finals
) -> tuple[pd.DataFrame, list[Reading]]:
    """One row per reading and one for the first world on the seeds they share, and each
    reading's comparison with the first world."""
    base = baseline(first_world)
    rows, readings = [], []
    for cond in screen.conditions.values():
        reading = ",".join(p for p in cond.name.split(",") if not p.startswith("curriculum="))
        seeds = cond.seeds if base is None else sorted(set(cond.seeds) & set(base.seeds))
        if not seeds:
            continue
        if base is not None:
            theirs = first_finals[base.name]
            rows.append(_row(f"first world (seeds of {reading})", base, seeds, theirs))
        mine = finals[cond.name]
        rows.append(_row(reading, cond, seeds, mine))
        walls = verdicts.walls_then_robots(cond)
        if base is None or len(seeds) < 2:
            readings.append(Reading(reading, walls, seeds, None, None))
            continue
        comp = paired(np.array([mine[s] for s in seeds]), np.array([theirs[s] for s in seeds]))
        ours, first = (
            {t.seed: collisions.counterclockwise_share(t) for t in c.trials} for c in (cond, base)
        )
        ccw = paired(np.array([ours[s] for s in seeds]), np.array([first[s] for s in seeds]))
        readings.append(Reading(reading, walls, seeds, comp, ccw))
    return pd.DataFrame(rows), readings
