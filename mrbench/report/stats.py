"""Statistics over seeds, from scipy.stats (rliable 1.2 does not import beside pandas 3).

Bands are 95 % percentile-bootstrap intervals of the mean over seeds; the IQM is
`trim_mean(x, 0.25)` with its bootstrap interval; P(improvement) is the Mann–Whitney
U statistic over n·m (rliable's definition, with ties counted half); paired seeds get the
Wilcoxon signed-rank test.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Final

import numpy as np
from scipy import stats

RESAMPLES: Final[int] = 2000
LEVEL: Final[float] = 0.95
SEED: Final[int] = 0  # the report is a pure function of the runs


def _bootstrap(data: np.ndarray, statistic, axis: int = 0) -> tuple[np.ndarray, np.ndarray]:
    if data.shape[axis] < 2:
        nan = np.full(np.delete(data.shape, axis), np.nan)
        return nan, nan
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # degenerate (all-equal) samples give a zero-width band
        result = stats.bootstrap(
            (data,),
            statistic,
            axis=axis,
            vectorized=True,
            n_resamples=RESAMPLES,
            confidence_level=LEVEL,
            method="percentile",
            random_state=np.random.default_rng(SEED),
        )
    return result.confidence_interval.low, result.confidence_interval.high


def mean_band(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over seeds (axis 0) and its 95 % bootstrap band. (S, T) → 3 × (T,)."""
    values = np.asarray(values, dtype=np.float64)
    low, high = _bootstrap(values, np.mean)
    return values.mean(axis=0), np.asarray(low), np.asarray(high)


def _iqm(x: np.ndarray, axis: int = -1) -> np.ndarray:
    return stats.trim_mean(x, 0.25, axis=axis)


@dataclass(frozen=True)
class Estimate:
    value: float
    low: float
    high: float
    n: int

    def __str__(self) -> str:
        if np.isnan(self.low):
            return f"{self.value:.1f} (n = {self.n}, no interval)"
        return f"{self.value:.1f} [{self.low:.1f}, {self.high:.1f}] (n = {self.n})"


def iqm(values: np.ndarray) -> Estimate:
    """Interquartile mean over seeds with its 95 % bootstrap interval."""
    values = np.asarray(values, dtype=np.float64)
    low, high = _bootstrap(values, _iqm)
    return Estimate(float(_iqm(values)), float(low), float(high), len(values))


@dataclass(frozen=True)
class Comparison:
    probability: float  # P(X > Y), ties half
    p_value: float  # two-sided Mann–Whitney
    n_x: int
    n_y: int


def prob_improvement(x: np.ndarray, y: np.ndarray) -> Comparison:
    """P(a trial of x scores higher than a trial of y), and the two-sided test's p."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if len(x) == 0 or len(y) == 0:
        return Comparison(np.nan, np.nan, len(x), len(y))
    test = stats.mannwhitneyu(x, y, alternative="two-sided")
    return Comparison(float(test.statistic) / (len(x) * len(y)), float(test.pvalue), len(x), len(y))


def first_reaching(steps: np.ndarray, values: np.ndarray, threshold: float) -> float:
    """The first step at which `values` reaches `threshold`; NaN if never."""
    hit = np.flatnonzero(np.asarray(values) >= threshold)
    return float(np.asarray(steps)[hit[0]]) if len(hit) else float("nan")


def _z_sum(alpha: float, power: float) -> float:
    return float(stats.norm.ppf(1 - alpha / 2) + stats.norm.ppf(power))


def detectable_difference(x: np.ndarray, y: np.ndarray, alpha: float, power: float) -> float:
    """The smallest difference of means a two-sided test at `alpha` finds with `power`,
    with these spreads and sizes (normal approximation): what n seeds can tell apart."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if len(x) < 2 or len(y) < 2:
        return float("nan")
    se = np.sqrt(x.var(ddof=1) / len(x) + y.var(ddof=1) / len(y))
    return _z_sum(alpha, power) * float(se)


def seeds_needed(
    x: np.ndarray, y: np.ndarray, difference: float, alpha: float, power: float
) -> float:
    """Seeds per condition for that test to find `difference` with `power`, with these
    spreads (normal approximation); inf for no difference."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if len(x) < 2 or len(y) < 2:
        return float("nan")
    if difference == 0:
        return float("inf")
    spread = x.var(ddof=1) + y.var(ddof=1)
    return float(np.ceil(_z_sum(alpha, power) ** 2 * spread / difference**2))


@dataclass(frozen=True)
class Power:
    """What two samples of seeds can tell apart: their difference of means, spreads and
    sizes, the difference a two-sided test finds (`detectable_difference`) and the seeds
    per condition the measured one needs (`seeds_needed`)."""

    difference: float  # mean(x) − mean(y)
    sd: tuple[float, float]
    n: tuple[int, int]
    detectable: float
    needed: float


def sized(x: np.ndarray, y: np.ndarray, alpha: float, power: float) -> Power | None:
    """`Power` of x against y at `alpha` and `power`; None below 2 seeds a side (no
    spread to size it with)."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if min(len(x), len(y)) < 2:
        return None
    difference = float(x.mean() - y.mean())
    return Power(
        difference,
        (float(x.std(ddof=1)), float(y.std(ddof=1))),
        (len(x), len(y)),
        detectable_difference(x, y, alpha, power),
        seeds_needed(x, y, difference, alpha, power),
    )


def paired_difference(x: np.ndarray, y: np.ndarray) -> Estimate:
    """Mean of x − y over paired seeds with its 95 % bootstrap interval (the same seed of
    two conditions shares its world and its robots' first networks)."""
    diff = np.asarray(x, dtype=np.float64) - np.asarray(y, dtype=np.float64)
    low, high = _bootstrap(diff, np.mean)
    return Estimate(float(diff.mean()), float(low), float(high), len(diff))


def signed_rank_p(x: np.ndarray, y: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p of x − y over paired seeds (exact where there are no
    ties or zero differences); NaN where every difference is zero or there is none.
    With n seeds it is never below 2 / 2ⁿ (0.0625 for 5): the smallest `smallest_p` says."""
    diff = np.asarray(x, dtype=np.float64) - np.asarray(y, dtype=np.float64)
    if not np.any(diff):
        return float("nan")
    return float(stats.wilcoxon(diff).pvalue)


def smallest_p(n: int) -> float:
    """The smallest two-sided p a signed-rank test of n paired values can give: every
    difference the same sign, 2 of the 2ⁿ equally likely sign patterns under no effect."""
    return 2.0 / 2**n


@dataclass(frozen=True)
class Paired:
    """x against y over paired seeds: the mean difference with its interval, on how many
    seeds x is higher, and the signed-rank test's p."""

    difference: Estimate
    wins: int
    p_value: float

    @property
    def floor_p(self) -> float:
        """The smallest p as many pairs can give (`smallest_p`): a p at it is as low as
        these seeds allow, however large the effect."""
        return smallest_p(self.difference.n)


def paired(x: np.ndarray, y: np.ndarray) -> Paired:
    """`paired_difference`, the seeds where x > y, and `signed_rank_p` of x against y."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    return Paired(paired_difference(x, y), int((x > y).sum()), signed_rank_p(x, y))
