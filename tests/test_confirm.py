"""The confirmatory plan's tests (mrbench/report/confirm.py) on constructed stores whose
answers are known, and Holm and the fall centre by hand."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from mrbench.report import confirm
from mrbench.report.aggregate import Condition, Experiment, TrialData
from mrbench.report.verdicts import walls_then_robots

AGENTS = {"slow": 0.5, "fast_1": 1.0, "fast_2": 1.0}
WINDOWS = 80  # 40,000 steps of 500


def _config(curriculum: str) -> dict:
    return {
        "robots": {"agents": AGENTS, "diameter": 0.22},
        "train": {"window": 500},
        "curriculum": {"name": curriculum},
    }


def _trial(
    curriculum: str,
    seed: int,
    walls: np.ndarray,
    contacts: np.ndarray,
    scores: np.ndarray,
    passes: float,
) -> TrialData:
    """A trial of 40,000 environment steps: `walls`, `contacts` per window (80,),
    `scores` per evaluation (80,), 10 test runs an evaluation with `passes` each on
    average. The curriculum's first 20 windows are the slow robot's alone."""
    steps = 500 * np.arange(1, WINDOWS + 1)
    solo = np.arange(WINDOWS) < (20 if curriculum == "slow_first" else 0)
    multi = np.cumsum(np.where(solo, 0, 500))
    present = np.where(solo, "slow", ",".join(AGENTS))
    train = pd.DataFrame(
        {
            "env_step": steps,
            "multi_step": multi,
            "present": present,
            "wall": walls,
            "contacts": contacts,
            "robot": 2 * contacts,
        }
    )
    rng = np.random.default_rng(seed)
    runs = pd.DataFrame(
        {
            "eval": np.repeat(np.arange(WINDOWS), 10),
            "env_step": np.repeat(steps, 10),
            "multi_step": np.repeat(multi, 10),
            "present": np.repeat(present, 10),
            "steps": np.repeat(scores, 10),
            "passes": rng.poisson(passes, 10 * WINDOWS),
        }
    )
    name = "curriculum=none,train.steps=40000" if curriculum == "none" else "curriculum=slow_first"
    return TrialData(Path("/nowhere"), "confirm", name, seed, {}, _config(curriculum), train, runs)


def _store(
    contacts_at: float, passes: float = 1.0, lead: float = 0.0, seeds: range = range(10, 20)
) -> Experiment:
    """Walls fall with a time constant of 4 windows from the start; contacts fall at the
    same pace from window `contacts_at` (0: the same shape at the same time). The
    curriculum's scores lead by `lead` steps. Seed-to-seed noise on every series."""
    exp = Experiment("confirm")
    t = np.arange(WINDOWS)
    for curriculum in ("none", "slow_first"):
        trials = []
        for seed in seeds:
            rng = np.random.default_rng(seed)
            tau = 4 * rng.uniform(0.8, 1.2)
            walls = 2 + 10 * np.exp(-t / tau) + rng.uniform(0, 0.2, WINDOWS)
            late = np.clip(t - contacts_at, 0, None)
            contacts = 1 + 4 * np.exp(-late / tau) + rng.uniform(0, 0.2, WINDOWS)
            scores = 100 + 3 * t + rng.normal(0, 5, WINDOWS)
            if curriculum == "slow_first":
                scores = scores + lead
            trials.append(_trial(curriculum, seed, walls, contacts, scores, passes))
        exp.conditions[trials[0].condition] = Condition(trials[0].condition, trials)
    return exp


def test_walls_and_contacts_falling_together_are_not_reproduced() -> None:
    """The same shape at the same time: the earlier criterion (thirds, any decline) calls
    it reproduced; the plan's (a) must not. Fails on an (a) that tests only that both
    fall, or that compares fall sizes instead of their timing."""
    exp = _store(contacts_at=0)
    old = walls_then_robots(exp.conditions["curriculum=none,train.steps=40000"])
    assert old.word == "reproduced"
    analysis = confirm.analyse(exp, confirmatory=True)
    assert analysis is not None
    by = {t.key: t for t in analysis.tests}
    assert by["a1"].direction > 0 and by["a2"].direction > 0  # both fall
    assert confirm.claim_verdicts(analysis)["a"] != "reproduced"


