"""The one table of measures a report reads, and the per-seed numbers taken from it.

Each condition's rows are computed once from its trials' tables: condition, seed, measure,
axis, step, value. Evaluation curves have a row per evaluation on each of the three axes
(the evaluation's number, its environment step, its three-robot step), training counts a
row per three-robot window, and a trial's own measures (final score, learning area) a row
at its last environment step. Every figure and verdict of summary.md, and every section's
final scores, read their per-seed numbers here, so each is computed one way, once. Two
readers keep to the trials' own tables: the stage tables (`stages`), whose grain is a
stage and a robot, which this table does not keep; and the confirmatory plan's tests
(`confirm`), frozen with the plan before this table was written.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
import pandas as pd

from mrbench.report import collisions
from mrbench.report.aggregate import Condition, Experiment, TrialData
from mrbench.report.settings import settings
from mrbench.report.stats import (
    Comparison,
    Estimate,
    Power,
    first_reaching,
    iqm,
    paired,
    prob_improvement,
    sized,
)

COLUMNS: Final = ("condition", "seed", "measure", "axis", "step", "value")
TEST_STEPS: Final = "test-run steps"  # mean over an evaluation's test runs, all robots
ALONE_STEPS: Final = "test-run steps alone"  # … in a curriculum's first stage
OVERTAKES: Final = "overtakes"  # of the slow robot, mean per test run, all robots
WALL: Final = "wall"  # wall collisions per three-robot window (whole windows, per_window)
CONTACTS: Final = "contacts"  # robot–robot contacts per three-robot window, one per event
FINAL: Final = "final score"  # mean test-run steps of the last final_evals evaluations
AREA: Final = "learning area"  # mean test-run steps over every evaluation with all robots
CURVE_AXES: Final = ("eval", "env_step", "multi_step")
WINDOW_AXIS: Final = "multi_step"


Part = tuple[str, str, object, object]  # (measure, axis, steps, values) of one trial


def _parts(trial: TrialData) -> list[Part]:
    """One trial's rows of the table, as (measure, axis, steps, values) columns."""
    counted = {"steps": ("steps", "mean")}
    if "overtakes" in trial.evals:  # a table built by hand may lack it
        counted["overtakes"] = ("overtakes", "mean")
    means = trial.evals.groupby("eval").agg(
        env_step=("env_step", "first"),
        multi_step=("multi_step", "first"),
        present=("present", "first"),
        **counted,
    )  # (E,) per evaluation
    alone = ~collisions.everyone(means["present"], trial)
    parts: list[Part] = []
    for measure, column, solo in (
        (TEST_STEPS, "steps", False),
        (ALONE_STEPS, "steps", True),
        (OVERTAKES, "overtakes", False),
    ):
        if column not in means:
            continue
        curve = means[alone == solo]
        for axis in CURVE_AXES:
            steps = curve.index if axis == "eval" else curve[axis]
            parts.append((measure, axis, steps, curve[column]))
    windows = collisions.per_window(trial)
    for measure in (WALL, CONTACTS):
        parts.append((measure, WINDOW_AXIS, windows["multi_step"], windows[measure]))
    full = means.loc[~alone, "steps"]
    last = [int(trial.evals["env_step"].max())]
    parts.append((FINAL, "env_step", last, [full.iloc[-settings().final_evals :].mean()]))
    parts.append((AREA, "env_step", last, [full.mean()]))
    return parts


def _table(cond: Condition) -> pd.DataFrame:
    """The condition's table from its trials' parts, built as one frame: a frame per part
    took most of the table's time."""
    columns: dict[str, list[np.ndarray]] = {c: [] for c in COLUMNS}
    for trial in cond.trials:
        for measure, axis, steps, values in _parts(trial):
            step = np.asarray(steps, dtype=np.int64)
            n = len(step)
            columns["condition"].append(np.full(n, cond.name, dtype=object))
            columns["seed"].append(np.full(n, trial.seed, dtype=np.int64))
            columns["measure"].append(np.full(n, measure, dtype=object))
            columns["axis"].append(np.full(n, axis, dtype=object))
            columns["step"].append(step)
            columns["value"].append(np.asarray(values, dtype=np.float64))
    return pd.DataFrame({c: np.concatenate(v) if v else [] for c, v in columns.items()})


def of(cond: Condition) -> pd.DataFrame:
    """The condition's rows of the table, and their positions by (seed, measure, axis),
    computed once per condition."""
    if cond.measures is None:
        cond.measures = _table(cond)
        cond.index = cond.measures.groupby(["seed", "measure", "axis"], sort=False).indices
    return cond.measures


def _select(cond: Condition, seed: int, measure: str, axis: str) -> tuple[np.ndarray, np.ndarray]:
    """One trial's rows of one measure on one axis, in the table's order: their steps
    (R,) int64 and values (R,) float64 (arrays: a frame's rows took most of the time)."""
    table = of(cond)
    rows = cond.index.get((seed, measure, axis), np.empty(0, dtype=np.int64))
    return table["step"].to_numpy()[rows], table["value"].to_numpy()[rows]


