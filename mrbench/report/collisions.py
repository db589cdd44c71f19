"""Collisions as events: a wall collision is one robot's, a robot–robot contact is one
event however many robots it was charged to; per three-robot training window, as the
table of measures (measures.py) takes them for Fig. 6 and verdict (a).

Trials that store `contacts` (each contact once) give it exactly. The first world's
trials predate it: they store `robot`, each contact once per robot charged, and charged
both robots of every contact (`robots.contact=both`) unless one of them hit a wall in the
same step, so `robot / 2` is their contact count, to within those rare steps.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
import pandas as pd

from mrbench.report.aggregate import TrialData
from mrbench.report.stats import Paired

PHASES: Final = ("first", "middle", "last")  # thirds of three-robot training
JAMMED: Final = 0.9  # a window is jammed for a robot that collided on this share of its steps


def contacts(trial: TrialData) -> tuple[pd.Series, bool]:
    """Robot–robot contacts per training row, and whether the trial counted them (True) or
    they are `robot / 2` of a trial that charged both robots (False)."""
    train = trial.train
    if "contacts" in train:
        return train["contacts"].astype(float), True
    return train["robot"].astype(float) / 2, False


def everyone(present: pd.Series, trial: TrialData) -> pd.Series:
    """Whether each row's `present` robots are all the robots of the trial."""
    robots = set(trial.config["robots"]["agents"])
    return present.map(lambda p: set(str(p).split(",")) == robots)


def three_robot(trial: TrialData) -> pd.DataFrame:
    """The training rows with every robot present, with `contacts` as events."""
    full = everyone(trial.train["present"], trial)
    return trial.train[full].assign(contacts=contacts(trial)[0][full])


def per_window(trial: TrialData) -> pd.DataFrame:
    """`three_robot`'s rows with each count scaled to a whole window of train.window steps:
    a stage whose length is not a multiple of it ends in a short window (the toy
    experiments' do), which would otherwise count as a window with fewer collisions.
    Whole windows keep their counts exactly (x · w / w)."""
    rows = three_robot(trial)
    if "steps" not in rows:
        return rows  # the window's length was not stored: whole windows
    window = float(trial.config["train"]["window"])
    scale = window / rows["steps"].astype(float)
    for column in rows.columns:
        if column in ("wall", "robot", "contacts") or column.startswith(("wall_", "robot_")):
            rows[column] = rows[column].astype(float) * scale
    return rows


@dataclass(frozen=True)
class PhaseTest:
    """One condition's collisions per window by third, and the two paired differences."""

    walls: np.ndarray  # (S, 3) wall collisions per window, per seed and third
    robots: np.ndarray  # (S, 3) robot contacts per window
    walls_fall: Paired  # first − middle
    robots_fall: Paired  # middle − last
    counted: bool  # every trial counted its contacts (else robot / 2)


def counterclockwise_share(trial: TrialData) -> float:
    """The share of three-robot training windows in which some robot's mean progress along
    the centre line was negative: it drove counterclockwise, against §4.1. NaN for a trial
    that did not record progress."""
    rows = three_robot(trial)
    progress = rows.filter(like="progress_")
    if not len(rows) or progress.empty:
        return float("nan")
    return float((progress < 0).any(axis=1).mean())


def jammed_windows(trial: TrialData) -> float:
    """How many training windows had a robot collide (wall or robot) on at least `JAMMED`
    of the window's steps: robots wedged so that every restart leaves them where they hit.
    NaN for a trial without per-robot counts."""
    train = trial.train
    robots = [c.removeprefix("wall_") for c in train if c.startswith("wall_")]
    if not robots:
        return float("nan")
    none = pd.Series(0.0, index=train.index)
    hits = [train[f"wall_{a}"].fillna(0) + train.get(f"robot_{a}", none).fillna(0) for a in robots]
    worst = pd.concat(hits, axis=1).max(axis=1)  # (windows,)
    return float((worst >= JAMMED * train["steps"]).sum())
