"""The per-seed measures every section, figure and verdict reads, computed from a
trial's evaluations: final score, learning area, steps to the target, and how much of the
seeds' spread an evaluation's own noise explains."""

from __future__ import annotations

import numpy as np
import pandas as pd

from mrbench.report import figures
from mrbench.report.aggregate import Condition, Experiment
from mrbench.report.settings import settings
from mrbench.report.stats import first_reaching


def last_evaluations(cond: Condition) -> list[pd.Series]:
    """Per trial: the mean test-run steps of its last `final_evals` evaluations with all
    robots."""
    return [
        figures.eval_means(t).query("~solo")["steps"].iloc[-settings().final_evals :]
        for t in cond.trials
    ]


def final_scores(cond: Condition) -> np.ndarray:
    """Per trial: the mean test-run steps of its last evaluations with all robots."""
    return np.array([last.mean() for last in last_evaluations(cond)])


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


def finals_by_seed(exp: Experiment) -> dict[str, dict[int, float]]:
    """condition → seed → final score (`final_scores`)."""
    return {
        c.name: dict(zip((t.seed for t in c.trials), final_scores(c), strict=True))
        for c in exp.conditions.values()
    }


def learning_area(cond: Condition) -> np.ndarray:
    """Per trial: `figures.area`, (c)'s measure (higher = faster)."""
    return np.array([figures.area(t) for t in cond.trials])


def steps_to_target(cond: Condition) -> dict[str, float]:
    """Steps until the mean curve (over seeds) first reaches the target, both ways."""
    df = pd.concat([figures.eval_means(t).assign(seed=t.seed) for t in cond.trials])
    df = (
        df[~df["solo"]]
        .groupby("eval")
        .agg(
            env_step=("env_step", "first"),
            multi_step=("multi_step", "first"),
            steps=("steps", "mean"),
        )
    )
    return {
        axis: first_reaching(df[axis], df["steps"], settings().target_steps)
        for axis in ("multi_step", "env_step")
    }
