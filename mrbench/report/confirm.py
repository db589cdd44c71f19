"""The confirmatory plan's tests (docs/preregistration.md): each claim tested once, on
the plan's seeds, with Holm's correction over the whole family.

Every number here is a function of train.csv and eval.csv and of conf/report/confirm.yaml;
`mrbench report` prints the plan's commit beside it. The same tests applied to another
experiment (the seeds that chose the analysis) are labelled exploratory.
"""

from __future__ import annotations

import dataclasses
import functools
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Final

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from scipy import stats

from mrbench.config import CONF_DIR
from mrbench.report.aggregate import Condition, Experiment, TrialData
from mrbench.report.collisions import three_robot
from mrbench.report.passes import last_traced

FAMILY: Final = ("a", "b", "c1", "c2", "c3")  # the tests Holm corrects over
REPRODUCED: Final = "reproduced"
NOT_REPRODUCED: Final = "not reproduced"
INCONCLUSIVE: Final = "inconclusive"


@dataclass(frozen=True)
class Plan:
    experiment: str
    seeds: list[int]
    curriculum: str
    none: str
    paper_steps: int
    budget_steps: int
    final_evals: int
    late_part: int
    alpha: float
    null_passes: float
    resamples: int
    level: float
    bootstrap_seed: int
    mc_seeds: int


@functools.cache
def plan() -> Plan:
    """conf/report/confirm.yaml, as committed with the plan."""
    data = OmegaConf.to_container(OmegaConf.load(CONF_DIR / "report" / "confirm.yaml"))
    assert isinstance(data, dict)
    return Plan(**data)  # type: ignore[arg-type]


def plan_commit() -> str:
    """The commit that added docs/preregistration.md: the plan, fixed before its trials."""
    root = CONF_DIR.parents[1]
    try:
        out = subprocess.run(
            [
                "git",
                "-C",
                str(root),
                "log",
                "--diff-filter=A",
                "--format=%H",
                "--",
                "docs/preregistration.md",
            ],
            capture_output=True,
            text=True,
            check=True,
            timeout=30,
        ).stdout.split()
    except (OSError, subprocess.SubprocessError):
        out = []
    return out[-1] if out else "unknown (not a git checkout, or the plan not committed)"


# --- intervals -------------------------------------------------------------------------


@dataclass(frozen=True)
class Interval:
    """Mean over seeds, its percentile-bootstrap interval, and each edge's Monte-Carlo
    error (the spread of that edge over `mc_seeds` further bootstrap seeds)."""

    mean: float
    low: float
    high: float
    error: float  # the larger of the two edges' errors
    n: int

    def __str__(self) -> str:
        if np.isnan(self.low):
            return f"{self.mean:.2f} (n = {self.n}, no interval)"
        return f"{self.mean:.2f} [{self.low:.2f}, {self.high:.2f}] (n = {self.n})"


def _edges(values: np.ndarray, seed: int) -> tuple[float, float]:
    p = plan()
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(values), size=(p.resamples, len(values)))  # (B, n)
    means = values[picks].mean(axis=1)
    tail = (1 - p.level) / 2
    low, high = np.quantile(means, [tail, 1 - tail])
    return float(low), float(high)


def interval(values: np.ndarray) -> Interval:
    """The mean of `values` (one per seed) with its bootstrap interval; no interval below
    two seeds."""
    values = np.asarray(values, dtype=np.float64)
    values = values[~np.isnan(values)]
    n = len(values)
    if n < 2:
        mean = float(values.mean()) if n else float("nan")
        return Interval(mean, float("nan"), float("nan"), float("nan"), n)
    p = plan()
    low, high = _edges(values, p.bootstrap_seed)
    others = np.array([_edges(values, p.bootstrap_seed + 1 + k) for k in range(p.mc_seeds)])
    error = float(others.std(axis=0, ddof=1).max()) if p.mc_seeds > 1 else float("nan")
    return Interval(float(values.mean()), low, high, error, n)


# --- per-trial measures ----------------------------------------------------------------


def prefix(trial: TrialData, steps: int) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The trial's train and eval rows up to environment step `steps` (a no-curriculum
    trial's first 30,000 steps are the 30,000-step condition: tests/test_trial.py)."""
    return (
        trial.train[trial.train["env_step"] <= steps],
        trial.evals[trial.evals["env_step"] <= steps],
    )


