"""The curriculum variants (two more readings of §2.3 and §4.2) beside the paper's two
conditions, on the seeds they share: a seed fixes the world and every robot's first
network in each condition, so the comparison is per seed (paired)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from mrbench.report import stages
from mrbench.report.aggregate import Experiment
from mrbench.report.settings import settings
from mrbench.report.stats import paired, smallest_p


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


def comparisons(table: pd.DataFrame) -> list[str]:
    """Per variant and paper condition: the paired mean difference of final scores with
    its interval, on how many of the shared seeds the variant scores higher, and the
    signed-rank test's p beside the smallest p that many seeds can give."""
    lines = []
    for variant, rows in table.groupby("variant", sort=False):
        for curriculum in settings().paper_conditions:
            both = rows.dropna(subset=[curriculum])
            if both.empty:
                continue
            comp = paired(both["final"].to_numpy(), both[curriculum].to_numpy())
            lines.append(
                f"- `{variant}` − `{curriculum}`, same seeds: {comp.difference} steps; "
                f"higher on {comp.wins} of {len(both)} seeds; Wilcoxon signed-rank p = "
                f"{comp.p_value:.3f} (the smallest {len(both)} seeds can give: "
                f"{smallest_p(len(both)):.3f})"
            )
    return lines


def markdown(table: pd.DataFrame) -> list[str]:
    """The side-by-side table (scores to 0.1 step) and its comparisons."""
    if table.empty:
        return []
    shown = table.copy()
    for column in ["final", *settings().paper_conditions]:
        shown[column] = shown[column].map(lambda v: "–" if np.isnan(v) else f"{v:.1f}")
    return [*stages.markdown(shown), "", *comparisons(table)]
