"""The curriculum variants (two more readings of §2.3 and §4.2) beside the paper's two
conditions, on the seeds they share: a seed fixes the world and every robot's first
network in each condition, so the comparison is per seed (paired)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from mrbench.report.aggregate import Experiment
from mrbench.report.settings import settings
from mrbench.report.stats import Paired, paired


def side_by_side(exp: Experiment, finals: dict[str, dict[int, float]]) -> pd.DataFrame:
    """One row per variant and seed it ran: its final score beside those of the paper's
    conditions on that seed (`finals`: condition → seed → final score; seeds a variant
    lacks a score for are left out)."""
    paper = {c: cond.name for c in settings().paper_conditions if (cond := exp.paper(c))}
    if not paper:  # nothing to set them beside (the screen: its own section)
        return pd.DataFrame()
    rows = []
    for cond in exp.conditions.values():
        if exp.is_paper(cond):
            continue
        for seed in cond.seeds:
            if seed not in finals.get(cond.name, {}):
                continue
            variant = cond.name.removeprefix("curriculum=")  # slow_first_best, none,world=first
            row = {"variant": variant, "seed": seed, "final": finals[cond.name][seed]}
            for curriculum in settings().paper_conditions:
                name = paper.get(curriculum)
                row[curriculum] = finals.get(name, {}).get(seed, np.nan) if name else np.nan
            rows.append(row)
    return pd.DataFrame(rows)


def pairs(table: pd.DataFrame) -> list[tuple[str, str, int, Paired]]:
    """Per variant and paper condition: (variant, condition, the seeds both ran, the paired
    comparison of their final scores)."""
    found = []
    for variant, rows in table.groupby("variant", sort=False):
        for curriculum in settings().paper_conditions:
            both = rows.dropna(subset=[curriculum])
            if not both.empty:
                comp = paired(both["final"].to_numpy(), both[curriculum].to_numpy())
                found.append((str(variant), curriculum, len(both), comp))
    return found


def shown(table: pd.DataFrame) -> pd.DataFrame:
    """The side-by-side table with its scores to 0.1 step ("–": not run)."""
    shown = table.copy()
    for column in ["final", *settings().paper_conditions]:
        shown[column] = shown[column].map(lambda v: "–" if np.isnan(v) else f"{v:.1f}")
    return shown
