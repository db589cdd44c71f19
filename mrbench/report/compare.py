"""`mrbench compare MINE REF`: does a reproduction agree with a reference store?

Only the distribution over seeds reproduces across machines, so each measure the verdicts
read is compared as two samples of seeds: an equivalence margin tied to REF's seed-to-seed
spread decides "agrees", a rank test "differs", and anything else is "too few seeds to
tell". Where two trials share seed, condition, CPU class, precision and torch build,
their tables are compared row by row as well (naming both commits where they differ).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
from scipy import stats

from mrbench.report import confirm, measures
from mrbench.report.aggregate import Condition, Experiment, ReportError, TrialData, load
from mrbench.report.recount import last_traced
from mrbench.report.settings import settings
from mrbench.report.stages import stage_values
from mrbench.report.stats import detectable_difference
from mrbench.store.runs import config_diff

AGREES: Final = "agrees"
DIFFERS: Final = "differs"
TOO_FEW: Final = "too few seeds to tell"
MARGIN: Final = 1.0  # equivalence margin: this many of REF's seed-to-seed standard deviations
EQUIVALENCE: Final = 0.90  # the difference's interval for "agrees": two one-sided tests at 0.05
ALPHA: Final = 0.05
POWER: Final = 0.8
# config keys that make two conditions of one name different experiments: compare refuses
REFUSED: Final = ("arena.", "robots.", "reward.", "curriculum.", "camera.")
IGNORED: Final = ("seed", "run.")  # never part of a condition's identity
# one trial's value of a measure, read from its condition's table of measures
Measure = Callable[[Condition, TrialData], float]


class CompareError(ValueError):
    """The two stores cannot be compared (a one-line reason for exit code 2)."""


@dataclass(frozen=True)
class Row:
    condition: str
    measure: str
    mine: confirm.Interval
    ref: confirm.Interval
    difference: confirm.Interval  # mine − ref, bootstrap of both sides
    p: float
    margin: float
    detectable: float
    word: str


def _thirds(measure: str, third: int) -> Measure:
    def value(cond: Condition, trial: TrialData) -> float:
        if len(measures.windows(cond, trial, measure)) < 3:
            return float("nan")  # not yet three windows with every robot (a curriculum's stage 1)
        return float(measures.by_third(cond, trial, measure)[third])

    return value


def _late_passes(cond: Condition, trial: TrialData) -> float:
    return confirm.late_passes(trial, confirm.ALL)[0]


def _traced_passes(cond: Condition, trial: TrialData) -> float:
    found = last_traced(trial)
    return float(np.mean(found[1])) if found else float("nan")


def _own(measure: str) -> Measure:
    return lambda cond, trial: measures.own(cond, trial, measure)


PASSES: Final = {
    "late": "(b) confirmed passes per late test run",
    "traced": "(b) confirmed passes per test run of the last traced evaluation",
}
MEASURES: Final[dict[str, Measure]] = {
    **{
        f"(a) {what} per window, {name} third": _thirds(measure, i)
        for what, measure in (("walls", measures.WALL), ("contacts", measures.CONTACTS))
        for i, name in enumerate(("first", "middle", "last"))
    },
    PASSES["late"]: _late_passes,
    "(c) mean test-run steps over the three-robot evaluations": _own(measures.AREA),
    "(c) final score": _own(measures.FINAL),
}


def _stage_measures(cond: Condition) -> dict[str, Measure]:
    """The stage table's measures, named from the condition's first trial."""
    return {
        name: (lambda c, t, name=name: stage_values(t).get(name, float("nan")))
        for name in stage_values(cond.trials[0])
    }


def _difference(x: np.ndarray, y: np.ndarray, level: float) -> confirm.Interval:
    """mean(x) − mean(y) with its `level` bootstrap interval, each side resampled on its
    own (10,000 times)."""
    p = confirm.plan()
    if min(len(x), len(y)) < 2:
        return confirm.Interval(float(x.mean() - y.mean()), np.nan, np.nan, np.nan, 0)
    rng = np.random.default_rng(p.bootstrap_seed)
    mx = x[rng.integers(0, len(x), (p.resamples, len(x)))].mean(axis=1)
    my = y[rng.integers(0, len(y), (p.resamples, len(y)))].mean(axis=1)
    tail = (1 - level) / 2
    low, high = np.quantile(mx - my, [tail, 1 - tail])
    return confirm.Interval(float(x.mean() - y.mean()), float(low), float(high), np.nan, 0)


def _side(values: np.ndarray) -> confirm.Interval:
    """One side's mean and interval, as the plan's `interval` gives them without the edges'
    Monte-Carlo error (five more bootstraps that compare does not print)."""
    if len(values) < 2:
        return confirm.interval(values)
    low, high = confirm._edges(values, confirm.plan().bootstrap_seed)
    return confirm.Interval(float(values.mean()), low, high, np.nan, len(values))


def welch(x: np.ndarray, y: np.ndarray, level: float) -> tuple[float, float]:
    """The `level` t interval of mean(x) − mean(y) with each side's spread taken as the
    larger of the two: two seeds that happen to lie close together cannot make it narrow,
    as they make a bootstrap's. (nan, nan) below two seeds a side."""
    if min(len(x), len(y)) < 2:
        return float("nan"), float("nan")
    spread = max(x.var(ddof=1), y.var(ddof=1))
    se = float(np.sqrt(spread * (1 / len(x) + 1 / len(y))))
    d = float(x.mean() - y.mean())
    half = float(stats.t.ppf(0.5 + level / 2, len(x) + len(y) - 2)) * se
    return d - half, d + half