def thirds(series: np.ndarray) -> np.ndarray:
    """The mean of each third of the windows. (3,)."""
    return np.array([part.mean() for part in np.array_split(np.asarray(series, float), 3)])


def fall_centre(series: np.ndarray, window: int) -> float:
    """When a series falls: the step by which it has shed half of its excess over its last
    third's level, the excess of each window being how far it lies above that level (0
    where below). NaN where no window lies above it (nothing falls)."""
    x = np.asarray(series, dtype=np.float64)
    floor = thirds(x)[2]
    excess = np.clip(x - floor, 0.0, None)
    if excess.sum() <= 0:
        return float("nan")
    half = int(np.argmax(np.cumsum(excess) >= excess.sum() / 2))
    return float(window * (half + 1))


ALL: Final = 10**12  # `upto` for a whole trial


def _everyone(trial: TrialData, upto: int) -> pd.DataFrame:
    """Per all-robot evaluation up to environment step `upto`: both step axes, mean
    test-run steps, and the passes and test-run steps summed over its runs (computed once
    per trial: the plan asks for it a dozen times)."""
    table = trial.__dict__.get("_everyone")
    if table is None:
        evals = trial.evals
        agents = set(trial.config["robots"]["agents"])
        full = evals["present"].map(lambda p: set(str(p).split(",")) == agents)
        g = evals[full].groupby("eval")
        table = g.agg(
            env_step=("env_step", "first"),
            multi_step=("multi_step", "first"),
            steps=("steps", "mean"),
            run_steps=("steps", "sum"),
            runs=("steps", "size"),
        )
        if "passes" in evals:
            table["passes"] = g["passes"].sum()
        trial.__dict__["_everyone"] = table
    return table[table["env_step"] <= upto]


