"""The screen of the paper's readings of the world (conf/world/, `+experiment=screen`):
each reading against the first world's no-curriculum trials on the same seeds.

A seed fixes the start poses' draws and every robot's first network in each world, so the
comparison is per seed (paired), as for the curriculum variants.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from mrbench.report import collisions, measures, stages, verdicts
from mrbench.report.aggregate import Condition, Experiment
from mrbench.report.stats import paired, smallest_p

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


def table(
    screen: Experiment, paper: Experiment | None, finals: Finals, paper_finals: Finals
) -> tuple[pd.DataFrame, list[str]]:
    """One row per reading and one for the first world on the seeds they share, and the
    paired comparisons of each reading with the first world."""
    base = paper.without_curriculum() if paper is not None else None
    rows, lines = [], []
    for cond in screen.conditions.values():
        reading = ",".join(p for p in cond.name.split(",") if not p.startswith("curriculum="))
        seeds = cond.seeds if base is None else sorted(set(cond.seeds) & set(base.seeds))
        if not seeds:
            continue
        if base is not None:
            theirs = paper_finals[base.name]
            rows.append(_row(f"first world (seeds of {reading})", base, seeds, theirs))
        mine = finals[cond.name]
        rows.append(_row(reading, cond, seeds, mine))
        walls = verdicts.walls_then_robots(cond)
        lines.append(f"- verdict (a), `{reading}`: **{walls.word}**: {walls.numbers}")
        if base is None or len(seeds) < 2:
            continue
        comp = paired(np.array([mine[s] for s in seeds]), np.array([theirs[s] for s in seeds]))
        ccw = paired(
            np.array(
                [collisions.counterclockwise_share(t) for t in cond.trials if t.seed in seeds]
            ),
            np.array(
                [collisions.counterclockwise_share(t) for t in base.trials if t.seed in seeds]
            ),
        )
        lines.append(
            f"- `{reading}` − first world, seeds {', '.join(map(str, seeds))}: final score "
            f"{comp.difference} steps, higher on {comp.wins} of {len(seeds)} (Wilcoxon p = "
            f"{comp.p_value:.3f}; the smallest {len(seeds)} seeds can give: "
            f"{smallest_p(len(seeds)):.3f}); counterclockwise windows "
            f"{100 * ccw.difference.value:+.1f} percentage points"
        )
    return pd.DataFrame(rows), lines


def section(
    screen: Experiment, paper: Experiment | None, finals: Finals, paper_finals: Finals
) -> list[str]:
    """summary.md's screen section."""
    shown, lines = table(screen, paper, finals, paper_finals)
    if shown.empty:
        return []
    base = paper.without_curriculum() if paper is not None else None
    where = (
        f"the first world's `{base.name}` trials of `{paper.name}` on the same seeds"
        if paper is not None and base is not None
        else "no first-world baseline (report it beside the paper experiment's trials)"
    )
    return [
        "",
        "## The screen: each reading of the paper's world against the first world",
        "",
        f"Without curriculum; baseline: {where}. Mean over seeds, 95 % bootstrap interval "
        "over seeds. Counterclockwise windows: three-robot training windows in which some "
        "robot's mean progress along the centre line was negative. Robot contacts count "
        "each contact once (the first world's: robot collisions / 2). Final score: mean "
        "test-run steps over the last evaluations (summary's Statistics).",
        "",
        *stages.markdown(shown),
        "",
        *lines,
    ]
