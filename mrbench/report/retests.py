"""The final networks tested again (`mrbench retest`): each trial's mean test-run length
under its own protocol and under a changed one, on the same evaluations, grouped by the way
round the ring its robots drove at the end of training (`stages.direction_groups`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from mrbench.report import stages
from mrbench.report.aggregate import Experiment, TrialData
from mrbench.report.settings import settings
from mrbench.report.stats import (
    Comparison,
    Estimate,
    Paired,
    iqm,
    paired,
    paired_difference,
    prob_improvement,
)
from mrbench.sim.arena import HEADINGS
from mrbench.store.runs import AS_RUN, retest_name

HEADING = retest_name([f"test.heading={HEADINGS[1]}"])  # the starts turned round
AS_RUN_READING, WAY_ROUND_READING = "as run", "way round"  # the keys of `readings`


def changed(exp: Experiment) -> list[str]:
    """The retests with overrides that some trial has beside its `as-run` retest."""
    return sorted({n for t in exp.trials if AS_RUN in t.retests for n in t.retests} - {AS_RUN})


def pair(trial: TrialData, name: str) -> tuple[float, float] | None:
    """(as run, under `name`): mean test-run steps over the evaluations both retests ran."""
    if AS_RUN not in trial.retests or name not in trial.retests:
        return None
    base, other = trial.retests[AS_RUN], trial.retests[name]
    shared = sorted(set(base["eval"]) & set(other["eval"]))
    if not shared:
        return None
    mean = [float(t.loc[t["eval"].isin(shared), "steps"].mean()) for t in (base, other)]
    return mean[0], mean[1]


def table(exp: Experiment) -> pd.DataFrame:
    """Per retest, condition and way round: the trials' mean test-run steps as run and
    under the retest (mean [95 % bootstrap] over trials), and their paired difference."""
    trials = {(t.condition, t.seed): t for t in exp.trials}
    rows = []
    for name in changed(exp):
        for condition, groups in stages.direction_groups(exp).items():
            for way, seeds in sorted(groups.items()):
                pairs = {s: pair(trials[(condition, s)], name) for s in seeds}
                done = {s: p for s, p in pairs.items() if p is not None}
                if not done:
                    continue
                base, other = (np.array([p[i] for p in done.values()]) for i in (0, 1))
                rows.append(
                    {
                        "retest": name,
                        "condition": condition,
                        "way round": way,
                        "n": len(done),
                        "seeds": ", ".join(map(str, done)),
                        "as run": stages.band(list(base)),
                        "retest steps": stages.band(list(other)),
                        "difference": str(paired_difference(other, base))
                        if len(done) > 1
                        else f"{other[0] - base[0]:.1f}",
                    }
                )
    return pd.DataFrame(rows)


def by_seed(exp: Experiment, name: str) -> pd.DataFrame:
    """condition × seed: `as run → retest` mean steps (the section's per-trial detail)."""
    cells: dict[str, dict[int, str]] = {}
    for t in exp.trials:
        p = pair(t, name)
        if p is not None:
            cells.setdefault(t.condition, {})[t.seed] = f"{p[0]:.0f} → {p[1]:.0f}"
    return pd.DataFrame(cells).sort_index().fillna("–").rename_axis("seed").reset_index()


def matched(exp: Experiment, turn: bool = True) -> dict[str, dict[int, float]]:
    """condition → seed → the final networks' mean test-run steps tested heading the way
    round the trial's robots all drove at the end of training: counterclockwise where every
    robot drove against s (`−…`), as run otherwise (`turn=False`: as run everywhere, on the
    same evaluations). Trials without both retests are left out."""
    trials = {(t.condition, t.seed): t for t in exp.trials}
    out: dict[str, dict[int, float]] = {}
    for condition, groups in stages.direction_groups(exp).items():
        for way, seeds in groups.items():
            for s in seeds:
                p = pair(trials[(condition, s)], HEADING)
                if p is not None:
                    out.setdefault(condition, {})[s] = p[1] if turn and set(way) == {"−"} else p[0]
    return out


def readings(exp: Experiment) -> dict[str, dict[str, dict[int, float]]]:
    """The two readings of the final networks the report compares conditions on: as run,
    and each trial tested the way round its robots drove at the end (`matched`)."""
    return {AS_RUN_READING: matched(exp, turn=False), WAY_ROUND_READING: matched(exp)}


@dataclass(frozen=True)
class Reading:
    """The paper's two conditions on one reading of the final networks: each one's IQM,
    P(curriculum higher) over all their trials, and the paired comparison on the seeds both
    ran."""

    with_c: Estimate
    without: Estimate
    comp: Comparison
    same: Paired  # on the seeds both ran


def compared(exp: Experiment) -> dict[str, Reading] | None:
    """reading → `Reading`, for each reading under which both of the paper's conditions
    have at least 2 trials; None where the experiment lacks one of them."""
    papers = [exp.paper(c) for c in settings().paper_conditions]  # (without, with)
    if any(cond is None for cond in papers):
        return None
    found = {}
    for reading, scores in readings(exp).items():
        without, with_c = (scores.get(cond.name, {}) for cond in papers)
        if min(len(with_c), len(without)) < 2:
            continue
        x, y = np.array(list(with_c.values())), np.array(list(without.values()))
        shared = sorted(set(with_c) & set(without))
        same = paired(*(np.array([c[s] for s in shared]) for c in (with_c, without)))
        found[reading] = Reading(iqm(x), iqm(y), prob_improvement(x, y), same)
    return found
