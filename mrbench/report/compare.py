"""`mrbench compare MINE REF`: does a reproduction agree with a reference store?

Only the distribution over seeds reproduces across machines, so each measure the verdicts
read is compared as two samples of seeds: an equivalence margin tied to REF's seed-to-seed
spread decides "agrees", a rank test "differs", and anything else is "too few seeds to
tell". Where two trials share seed, condition, CPU class, precision, torch build and
commit, their tables are compared row by row as well.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

import numpy as np
import pandas as pd
from scipy import stats

from mrbench.report import confirm
from mrbench.report.aggregate import Condition, Experiment, ReportError, TrialData, load
from mrbench.report.collisions import three_robot
from mrbench.report.stats import detectable_difference, mean_band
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


def _thirds(column: str, third: int) -> Callable[[TrialData], float]:
    def measure(trial: TrialData) -> float:
        return float(confirm.thirds(three_robot(trial)[column])[third])

    return measure


def _passes(trial: TrialData) -> float:
    if "_passes" not in trial.__dict__:  # a recount from traced poses takes a second
        trial.__dict__["_passes"] = confirm.trial_passes(trial, confirm.ALL)[0]
    return trial.__dict__["_passes"]


def _area(trial: TrialData) -> float:
    return confirm.score_over(trial, confirm.ALL, "multi_step", 0, confirm.ALL)


def _final(trial: TrialData) -> float:
    return confirm.final_score(trial, confirm.ALL)


MEASURES: Final[dict[str, Callable[[TrialData], float]]] = {
    **{
        f"(a) {what} per window, {name} third": _thirds(column, i)
        for what, column in (("walls", "wall"), ("contacts", "contacts"))
        for i, name in enumerate(("first", "middle", "last"))
    },
    "(b) confirmed passes per late test run": _passes,
    "(c) mean test-run steps over the three-robot evaluations": _area,
    "(c) final score": _final,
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


def compare_condition(name: str, mine: Condition, ref: Condition) -> list[Row]:
    rows = []
    for measure, of in MEASURES.items():
        x = np.array([of(t) for t in mine.trials], dtype=np.float64)
        y = np.array([of(t) for t in ref.trials], dtype=np.float64)
        x, y = x[~np.isnan(x)], y[~np.isnan(y)]
        if len(y) == 0 or len(x) == 0:
            continue
        diff = _difference(x, y, confirm.plan().level)
        close = welch(x, y, EQUIVALENCE)
        p = confirm.mann_whitney(x, y)[1]
        margin = MARGIN * float(np.std(y, ddof=1)) if len(y) > 1 else np.nan
        rows.append(
            Row(
                name,
                measure,
                confirm.interval(x),
                confirm.interval(y),
                diff,
                p,
                margin,
                detectable_difference(x, y, ALPHA, POWER),
                word(diff, close, p, margin),
            )
        )
    return rows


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
    commits = [(t.meta.get("git") or {}).get("commit") for t in (mine, ref)]
    if commits[0] != commits[1] or None in commits:
        why.append("another or unknown commit")
    if why:
        return f"cannot be identical: {', '.join(why)}"
    for table in ("train", "evals"):
        a, b = getattr(mine, table), getattr(ref, table)
        steps = min(int(a["env_step"].max()), int(b["env_step"].max()))
        a = a[a["env_step"] <= steps].reset_index(drop=True)
        b = b[b["env_step"] <= steps].reset_index(drop=True)
        columns = [c for c in b.columns if c in a.columns]
        n = min(len(a), len(b))
        a, b = a.loc[: n - 1, columns], b.loc[: n - 1, columns]
        same = (a == b) | (a.isna() & b.isna())  # (rows, columns) bool
        if not same.to_numpy().all():
            i, j = np.argwhere(~same.to_numpy())[0]
            c = columns[j]
            return (
                f"{table}: first difference at row {i}, column `{c}` "
                f"({a.at[i, c]!r} vs {b.at[i, c]!r})"
            )
    steps = min(int(mine.train["env_step"].max()), int(ref.train["env_step"].max()))
    return f"identical for the first {steps:,} steps"


@dataclass(frozen=True)
class Comparison:
    mine: Experiment
    ref: Experiment
    shared: list[str]  # condition names in both
    rows: list[Row]
    warnings: list[str]
    exact: list[tuple[str, str]]  # (trial, result)
    verdicts: list[tuple[str, str, str]]  # (claim, mine, ref)


def _experiment(path: Path, side: str) -> Experiment:
    try:
        found = load([path])
    except ReportError as err:
        raise CompareError(f"{side} {path}: {err}") from None
    if len(found) != 1:
        raise CompareError(
            f"{side} {path}: holds {len(found)} experiments ({', '.join(sorted(found))}); "
            "give one experiment's folder, e.g. results/paper_world"
        )
    return next(iter(found.values()))


def compare(mine_path: Path, ref_path: Path) -> Comparison:
    mine, ref = _experiment(mine_path, "MINE"), _experiment(ref_path, "REF")
    shared = [n for n in ref.conditions if n in mine.conditions]
    if not shared:
        raise CompareError(
            f"MINE {mine_path} and REF {ref_path} share no condition (MINE: "
            f"{', '.join(mine.conditions)}; REF: {', '.join(ref.conditions)})"
        )
    rows, warnings, exacts = [], [], []
    for name in shared:
        a, b = mine.conditions[name], ref.conditions[name]
        refused, warned = _differences(a, b)
        if refused:
            raise CompareError(
                f"condition {name}: MINE and REF differ in {', '.join(refused[:6])}: another "
                "world or curriculum under the same name, not a reproduction"
            )
        if warned:
            warnings.append(f"{name}: configs differ in {', '.join(warned[:10])}")
        rows += compare_condition(name, a, b)
        by_seed = {t.seed: t for t in b.trials}
        exacts += [(t.name, exact(t, by_seed[t.seed])) for t in a.trials if t.seed in by_seed]
    verdicts = []
    for side in (mine, ref):
        analysis = confirm.analyse(side, confirmatory=False)
        if analysis is not None:
            verdicts.append(confirm.claim_verdicts(analysis))
    claims = (
        [(k, verdicts[0][k], verdicts[1][k]) for k in verdicts[0]] if len(verdicts) == 2 else []
    )
    return Comparison(mine, ref, shared, rows, warnings, exacts, claims)


def _fmt(x: float) -> str:
    return "–" if np.isnan(x) else f"{x:.2f}"


def markdown(result: Comparison, mine: Path, ref: Path) -> list[str]:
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
    out += [f"{r.word:>22}  {r.condition}: {r.measure}" for r in result.rows]
    same = sum(why.startswith("identical") for _, why in result.exact)
    if result.exact:
        out.append(f"{same} of {len(result.exact)} shared trials identical row by row")
    return out


# --- overlays --------------------------------------------------------------------------


def _train_band(cond: Condition, column: str) -> pd.DataFrame:
    """Per three-robot training window: the mean over seeds of `column` and its band."""
    wide = pd.concat(
        [three_robot(t).set_index("env_step")[column].rename(t.seed) for t in cond.trials],
        axis=1,
        join="inner",
    )
    mean, low, high = mean_band(wide.to_numpy().T)
    return pd.DataFrame({"mean": mean, "low": low, "high": high}, index=wide.index)


def overlays(result: Comparison, out: Path) -> list[Path]:
    """Fig. 9 and Fig. 6 with MINE's mean curves as lines over REF's 95 % bands."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from mrbench.report.figures import eval_band, save

    written = []
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True, constrained_layout=True)
    for k, name in enumerate(result.shared):
        colour = f"C{k}"
        ref = eval_band(result.ref.conditions[name], "steps", solo=False)
        mine = eval_band(result.mine.conditions[name], "steps", solo=False)
        for ax, axis in zip(axes, ("multi_step", "env_step"), strict=True):
            ax.fill_between(
                ref[axis],
                ref["steps_low"],
                ref["steps_high"],
                color=colour,
                alpha=0.2,
                label=f"REF {name} (95 % band)",
            )
            ax.plot(mine[axis], mine["steps_mean"], "-", color=colour, label=f"MINE {name}")
    axes[0].set(xlabel="training steps with all robots", ylabel="mean test-run steps")
    axes[1].set(xlabel="all environment steps")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Fig. 9: MINE's mean over seeds (lines) over REF's bands")
    written += save(fig, out, "fig9_compare", svg=False)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), constrained_layout=True)
    for k, name in enumerate(result.shared):
        colour = f"C{k}"
        for ax, column, what in zip(
            axes, ("wall", "contacts"), ("walls", "robot contacts"), strict=True
        ):
            ref = _train_band(result.ref.conditions[name], column)
            mine = _train_band(result.mine.conditions[name], column)
            ax.fill_between(
                ref.index, ref["low"], ref["high"], color=colour, alpha=0.2, label=f"REF {name}"
            )
            ax.plot(mine.index, mine["mean"], "-", color=colour, label=f"MINE {name}")
            ax.set(xlabel="environment steps", ylabel=f"{what} per 500-step window")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    fig.suptitle("Fig. 6: MINE's mean collisions per window (lines) over REF's bands")
    written += save(fig, out, "fig6_compare", svg=False)
    return written