def word(diff: confirm.Interval, close: tuple[float, float], p: float, margin: float) -> str:
    """agrees: the difference's 90 % t interval (`close`) lies inside ±margin (two
    one-sided t tests at 0.05); differs: the rank test's p below ALPHA and the 95 %
    bootstrap interval (`diff`) excludes 0; else too few seeds to tell. A t interval, not
    a bootstrap, decides agreement, so that a few seeds can never agree."""
    if np.isnan(close[0]) or np.isnan(margin):
        return TOO_FEW
    if -margin <= close[0] and close[1] <= margin:
        return AGREES
    if p < ALPHA and (diff.low > 0 or diff.high < 0):
        return DIFFERS
    return TOO_FEW


def compared(mine: Condition, ref: Condition) -> dict[str, Measure]:
    """What is compared for a pair of conditions: (b) from eval.csv's `passes` where every
    trial of both has them, else both counted again from their last traced evaluation."""
    out = dict(MEASURES)
    if not all("passes" in t.evals for t in [*mine.trials, *ref.trials]):
        out = {
            (PASSES["traced"] if k == PASSES["late"] else k): (
                _traced_passes if k == PASSES["late"] else v
            )
            for k, v in out.items()
        }
    return out | _stage_measures(ref)


def compare_condition(name: str, mine: Condition, ref: Condition) -> tuple[list[Row], list[str]]:
    """One row per measure both sides have; and the measures left out because every seed
    of both sides has the same value (nothing to compare: no passes yet, say)."""
    rows, constant = [], []
    for measure, of in compared(mine, ref).items():
        x = np.array([of(mine, t) for t in mine.trials], dtype=np.float64)
        y = x if ref is mine else np.array([of(ref, t) for t in ref.trials], dtype=np.float64)
        x, y = x[~np.isnan(x)], y[~np.isnan(y)]
        if len(y) == 0 or len(x) == 0:
            continue
        if np.all(x == y[0]) and np.all(y == y[0]):
            constant.append(f"{measure} ({y[0]:g})")
            continue
        diff = _difference(x, y, confirm.plan().level)
        close = welch(x, y, EQUIVALENCE)
        p = confirm.mann_whitney(x, y)[1]
        margin = MARGIN * float(np.std(y, ddof=1)) if len(y) > 1 else np.nan
        rows.append(
            Row(
                name,
                measure,
                _side(x),
                _side(y),
                diff,
                p,
                margin,
                detectable_difference(x, y, ALPHA, POWER),
                word(diff, close, p, margin),
            )
        )
    return rows, constant


def _differences(mine: Condition, ref: Condition) -> tuple[list[str], list[str]]:
    """Config keys that differ between the two conditions: (refused, warned)."""
    keys = config_diff(ref.trials[0].config, mine.trials[0].config)
    keys = [k for k in keys if not k.startswith(IGNORED)]
    refused = [k for k in keys if k.startswith(REFUSED)]
    return refused, [k for k in keys if k not in refused]


def _cpu(meta: dict[str, Any]) -> tuple:
    cpu = meta.get("cpu") or {}
    return tuple(sorted(cpu.items()))