def late_passes(trial: TrialData, upto: int) -> tuple[float, float]:
    """(b)'s measure: confirmed passes per test run and per 100 test-run steps over the
    last 1/late_part of the all-robot evaluations. NaN for a trial without `passes`."""
    table = _everyone(trial, upto)
    if "passes" not in table or table.empty:
        return float("nan"), float("nan")
    late = table.iloc[-max(1, len(table) // plan().late_part) :]
    per_run = float(late["passes"].sum() / late["runs"].sum())
    return per_run, float(100 * late["passes"].sum() / late["run_steps"].sum())


def score_over(trial: TrialData, upto: int, axis: str, low: int, high: int) -> float:
    """Mean test-run steps over the all-robot evaluations with `axis` in [low, high]."""
    table = _everyone(trial, upto)
    inside = table[(table[axis] >= low) & (table[axis] <= high)]
    return float(inside["steps"].mean()) if len(inside) else float("nan")


def final_score(trial: TrialData, upto: int) -> float:
    """Mean test-run steps of the last `final_evals` all-robot evaluations."""
    return float(_everyone(trial, upto)["steps"].iloc[-plan().final_evals :].mean())


def largest_fall(trial: TrialData, upto: int) -> float:
    """The deepest fall of the all-robot evaluation curve below its best so far (steps)."""
    curve = _everyone(trial, upto)["steps"].to_numpy()
    return float((np.maximum.accumulate(curve) - curve).max()) if len(curve) else float("nan")


# --- tests -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Test:
    """One test of the family: the paper's direction is +1 (x above y, or the values
    above 0); `p` two-sided, `adjusted` by Holm over the family."""

    key: str
    claim: str
    measure: str
    effect: str  # the estimate the verdict reads, in words
    direction: float  # the estimate's sign: +1 the paper's way, -1 against, 0 none
    p: float
    adjusted: float = float("nan")
    verdict: str = INCONCLUSIVE


def signed_rank(values: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p of per-seed values against 0 (zeros dropped);
    1.0 where every value is 0 or there is none: no evidence either way."""
    v = np.asarray(values, dtype=np.float64)
    v = v[~np.isnan(v) & (v != 0)]
    if len(v) == 0:
        return 1.0
    return float(stats.wilcoxon(v).pvalue)


def mann_whitney(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """P(a seed of x scores above one of y), ties half, and the two-sided p."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    x, y = x[~np.isnan(x)], y[~np.isnan(y)]
    if len(x) == 0 or len(y) == 0:
        return float("nan"), 1.0
    test = stats.mannwhitneyu(x, y, alternative="two-sided")
    return float(test.statistic) / (len(x) * len(y)), float(test.pvalue)


def holm(p: list[float]) -> list[float]:
    """Holm's step-down adjusted p-values, in the order given."""
    order = np.argsort(p, kind="stable")
    m, adjusted, running = len(p), [1.0] * len(p), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
    return adjusted


def every(key: str, claim: str, parts: list[Test]) -> Test:
    """An intersection–union test: the claim holds only where every part does, so its p
    is the largest of theirs (no correction among the parts); where a part points against
    the paper, the claim's p is the smallest such part's, against it."""
    against = [t for t in parts if t.direction < 0]
    if against:
        p, direction = min(t.p for t in against), -1.0
    elif all(t.direction > 0 for t in parts):
        p, direction = max(t.p for t in parts), 1.0
    else:
        p, direction = 1.0, 0.0
    measure = "every one of " + ", ".join(t.key for t in parts)
    return Test(key, claim, measure, "the largest of their p", direction, p)


def decide(tests: list[Test], alpha: float) -> list[Test]:
    """Holm over the family; each test reproduced where its adjusted p is below alpha in
    the paper's direction, not reproduced where below alpha against it."""
    out = []
    for test, adj in zip(tests, holm([t.p for t in tests]), strict=True):
        verdict = INCONCLUSIVE
        if adj < alpha and test.direction > 0:
            verdict = REPRODUCED
        elif adj < alpha and test.direction < 0:
            verdict = NOT_REPRODUCED
        out.append(dataclasses.replace(test, adjusted=adj, verdict=verdict))
    return out


# --- the analysis ----------------------------------------------------------------------


@dataclass(frozen=True)
class Seeds:
    """Per-seed measures of the two conditions, in seed order."""

    none: list[TrialData]
    curriculum: list[TrialData]
    budget: bool  # the no-curriculum trials reach the curriculum's environment steps


def _quiet(reduce, values: np.ndarray) -> float:
    """A NaN-skipping reduction that is NaN, without a warning, where every value is NaN
    (tiny trials with nothing that falls)."""
    values = np.asarray(values, dtype=np.float64)
    return float(reduce(values)) if np.any(~np.isnan(values)) else float("nan")


def _sign(x: float) -> float:
    return float(np.sign(x)) if not np.isnan(x) else 0.0


def collision_tests(none: list[TrialData], steps: int) -> tuple[list[Test], dict[str, str]]:
    """(a) as three tests (walls fall, contacts fall, contacts fall later), and the
    paper's "after the middle stage" reading beside them."""
    walls, robots, centres = [], [], []
    for trial in none:
        rows = three_robot(trial)
        rows = rows[rows["env_step"] <= steps]
        window = int(trial.config["train"]["window"])
        walls.append(thirds(rows["wall"]))
        robots.append(thirds(rows["contacts"]))
        centres.append((fall_centre(rows["wall"], window), fall_centre(rows["contacts"], window)))
    w, r, c = np.array(walls), np.array(robots), np.array(centres)  # (S, 3), (S, 3), (S, 2)
    wall_fall, robot_fall, later = w[:, 0] - w[:, 2], r[:, 0] - r[:, 2], c[:, 1] - c[:, 0]
    tests = [
        Test(
            "a1",
            "wall collisions fall",
            "per seed, wall collisions per window, first third − last third",
            f"{interval(wall_fall)}",
            _sign(_quiet(np.nanmean, wall_fall)),
            signed_rank(wall_fall),
        ),
        Test(
            "a2",
            "robot contacts fall",
            "per seed, robot contacts per window, first third − last third",
            f"{interval(robot_fall)}",
            _sign(_quiet(np.nanmean, robot_fall)),
            signed_rank(robot_fall),
        ),
        Test(
            "a3",
            "robot contacts fall after wall collisions",
            "per seed, the step by which robot contacts have shed half their excess over "
            "their last third's level, minus the same step for wall collisions",
            f"{interval(later)} steps; walls {interval(c[:, 0])}, contacts "
            f"{interval(c[:, 1])}; {int(np.sum(later > 0))} of {int(np.sum(~np.isnan(later)))} "
            "seeds later",
            _sign(_quiet(np.nanmean, later)),
            signed_rank(later),
        ),
    ]
    middle = r[:, 1] - r[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        share = (r[:, 1] - r[:, 2]) / (r[:, 0] - r[:, 2])
    beside = {
        "robot contacts, middle third − last third": (
            f"{interval(middle)} (Wilcoxon p = {signed_rank(middle):.3f})"
        ),
        "share of the contacts' fall after the middle third, (middle − last) / (first − last)": (
            f"median {_quiet(np.nanmedian, share):.2f} over {int(np.sum(~np.isnan(share)))} seeds"
        ),
        "walls per window by third (first / middle / last)": " / ".join(
            f"{v:.2f}" for v in w.mean(axis=0)
        ),
        "contacts per window by third": " / ".join(f"{v:.2f}" for v in r.mean(axis=0)),
    }
    return tests, beside


def trial_passes(trial: TrialData, steps: int) -> tuple[float, float, str]:
    """(b)'s measure for one no-curriculum trial up to `steps`: from eval.csv's `passes`
    over the late evaluations, or, for a trial that ran before it, counted again from its
    last traced evaluation (10 test runs); and which of the two it is."""
    evals = prefix(trial, steps)[1]
    if "passes" in evals:
        return (*late_passes(trial, steps), "late")
    found = last_traced(trial, before=steps)
    if found is None:
        return float("nan"), float("nan"), "none"
    k, counts = found
    run_steps = evals.loc[evals["eval"] == k, "steps"].sum()
    return float(np.mean(counts)), float(100 * np.sum(counts) / run_steps), "traced"


def pass_test(none: list[TrialData], steps: int) -> tuple[Test, dict[str, Interval]]:
    """(b): confirmed passes per late test run of the no-curriculum trials, against 0."""
    measures = [trial_passes(t, steps) for t in none]
    per_run = np.array([m[0] for m in measures])
    per_100 = np.array([m[1] for m in measures])
    sources = sorted({m[2] for m in measures})
    where = {
        "late": "over the late all-robot evaluations (eval.csv)",
        "traced": "over the last traced all-robot evaluation, counted from its poses",
        "none": "(no trial has them)",
    }
    est = interval(per_run)
    test = Test(
        "b",
        "the fast robots overtake the slow one",
        "per seed, confirmed passes per test run " + "; ".join(where[s] for s in sources),
        f"{est} per test run; {interval(per_100)} per 100 test-run steps",
        _sign(_quiet(np.nanmean, per_run)) if np.nansum(per_run) > 0 else 0.0,
        signed_rank(per_run),
    )
    return test, {"per_run": est, "per_100": interval(per_100)}


def curriculum_tests(seeds: Seeds) -> tuple[list[Test], dict[str, str]]:
    """(c) on its three readings: three-robot steps, equal environment steps, equal
    budget; and the stability the paper expects of the curriculum, beside them."""
    p = plan()
    cur, none = seeds.curriculum, seeds.none
    c1 = (
        [score_over(t, ALL, "multi_step", 0, p.paper_steps) for t in cur],
        [score_over(t, p.paper_steps, "multi_step", 0, p.paper_steps) for t in none],
    )
    first = min(int(_everyone(t, ALL)["env_step"].min()) for t in cur)
    last = min(int(_everyone(t, ALL)["env_step"].max()) for t in [*cur, *none])
    c2 = (
        [score_over(t, ALL, "env_step", first, last) for t in cur],
        [score_over(t, ALL, "env_step", first, last) for t in none],
    )
    c3 = ([final_score(t, ALL) for t in cur], [final_score(t, ALL) for t in none])
    readings = [
        (
            "c1",
            "three-robot steps (Fig. 9 left)",
            c1,
            "mean test-run steps over the all-robot evaluations at three-robot steps up "
            f"to {p.paper_steps:,}",
        ),
        (
            "c2",
            "equal environment steps (Fig. 9 right)",
            c2,
            "mean test-run steps over the all-robot evaluations at environment steps "
            f"{first:,} to {last:,}",
        ),
        (
            "c3",
            "equal budget",
            c3,
            f"final score (last {p.final_evals} all-robot evaluations) at "
            f"{p.budget_steps:,} environment steps in both conditions",
        ),
    ]
    tests = []
    for key, name, (x, y), measure in readings:
        prob, pv = mann_whitney(np.array(x), np.array(y))
        if key == "c3" and not seeds.budget:
            prob, pv = float("nan"), 1.0
            measure += " (not measured: the no-curriculum trials stop before it)"
        tests.append(
            Test(
                key,
                f"the curriculum learns faster, at {name}",
                f"per seed, {measure}; Mann–Whitney, curriculum against none",
                f"P(curriculum higher) = {prob:.2f}; with {interval(np.array(x))}, "
                f"without {interval(np.array(y))}",
                _sign(prob - 0.5),
                pv,
            )
        )
    return tests, stability(seeds)


def stability(seeds: Seeds) -> dict[str, str]:
    """Exploratory: the spread of final scores over seeds, and each trial's deepest fall
    below its best so far."""
    p = plan()
    finals = {
        f"final score, no curriculum at {p.paper_steps:,} steps": [
            final_score(t, p.paper_steps) for t in seeds.none
        ],
        "final score, no curriculum at its last step": [final_score(t, ALL) for t in seeds.none],
        "final score, curriculum": [final_score(t, ALL) for t in seeds.curriculum],
    }
    out = {
        f"{name}: sd over seeds / IQR": (
            f"{np.std(v, ddof=1):.1f} / {stats.iqr(v):.1f} (n = {len(v)})"
            if len(v) > 1
            else "one seed"
        )
        for name, v in finals.items()
    }
    falls = {
        "no curriculum": [largest_fall(t, p.paper_steps) for t in seeds.none],
        "curriculum": [largest_fall(t, ALL) for t in seeds.curriculum],
    }
    for name, v in falls.items():
        out[f"{name}: deepest fall below its best so far, median [IQR] over seeds"] = (
            f"{np.median(v):.1f} [{np.percentile(v, 25):.1f}, {np.percentile(v, 75):.1f}]"
        )
    return out


@dataclass(frozen=True)
class Analysis:
    experiment: str
    confirmatory: bool
    n: tuple[int, int]  # (none, curriculum) trials
    tests: list[Test]
    beside: dict[str, str]
    stability: dict[str, str]


def pick(exp: Experiment, confirmatory: bool) -> Seeds | None:
    """The two conditions' trials: the plan's condition names on the plan's seeds, or, for
    an exploratory reading, the experiment's paper conditions on every seed."""
    p = plan()
    if confirmatory:
        none, cur = exp.conditions.get(p.none), exp.conditions.get(p.curriculum)
    else:
        none, cur = exp.paper("none"), exp.paper("slow_first")
    if none is None or cur is None:
        return None

    def keep(cond: Condition) -> list[TrialData]:
        trials = sorted(cond.trials, key=lambda t: t.seed)
        return [t for t in trials if not confirmatory or t.seed in p.seeds]

    nones, curs = keep(none), keep(cur)
    if not nones or not curs:
        return None
    ends = [int(t.train["env_step"].max()) for t in nones]
    return Seeds(nones, curs, budget=min(ends) >= p.budget_steps)


def analyse(exp: Experiment, confirmatory: bool) -> Analysis | None:
    """The plan's family of tests on `exp`; None where it lacks either condition."""
    seeds = pick(exp, confirmatory)
    if seeds is None:
        return None
    p = plan()
    a, beside = collision_tests(seeds.none, p.paper_steps)
    b, passes = pass_test(seeds.none, p.paper_steps)
    c, stable = curriculum_tests(seeds)
    cur_passes = [trial_passes(t, p.budget_steps)[0] for t in seeds.curriculum]
    beside["(b) with curriculum, confirmed passes per late test run"] = str(
        interval(np.array(cur_passes))
    )
    family = decide([every("a", "walls fall, then robot contacts", a), b, *c], p.alpha)
    upper = passes["per_run"]
    assert isinstance(upper, Interval)
    if family[1].verdict != REPRODUCED and upper.high < p.null_passes:
        family[1] = dataclasses.replace(family[1], verdict=NOT_REPRODUCED)
    tests = [*a, *family]
    beside["(b) the upper edge of its interval, against the null margin"] = (
        f"{upper.high:.3f} ± {upper.error:.3f} (Monte-Carlo error) against {p.null_passes}"
    )
    return Analysis(
        exp.name, confirmatory, (len(seeds.none), len(seeds.curriculum)), tests, beside, stable
    )


def complete(exp: Experiment) -> tuple[int, int]:
    """How many of the plan's trials are complete, of how many."""
    p = plan()
    done = sum(
        t.seed in p.seeds
        for name in (p.none, p.curriculum)
        for t in (exp.conditions[name].trials if name in exp.conditions else [])
    )
    return done, 2 * len(p.seeds)


def claim_verdicts(analysis: Analysis) -> dict[str, str]:
    """One word per member of the family: (a), (b), and (c) on each of its readings."""
    return {t.key: t.verdict for t in analysis.tests if t.key in FAMILY}


# --- the document ----------------------------------------------------------------------

CLAIMS: Final = {
    "a": '"The number of collisions with walls decreased at the beginning of learning, and '
    "the number of collisions with other robots decreased after the middle stage of "
    'learning." (§4.2)',
    "b": '"The fast two robots acquired behavior to overtake the slow robot." (§5)',
    "c": '"From Figure 9, we can see that curriculum learning accelerates behavior '
    'learning." (§4.2)',
}


def markdown(exp: Experiment, confirmatory: bool, commit: str) -> list[str]:
    """The plan's tests on `exp` as a Markdown section; a confirmatory one only once every
    trial of the plan is complete (no look before: the plan's stopping rule)."""
    p = plan()
    kind = "Confirmatory" if confirmatory else "Exploratory"
    lines = [f"## {kind}: the plan's tests (docs/preregistration.md)", ""]
    if confirmatory:
        lines.append(f"- the plan: commit `{commit}`, settings `conf/report/confirm.yaml`")
        done, total = complete(exp)
        lines.append(f"- seeds {p.seeds[0]}–{p.seeds[-1]}: {done} of {total} trials complete")
        if done < total:
            return [*lines, "", "Nothing is computed before every trial of the plan is in.", ""]
    else:
        lines.append("- the plan: docs/preregistration.md, settings `conf/report/confirm.yaml`")
        lines.append(
            "- these seeds chose the analysis (its world, its rules, its criteria): the "
            "tests are the plan's, the verdicts exploratory"
        )
    analysis = analyse(exp, confirmatory)
    if analysis is None:
        return [*lines, "", "The plan's two conditions are not both here.", ""]
    n_none, n_cur = analysis.n
    lines += [
        f"- n = {n_none} seeds without curriculum, {n_cur} with; family of "
        f"{len(FAMILY)} tests ({', '.join(FAMILY)}), Holm's step-down at {p.alpha:g} family-wise; "
        f"intervals: 95 % percentile bootstrap of the mean over seeds, {p.resamples:,} "
        "resamples",
        "- every verdict rests on a rank test's p (no random resampling), not on an "
        "interval, so no verdict moves with the bootstrap's seed (the one interval a "
        "verdict reads, (b)'s upper edge, is printed with its Monte-Carlo error)",
        "",
        "| claim | verdict |",
        "|---|---|",
    ]
    for key, verdict in claim_verdicts(analysis).items():
        reading = f", reading {key}" if key.startswith("c") else ""
        lines.append(f"| ({key[0]}{reading}) {CLAIMS[key[0]]} | **{verdict}** |")
    lines += [
        "",
        "| test | claim | measure | estimate | p | Holm p | verdict |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in analysis.tests:
        member = t.key in FAMILY
        lines.append(
            f"| {t.key} | {t.claim} | {t.measure} | {t.effect} | {t.p:.4f} | "
            f"{f'{t.adjusted:.4f}' if member else 'part of (a)'} | "
            f"{t.verdict if member else 'part of (a)'} |"
        )
    lines += ["", "Beside the tests (not in the family):", ""]
    lines += [f"- {k}: {v}" for k, v in analysis.beside.items()]
    lines += ["", "Stability (§4.2, §5: exploratory, not in the family):", ""]
    lines += [f"- {k}: {v}" for k, v in analysis.stability.items()]
    return [*lines, ""]


def write(exp: Experiment, out: Path) -> Path:
    """plan_tests.md: the plan's tests on `exp`, confirmatory where it is the plan's
    experiment, exploratory elsewhere."""
    lines = [f"# {exp.name}: the plan's tests", ""]
    mine = exp.name == plan().experiment
    lines += markdown(exp, mine, plan_commit() if mine else "")
    path = out / "plan_tests.md"
    path.write_text("\n".join(lines))
    return path