def curve(cond: Condition, trial: TrialData, measure: str) -> pd.DataFrame:
    """One trial's evaluation curve of `measure`: indexed by evaluation, its environment
    and three-robot steps and the value."""
    parts = {axis: _select(cond, trial.seed, measure, axis) for axis in CURVE_AXES}
    return pd.DataFrame(
        {
            "env_step": parts["env_step"][0],
            "multi_step": parts["multi_step"][0],
            "value": parts["eval"][1],
        },
        index=pd.Index(parts["eval"][0], name="eval"),
    )


def windows(cond: Condition, trial: TrialData, measure: str) -> pd.Series:
    """One trial's count of `measure` (WALL, CONTACTS) per three-robot window, indexed by
    the window's three-robot step."""
    steps, values = _select(cond, trial.seed, measure, WINDOW_AXIS)
    return pd.Series(values, index=pd.Index(steps))


def own(cond: Condition, trial: TrialData, measure: str) -> float:
    """A trial's own measure (FINAL, AREA)."""
    return float(_select(cond, trial.seed, measure, "env_step")[1][0])


def per_trial(cond: Condition, measure: str) -> np.ndarray:
    """A trial's own measure (FINAL, AREA), one per trial in the condition's order."""
    return np.array([own(cond, t, measure) for t in cond.trials])


def last_evaluations(cond: Condition) -> list[pd.Series]:
    """Per trial: the mean test-run steps of its last `final_evals` evaluations with all
    robots."""
    return [
        curve(cond, t, TEST_STEPS)["value"].iloc[-settings().final_evals :] for t in cond.trials
    ]


def final_scores(cond: Condition) -> np.ndarray:
    """Per trial: the mean test-run steps of its last evaluations with all robots."""
    return per_trial(cond, FINAL)


def evaluation_noise_share(cond: Condition) -> float:
    """How much of the seeds' variance of final scores the spread between a trial's own
    last evaluations explains: the variance of their mean, averaged over trials, over the
    variance between the trials' final scores. A share, so at most 1: where the noise alone
    predicts more variance than the seeds show, it explains all of it (NaN below two trials
    or two evaluations, or where neither varies)."""
    lasts = last_evaluations(cond)
    if len(lasts) < 2 or min(len(last) for last in lasts) < 2:
        return float("nan")
    within = float(np.mean([last.var(ddof=1) / len(last) for last in lasts]))
    between = float(np.var(final_scores(cond), ddof=1))
    if between <= 0:
        return 1.0 if within > 0 else float("nan")
    return min(within / between, 1.0)


def final_iqm(cond: Condition) -> Estimate:
    """The IQM of the condition's final scores over seeds, with its bootstrap interval."""
    return iqm(final_scores(cond))


@dataclass(frozen=True)
class Against:
    """A curriculum condition against no curriculum on final scores: P(curriculum > none),
    what these seeds can tell apart, and the share of each condition's variance between
    seeds that its evaluation noise explains."""

    comparison: Comparison
    power: Power | None  # None below 2 seeds a side
    noise_with: float
    noise_without: float


def against(with_c: Condition, without: Condition) -> Against:
    """`with_c` against `without` on final scores (Against)."""
    x, y = final_scores(with_c), final_scores(without)
    return Against(
        prob_improvement(x, y),
        sized(x, y, settings().alpha, settings().power),
        evaluation_noise_share(with_c),
        evaluation_noise_share(without),
    )


def finals_by_seed(exp: Experiment) -> dict[str, dict[int, float]]:
    """condition → seed → final score (`final_scores`)."""
    return {
        c.name: dict(zip((t.seed for t in c.trials), final_scores(c), strict=True))
        for c in exp.conditions.values()
    }


def learning_area(cond: Condition) -> np.ndarray:
    """Per trial: the mean test-run steps over every evaluation with all robots, the area
    under its Fig. 9 curve that verdict (c) compares (higher = learned faster)."""
    return per_trial(cond, AREA)


def steps_to_target(cond: Condition) -> dict[str, float]:
    """Steps until the mean curve (over seeds) first reaches the target, both ways."""
    df = pd.concat([curve(cond, t, TEST_STEPS) for t in cond.trials]).groupby(level="eval")
    mean = df.agg(
        env_step=("env_step", "first"),
        multi_step=("multi_step", "first"),
        steps=("value", "mean"),
    )
    return {
        axis: first_reaching(mean[axis], mean["steps"], settings().target_steps)
        for axis in ("multi_step", "env_step")
    }


def by_third(cond: Condition, trial: TrialData, measure: str) -> np.ndarray:
    """The mean per window of `measure` (WALL, CONTACTS) in each third of three-robot
    training. (3,)."""
    rows = _select(cond, trial.seed, measure, WINDOW_AXIS)[1]
    return np.array([part.mean() for part in np.array_split(rows, len(collisions.PHASES))])


def phase_test(cond: Condition) -> collisions.PhaseTest:
    """One condition's collisions per window by third, and verdict (a)'s two paired falls."""
    walls = np.array([by_third(cond, t, WALL) for t in cond.trials])
    robots = np.array([by_third(cond, t, CONTACTS) for t in cond.trials])
    return collisions.PhaseTest(
        walls,
        robots,
        paired(walls[:, 0], walls[:, 1]),
        paired(robots[:, 1], robots[:, 2]),
        all(collisions.contacts(t)[1] for t in cond.trials),
    )