def exact(mine: TrialData, ref: TrialData) -> str:
    """Row by row, where the two trials can be bit-identical; else why they cannot."""
    why = []
    if _cpu(mine.meta) != _cpu(ref.meta):
        why.append("another CPU class")
    if mine.meta.get("precision") != ref.meta.get("precision"):
        why.append("another precision")
    if (mine.meta.get("versions") or {}).get("torch") != (ref.meta.get("versions") or {}).get(
        "torch"
    ):
        why.append("another torch build")
    if why:
        return f"cannot be identical: {', '.join(why)}"
    commits = [(t.meta.get("git") or {}).get("commit") for t in (mine, ref)]
    other = (
        ""
        if commits[0] == commits[1] and None not in commits
        else f" (commits {str(commits[0])[:7]} and {str(commits[1])[:7]}: where the learning "
        "code changed between them, a difference is expected)"
    )
    for table in ("train", "evals"):
        a, b = getattr(mine, table), getattr(ref, table)
        steps = min(int(a["env_step"].max()), int(b["env_step"].max()))
        a = a[a["env_step"] <= steps].reset_index(drop=True)
        b = b[b["env_step"] <= steps].reset_index(drop=True)
        columns = [c for c in b.columns if c in a.columns]
        n = min(len(a), len(b))
        a, b = a.loc[: n - 1, columns], b.loc[: n - 1, columns]
        if a.equals(b):  # NaN equal to NaN; on another dtype, cell by cell below
            continue
        same = (a == b) | (a.isna() & b.isna())  # (rows, columns) bool
        if not same.to_numpy().all():
            i, j = np.argwhere(~same.to_numpy())[0]
            c = columns[j]
            return (
                f"{table}: first difference at row {i}, column `{c}` "
                f"({a.at[i, c]!r} vs {b.at[i, c]!r}){other}"
            )
    steps = min(int(mine.train["env_step"].max()), int(ref.train["env_step"].max()))
    return f"identical for the first {steps:,} steps{other}"


@dataclass(frozen=True)
class Pair:
    """A condition of MINE compared with one of REF, both cut to the steps both cover."""

    name: str  # REF's condition name (MINE's beside it where they differ)
    mine: Condition
    ref: Condition
    steps: int  # environment steps compared


@dataclass(frozen=True)
class Comparison:
    mine: Experiment
    ref: Experiment
    pairs: list[Pair]
    rows: list[Row]
    warnings: list[str]
    notes: list[str]  # how conditions were paired, which steps and trials were compared
    exact: list[tuple[str, str]]  # (trial, result)
    verdicts: list[tuple[str, str, str]]  # (claim, mine, ref)


def _experiment(path: Path, side: str) -> Experiment:
    try:
        found = load([path], partial=True)
    except ReportError as err:
        raise CompareError(f"{side} {path}: {err}") from None
    if len(found) != 1:
        raise CompareError(
            f"{side} {path}: holds {len(found)} experiments ({', '.join(sorted(found))}); "
            "give one experiment's folder, e.g. results/paper_world"
        )
    return next(iter(found.values()))


def covered(trial: TrialData) -> int:
    """The environment steps a trial's tables reach (all of them once complete)."""
    return int(trial.train["env_step"].max()) if len(trial.train) else 0


def upto(trial: TrialData, steps: int) -> TrialData:
    """The trial's first `steps` environment steps: training windows up to it and the
    evaluations up to it that hold every test run (a running trial's last may not).
    A trial's first steps do not depend on how long it runs (tests/test_trial.py)."""
    runs = int(trial.config["train"]["eval_runs"])
    evals = trial.evals[trial.evals["env_step"] <= steps]
    evals = evals[evals.groupby("eval")["eval"].transform("size") == runs]
    if covered(trial) <= steps and len(evals) == len(trial.evals):
        return trial
    cut = dataclasses.replace(
        trial,
        train=trial.train[trial.train["env_step"] <= steps].reset_index(drop=True),
        evals=evals.reset_index(drop=True),
    )  # `passes` is shared: a traced evaluation's count does not depend on the cut
    return cut


def _partial(trial: TrialData) -> bool:
    return trial.meta.get("status") != "complete"


def _cut(cond: Condition, steps: int) -> Condition:
    kept = [upto(t, steps) for t in cond.trials if covered(t) >= steps]
    return Condition(cond.name, kept)