def test_contacts_falling_after_the_walls_are_reproduced() -> None:
    """Walls from the start, contacts from window 30: (a) reproduced. Fails on an (a) that
    could never be reproduced (the wrong sign of a3, or its p taken as the smallest)."""
    analysis = confirm.analyse(_store(contacts_at=30), confirmatory=True)
    assert analysis is not None
    assert confirm.claim_verdicts(analysis)["a"] == "reproduced"


def test_the_readings_of_c_and_the_null_margin_of_b() -> None:
    """Scores rise 3 steps per evaluation with environment steps in both conditions. A
    curriculum 40 ahead leads on all three readings; 40 behind, it trails at equal
    environment steps and budget, yet leads on three-robot steps, which credit it its
    10,000 solo steps (60 on this curve). A store without passes is (b) not reproduced,
    one with a pass a run reproduced. Fails on readings that swap the two step axes, or
    that read the no-curriculum trial beyond its 30,000-step prefix on three-robot steps."""
    words = confirm.claim_verdicts(confirm.analyse(_store(30, passes=1.0, lead=40), True))
    assert words == dict.fromkeys(confirm.FAMILY, "reproduced")
    none = confirm.claim_verdicts(confirm.analyse(_store(30, passes=0.0, lead=-40), True))
    assert none["b"] == "not reproduced"
    assert (none["c1"], none["c2"], none["c3"]) == ("reproduced", *["not reproduced"] * 2)


def test_nothing_is_computed_before_every_trial_of_the_plan_is_in() -> None:
    exp = _store(contacts_at=30)
    exp.conditions["curriculum=slow_first"].trials.pop()
    text = "\n".join(confirm.markdown(exp, True, "abc"))
    assert "19 of 20 trials complete" in text and "reproduced" not in text


def test_holm_by_hand() -> None:
    # sorted 0.005·4 = 0.02, 0.01·3 = 0.03, 0.03·2 = 0.06, then 0.04·1 kept at 0.06
    assert confirm.holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_the_fall_centre_by_hand() -> None:
    # last third's level 2; excess 8, 4 then 0: half of 12 is reached in the first window
    assert confirm.fall_centre(np.array([10, 6, 2, 2, 2, 2]), 500) == 500
    assert confirm.fall_centre(np.array([2, 2, 10, 2, 2, 2]), 500) == 1500
    assert np.isnan(confirm.fall_centre(np.array([2, 2, 2, 2, 2, 2]), 500))


def test_an_intersection_of_tests_takes_the_largest_p_or_any_against() -> None:
    parts = [confirm.Test(k, "", "", "", 1.0, p) for k, p in (("x", 0.01), ("y", 0.03))]
    assert confirm.every("a", "", parts).p == 0.03
    against = [*parts, confirm.Test("z", "", "", "", -1.0, 0.2)]
    combined = confirm.every("a", "", against)
    assert (combined.p, combined.direction) == (0.2, -1.0)


ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("report", sorted(ROOT.glob("reports/*/plan_tests.md")), ids=str)
def test_no_committed_verdict_moves_with_the_bootstraps_seed(report: Path) -> None:
    """The one interval edge a verdict reads, (b)'s upper edge against the null margin,
    lies at least 5 Monte-Carlo errors from it in every committed report (or is absent):
    another bootstrap seed cannot move it across. The rank tests do not resample."""
    import re

    found = re.search(
        r"null margin: (\S+) ± (\S+) \(Monte-Carlo error\) against (\S+)", report.read_text()
    )
    assert found, "the report no longer prints (b)'s upper edge with its error"
    edge, error, margin = (float(x) for x in found.groups())
    assert abs(edge - margin) > 5 * error


def test_an_intervals_monte_carlo_error_is_the_spread_of_its_edges_over_seeds() -> None:
    """Fails if the error were taken from one seed, or the edges of other seeds moved
    further than a few errors (the bootstrap not seeded by `bootstrap_seed`)."""
    values = np.random.default_rng(3).normal(size=10)
    est = confirm.interval(values)
    assert est.error > 0 and est.low < values.mean() < est.high
    again = confirm.interval(values)
    assert (again.low, again.high) == (est.low, est.high)  # a pure function of the values
    low, high = confirm._edges(values, 99)
    assert abs(low - est.low) < 5 * est.error and abs(high - est.high) < 5 * est.error
