"""The three verdicts, each an object: the claim, the word, the paper's own words, the
criterion that gives the word, and the numbers it read (as printed and as numbers)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Final

import numpy as np
import pandas as pd

from mrbench.report import measures
from mrbench.report.aggregate import Condition, Experiment
from mrbench.report.settings import settings
from mrbench.report.stats import Paired, prob_improvement


@dataclass(frozen=True)
class Verdict:
    claim: str  # the paper's claim as the report names it, "(a) …"
    word: str  # reproduced, not reproduced (why), inconclusive, per condition
    numbers: str  # what the word rests on, as summary.md prints it
    paper: str  # the paper's words
    criterion: str  # the rule that gives the word
    values: dict[str, float] = field(default_factory=dict)  # the numbers the rule read


@dataclass(frozen=True)
class Claim:
    claim: str
    paper: str
    criterion: str

    def give(self, word: str, numbers: str, values: dict[str, float] | None = None) -> Verdict:
        return Verdict(self.claim, word, numbers, self.paper, self.criterion, values or {})


# §4.2, as verdict (a) reads it:
PAPER_A: Final = (
    '"The number of collisions with walls decreased at the beginning of learning, and the '
    'number of collisions with other robots decreased after the middle stage of learning."'
)
CRITERION_A: Final = (
    "per seed, collisions per window in each third of three-robot training; reproduced "
    "when wall collisions fall from the first third to the middle one and robot contacts "
    "from the middle third to the last one, each mean paired difference with its 95 % "
    "bootstrap interval over seeds above 0"
)


PAPER_B: Final = (
    '"The fast two robots acquired behavior to overtake the slow robot." (§5; '
    '§4.1: "It is expected that the fast two robots acquire behavior to overtake the slow '
    'robot.")'
)
CRITERION_B: Final = (
    "overtakes per test run (a fast robot passing the slow one, both going clockwise; the "
    "first world's trials, which lack `contacts` in train.csv, counted head-on crossings "
    "too) over the late evaluations; reproduced when some condition's mean has its 95 % band over "
    "seeds above 0, not reproduced when every condition's mean is 0"
)
PAPER_C: Final = (
    '"From Figure 9, we can see that curriculum learning accelerates behavior learning."'
)
CRITERION_C: Final = (
    "each seed's mean test-run steps over all three-robot evaluations (the area under its "
    "Fig. 9 curve); reproduced when P(curriculum > no curriculum) > 0.5 with a two-sided "
    "Mann–Whitney p below the report's alpha, not reproduced when < 0.5 with such a p"
)


A: Final = Claim(
    "(a) wall collisions fall early, robot collisions after the middle stage",
    PAPER_A,
    CRITERION_A,
)
B: Final = Claim("(b) fast robots overtake the slow one", PAPER_B, CRITERION_B)
C: Final = Claim("(c) the curriculum speeds learning up", PAPER_C, CRITERION_C)


def _thirds(values: np.ndarray) -> str:
    return " / ".join(f"{v:.1f}" for v in values.mean(axis=0))


def _difference(p: Paired, n: int) -> str:
    d = p.difference
    return f"{d.value:+.1f} [{d.low:+.1f}, {d.high:+.1f}], lower on {p.wins} of {n} seeds"


def walls_then_robots(cond: Condition | None) -> Verdict:
    """Verdict (a) on `cond`, the no-curriculum trials."""
    if cond is None or len(cond.trials) < 2:
        return A.give("inconclusive", "needs the no-curriculum trials of at least 2 seeds")
    test = measures.phase_test(cond)
    n = len(cond.trials)
    unit = "contacts" if test.counted else "contacts (robot collisions / 2)"
    numbers = (
        f"per window by third, walls {_thirds(test.walls)}, robot {unit} "
        f"{_thirds(test.robots)} (n = {n}); walls first − middle "
        f"{_difference(test.walls_fall, n)}; robots middle − last "
        f"{_difference(test.robots_fall, n)}"
    )
    walls, robots = test.walls_fall.difference, test.robots_fall.difference
    values = {"n": n, "walls_fall": walls.value, "walls_fall_low": walls.low}
    values |= {"robots_fall": robots.value, "robots_fall_low": robots.low}
    if walls.low > 0 and robots.low > 0:
        return A.give("reproduced", numbers, values)
    missing = [what for what, d in (("walls", walls), ("robots", robots)) if not d.low > 0]
    return A.give(f"not reproduced ({' and '.join(missing)} do not fall)", numbers, values)


def _band_edge(x: float) -> str:
    return "none: one seed" if np.isnan(x) else f"{x:.2f}"


def overtakes(table: pd.DataFrame) -> Verdict:
    """Verdict (b) on `figures.overtake_table`: overtakes per test run, late evaluations."""
    if table.empty:
        return B.give("inconclusive", "no evaluation with all robots")
    late, n_late = [], settings().late
    for _, rows in table.groupby("condition"):
        part = rows.iloc[-n_late(len(rows)) :]
        late.append(
            f"{rows['condition'].iloc[0]}: {part['overtakes_mean'].mean():.2f} per test run "
            f"(lower band {_band_edge(part['overtakes_low'].mean())})"
        )
    lows = table.groupby("condition").apply(
        lambda r: r.iloc[-n_late(len(r)) :]["overtakes_low"].mean()
    )
    means = table.groupby("condition").apply(
        lambda r: r.iloc[-n_late(len(r)) :]["overtakes_mean"].mean()
    )
    part = "third" if settings().late_part == 3 else f"1/{settings().late_part}"
    numbers = f"late evaluations (last {part}): " + "; ".join(late)
    values = {f"{c}_mean": float(m) for c, m in means.items()}
    values |= {f"{c}_low": float(x) for c, x in lows.items()}
    if (lows > 0).any():
        return B.give("reproduced", numbers, values)
    if (means == 0).all():
        return B.give("not reproduced", numbers, values)
    return B.give("inconclusive", numbers, values)


def curriculum(with_c: Condition | None, without: Condition | None) -> Verdict:
    """Verdict (c): the curriculum's learning areas against those without one."""
    if with_c is None or without is None:
        return C.give("inconclusive", "needs both conditions")
    comp = prob_improvement(measures.learning_area(with_c), measures.learning_area(without))
    numbers = (
        f"P(curriculum learns faster) = {comp.probability:.2f} "
        f"(Mann–Whitney p = {comp.p_value:.3f}, n = {comp.n_x} vs {comp.n_y}) "
        "on the mean test-run steps over all three-robot evaluations"
    )
    values = {"probability": comp.probability, "p": comp.p_value}
    values |= {"n_with": comp.n_x, "n_without": comp.n_y}
    if np.isnan(comp.p_value) or comp.p_value >= settings().alpha:
        return C.give("inconclusive", numbers, values)
    word = "reproduced" if comp.probability > 0.5 else "not reproduced"
    return C.give(word, numbers, values)


def verdicts(exp: Experiment, overtake_table: pd.DataFrame) -> list[Verdict]:
    """The three verdicts of one experiment, (c) once per curriculum it sets against none;
    `overtake_table` is figures.overtake_table(exp)."""
    with_c, without = exp.with_curriculum(), exp.without_curriculum()
    several = without is None and any(
        c.curriculum == settings().paper_conditions[0] for c in exp.conditions.values()
    )
    walls = (
        walls_then_robots(without)
        if not several  # several no-curriculum conditions, none of them the paper's (the screen)
        else A.give("per condition", "several no-curriculum conditions: each in the screen section")
    )
    return [
        walls,
        overtakes(overtake_table),
        *(
            dataclasses.replace(
                curriculum(cond, without),
                claim=C.claim + ("" if cond is with_c else f" (`{cond.name}`)"),
            )
            for cond in exp.curricula() or [None]
        ),
    ]