def _coverage_note(side: str, cond: Condition, steps: int) -> str | None:
    """Which of a side's trials were cut or left out, or None where all ran to `steps`."""
    short = [f"seed {t.seed} ({covered(t):,})" for t in cond.trials if covered(t) < steps]
    cut = [f"seed {t.seed}" for t in cond.trials if covered(t) > steps]
    partial = [f"seed {t.seed}" for t in cond.trials if _partial(t) and covered(t) >= steps]
    parts = []
    if partial:
        parts.append(f"still running or stopped: {', '.join(partial)}")
    if cut:
        parts.append(f"cut to {steps:,} steps: {', '.join(cut)}")
    if short:
        parts.append(f"left out, short of {steps:,} steps: {', '.join(short)}")
    return f"{side} `{cond.name}`: {'; '.join(parts)}" if parts else None


def pair_conditions(
    mine: Experiment, ref: Experiment, explicit: dict[str, str]
) -> tuple[list[tuple[str, str]], list[str]]:
    """(MINE name, REF name) pairs and how they were found: as `--pair MINE:REF` says, then
    by name, then a REF condition with no namesake by its curriculum, where each side has
    exactly one unpaired condition of it (`curriculum=none,train.steps=40000` reads as
    `curriculum=none`)."""
    for m, r in explicit.items():
        if m not in mine.conditions or r not in ref.conditions:
            raise CompareError(
                f"--pair {m}:{r}: MINE has {', '.join(mine.conditions)}; "
                f"REF has {', '.join(ref.conditions)}"
            )
    pairs = list(explicit.items())
    notes = [f"MINE `{m}` compared with REF `{r}` (--pair)" for m, r in pairs]
    pairs += [
        (n, n)
        for n in ref.conditions
        if n in mine.conditions and n not in explicit and n not in explicit.values()
    ]
    left_mine = [c for c in mine.conditions.values() if c.name not in {m for m, _ in pairs}]
    left_ref = [c for c in ref.conditions.values() if c.name not in {r for _, r in pairs}]
    for r in left_ref:
        same = [c for c in left_mine if c.curriculum == r.curriculum]
        others = [c for c in left_ref if c.curriculum == r.curriculum]
        if len(same) == 1 and len(others) == 1:
            pairs.append((same[0].name, r.name))
            notes.append(
                f"MINE `{same[0].name}` compared with REF `{r.name}`: the only condition "
                f"of curriculum {r.curriculum} on each side (`--pair` to choose)"
            )
    return pairs, notes


def compare(
    mine_path: Path,
    ref_path: Path,
    explicit: dict[str, str] | None = None,
    steps: int | None = None,
) -> Comparison:
    """MINE against REF, condition by condition, on the environment steps both cover
    (`steps`, if given: trials short of it are left out)."""
    mine = _experiment(mine_path, "MINE")
    same = mine_path.resolve() == ref_path.resolve()  # a store against itself: read once
    ref = mine if same else _experiment(ref_path, "REF")
    return compare_experiments(mine, ref, explicit, steps, (str(mine_path), str(ref_path)))


def compare_experiments(
    mine: Experiment,
    ref: Experiment,
    explicit: dict[str, str] | None = None,
    steps: int | None = None,
    paths: tuple[str, str] | None = None,
) -> Comparison:
    """`compare` on two loaded experiments; `paths` name them in refusals (their names by
    default)."""
    mine_path, ref_path = paths or (mine.name, ref.name)
    named, notes = pair_conditions(mine, ref, explicit or {})
    if not named:
        raise CompareError(
            f"MINE {mine_path} and REF {ref_path} share no condition (MINE: "
            f"{', '.join(mine.conditions)}; REF: {', '.join(ref.conditions)}); "
            "pair two with --pair MINE_CONDITION:REF_CONDITION"
        )
    if not any(ref.is_paper(ref.conditions[r]) for _, r in named):
        raise CompareError(
            f"REF {ref_path}: no condition of the paper's curricula "
            f"({', '.join(settings().paper_conditions)}) among {', '.join(r for _, r in named)}"
        )
    pairs, rows, warnings, exacts = [], [], [], []
    for m, r in named:
        a, b = mine.conditions[m], ref.conditions[r]
        pair, found, warned, noted = _paired(r if m == r else f"{r} (MINE: {m})", a, b, steps)
        pairs.append(pair)
        rows += found
        warnings += warned
        notes += noted
        by_seed = {t.seed: t for t in b.trials}
        exacts += [(t.name, exact(t, by_seed[t.seed])) for t in a.trials if t.seed in by_seed]
    running = {side: sum(map(_partial, exp.trials)) for side, exp in (("MINE", mine), ("REF", ref))}
    notes += [
        f"the plan's tests are read on complete stores only: {side} has {n} trials still "
        "running or stopped"
        for side, n in running.items()
        if n
    ]
    return Comparison(mine, ref, pairs, rows, warnings, notes, exacts, _claims(mine, ref, running))


def _paired(
    name: str, a: Condition, b: Condition, steps: int | None
) -> tuple[Pair, list[Row], list[str], list[str]]:
    """MINE's condition `a` against REF's `b` under `name`, on `steps` environment steps
    (by default the steps every trial of both covers): the pair, its rows, its warnings
    and its notes. A config that makes them different experiments is refused."""
    r = b.name
    refused, warned = _differences(a, b)
    if refused:
        raise CompareError(
            f"condition {r}: MINE and REF differ in {', '.join(refused[:6])}: another "
            "world or curriculum under the same name, not a reproduction"
        )
    warnings = [f"{r}: configs differ in {', '.join(warned[:10])}"] if warned else []
    both = [*a.trials, *b.trials]
    upto_steps = steps if steps is not None else min(covered(t) for t in both)
    notes = [
        note
        for side, cond in (("MINE", a), ("REF", b))
        if (note := _coverage_note(side, cond, upto_steps))
    ]
    ca = _cut(a, upto_steps)
    cb = ca if b is a else _cut(b, upto_steps)
    if not ca.trials or not cb.trials:
        raise CompareError(
            f"condition {r}: no trial of {'MINE' if not ca.trials else 'REF'} reaches "
            f"{upto_steps:,} environment steps (--steps)"
        )
    if any(covered(t) != upto_steps for t in both):
        notes.append(f"`{r}` compared over its first {upto_steps:,} environment steps")
    rows, constant = compare_condition(name, ca, cb)
    if constant:
        notes.append(
            f"`{name}`: the same on every seed of both, not compared: " + ", ".join(constant)
        )
    return Pair(name, ca, cb, upto_steps), rows, warnings, notes


def _claims(
    mine: Experiment, ref: Experiment, running: dict[str, int]
) -> list[tuple[str, str, str]]:
    """The plan's verdicts on each side, (test, MINE's, REF's); none where a side is still
    running or the plan's tests do not apply (a store against itself is analysed once)."""
    if any(running.values()):
        return []
    analyses = [confirm.analyse(mine, confirmatory=False)]
    analyses.append(analyses[0] if ref is mine else confirm.analyse(ref, confirmatory=False))
    if any(a is None for a in analyses):
        return []
    mv, rv = (confirm.claim_verdicts(a) for a in analyses)
    return [(k, mv[k], rv[k]) for k in mv]


def _fmt(x: float) -> str:
    return "–" if np.isnan(x) else f"{x:.2f}"


def markdown(result: Comparison, mine: Path | str, ref: Path | str) -> list[str]:
    lines = [f"# `{mine}` against `{ref}`", ""]
    lines += [
        f"Rule: **{AGREES}** where the {EQUIVALENCE:.0%} t interval of the difference of "
        "means (MINE − REF, each side's spread the larger of the two) lies within ± "
        f"{MARGIN:g} × REF's seed-to-seed sd (`margin`; two one-sided t tests at 0.05: a "
        "few seeds give a wide interval and never agree); "
        f"**{DIFFERS}** where a two-sided Mann–Whitney p < {ALPHA:g} and the 95 % bootstrap "
        "interval (shown, 10,000 resamples of each side) excludes 0; "
        f"**{TOO_FEW}** otherwise. `detectable`: the difference of means "
        f"a two-sided test at {ALPHA:g} finds with {POWER:.0%} power at these spreads and n.",
        "",
    ]
    lines += [f"- warning: {w}" for w in result.warnings]
    lines += [f"- {n}" for n in result.notes]
    lines += [
        "",
        "| condition | measure | MINE | REF | MINE − REF | p | margin | detectable | word |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in result.rows:
        d = r.difference
        lines.append(
            f"| {r.condition} | {r.measure} | {r.mine} | {r.ref} | {d.mean:+.2f} "
            f"[{_fmt(d.low)}, {_fmt(d.high)}] | {r.p:.3f} | {_fmt(r.margin)} | "
            f"{_fmt(r.detectable)} | **{r.word}** |"
        )
    if result.verdicts:
        lines += ["", "| the plan's test | MINE | REF |", "|---|---|---|"]
        lines += [f"| {k} | {a} | {b} |" for k, a, b in result.verdicts]
    if result.exact:
        lines += ["", "Row by row, where seed and condition match:", ""]
        lines += [f"- `{t}`: {why}" for t, why in result.exact]
    return [*lines, ""]


def terminal(result: Comparison) -> list[str]:
    out = [f"warning: {w}" for w in result.warnings]
    out += [f"note: {n}" for n in result.notes]
    out += [f"{r.word:>22}  {r.condition}: {r.measure}" for r in result.rows]
    same = sum(why.startswith("identical") for _, why in result.exact)
    if result.exact:
        why = sorted({w for _, w in result.exact if w.startswith("cannot")})
        out.append(
            f"{same} of {len(result.exact)} shared trials identical row by row"
            + (f" ({'; '.join(why)})" if why else "")
        )
    return out


# --- overlays --------------------------------------------------------------------------


def overlays(result: Comparison, out: Path) -> list[Path]:
    """Fig. 9 and Fig. 6 with MINE's mean curves as lines over REF's 95 % bands."""
    import matplotlib

    matplotlib.use("Agg")
    return [*_fig9_overlay(result, out), *_fig6_overlay(result, out)]


def _fig9_overlay(result: Comparison, out: Path) -> list[Path]:
    """Fig. 9 on both step axes, each pair in its own colour; a curriculum's first stage
    dashed, on the environment-step axis only (it has no three-robot steps)."""
    import matplotlib.pyplot as plt

    from mrbench.report.figures import alone, eval_band, save

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True, constrained_layout=True)
    for k, pair in enumerate(result.pairs):
        colour, name = f"C{k}", pair.name
        for solo, style in ((False, "-"), (True, "--")):  # solo: the curriculum's stage 1
            ref = eval_band(pair.ref, "steps", solo=solo)
            mine = eval_band(pair.mine, "steps", solo=solo)
            if ref.empty or mine.empty:
                continue
            what = f"{name}, {alone(pair.mine)} alone" if solo else name
            for ax, axis in zip(axes, ("multi_step", "env_step"), strict=True):
                if solo and axis == "multi_step":
                    continue  # no three-robot steps yet
                ax.fill_between(
                    ref[axis],
                    ref["steps_low"],
                    ref["steps_high"],
                    color=colour,
                    alpha=0.12 if solo else 0.2,
                    label=f"REF {what} (95 % band)",
                )
                ax.plot(mine[axis], mine["steps_mean"], style, color=colour, label=f"MINE {what}")
    axes[0].set(xlabel="training steps with all robots", ylabel="mean test-run steps")
    axes[1].set(xlabel="all environment steps")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Fig. 9: MINE's mean over seeds (lines) over REF's bands")
    return save(fig, out, "fig9_compare", svg=False)


def _fig6_overlay(result: Comparison, out: Path) -> list[Path]:
    """Fig. 6: walls (left) and robot contacts (right) per three-robot training window."""
    import matplotlib.pyplot as plt

    from mrbench.report.figures import fig6_table, save

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), constrained_layout=True)
    for k, pair in enumerate(result.pairs):
        colour, name = f"C{k}", pair.name
        ref, mine = fig6_table(pair.ref), fig6_table(pair.mine)  # per three-robot window
        for ax, column, what in zip(
            axes, ("wall", "robot"), ("walls", "robot contacts"), strict=True
        ):
            if ref.empty or mine.empty:
                continue
            ax.fill_between(
                ref.index,
                ref[f"{column}_low"],
                ref[f"{column}_high"],
                color=colour,
                alpha=0.2,
                label=f"REF {name}",
            )
            ax.plot(mine.index, mine[f"{column}_mean"], "-", color=colour, label=f"MINE {name}")
            ax.set(xlabel="training steps with all robots", ylabel=f"{what} per window")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    fig.suptitle("Fig. 6: MINE's mean collisions per window (lines) over REF's bands")
    return save(fig, out, "fig6_compare", svg=False)
