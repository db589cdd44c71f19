"""The report's statistics over seeds, against values computed by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mrbench.report.stats import (
    detectable_difference,
    first_reaching,
    iqm,
    prob_improvement,
    seeds_needed,
    sized,
)


def test_the_iqm_is_the_mean_of_the_middle_half() -> None:
    est = iqm(np.array([0.0, 10.0, 20.0, 1000.0]))  # the middle half: 10, 20
    assert est.value == 15.0 and est.n == 4
    assert est.low <= est.value <= est.high
    assert math.isnan(iqm(np.array([5.0])).low)  # one seed: no interval


def test_p_improvement_counts_pairs_and_ties_half() -> None:
    comp = prob_improvement(np.array([3.0, 1.0]), np.array([2.0, 1.0]))
    # pairs (x > y): 3>2, 3>1, 1=1 (half), 1<2 → 2.5 of 4
    assert comp.probability == 2.5 / 4 and (comp.n_x, comp.n_y) == (2, 2)


def test_the_first_step_reaching_a_level() -> None:
    steps, values = np.array([100, 200, 300]), np.array([50.0, 400.0, 500.0])
    assert first_reaching(steps, values, 400) == 200
    assert math.isnan(first_reaching(steps, values, 600))


def test_the_detectable_difference_and_the_seeds_needed_by_hand() -> None:
    x, y = np.array([0.0, 2.0]), np.array([1.0, 3.0])  # each sample variance 2
    z = 1.959964 + 0.841621  # two-sided 5 %, power 80 %
    assert detectable_difference(x, y, 0.05, 0.8) == pytest.approx(z * math.sqrt(2 / 2 + 2 / 2))
    assert seeds_needed(x, y, 1.0, 0.05, 0.8) == math.ceil(z**2 * 4)  # 31.4 → 32
    assert seeds_needed(x, y, 0.0, 0.05, 0.8) == math.inf
    assert math.isnan(detectable_difference(x[:1], y, 0.05, 0.8))


def test_the_power_line_sizes_the_measured_difference_on_both_samples() -> None:
    x, y = np.array([0.0, 2.0, 4.0]), np.array([1.0, 3.0])  # sd 2 and √2; means 2 and 2
    found = sized(x, y, 0.05, 0.8)
    assert found is not None and found.n == (3, 2) and found.difference == 0.0
    assert found.sd == pytest.approx((2.0, math.sqrt(2.0)))
    assert found.detectable == pytest.approx((1.959964 + 0.841621) * math.sqrt(4 / 3 + 2 / 2))
    assert found.needed == math.inf  # no difference: no number of seeds finds it
    assert sized(x - 1.0, y, 0.05, 0.8).difference == -1.0  # mean(x) − mean(y), not |…|
    assert sized(x[:1], y, 0.05, 0.8) is None  # one seed: no spread


def test_the_paired_difference_is_the_mean_of_per_seed_differences() -> None:
    from mrbench.report.stats import paired_difference

    # per seed: 1, 2, 3
    est = paired_difference(np.array([11.0, 22.0, 33.0]), np.array([10.0, 20.0, 30.0]))
    assert (est.value, est.n) == (2.0, 3)
    assert 1.0 <= est.low <= 2.0 <= est.high <= 3.0  # a bootstrap of 3 values stays within them


def test_the_signed_rank_test_is_exact_for_few_seeds() -> None:
    from mrbench.report.stats import paired, signed_rank_p, smallest_p

    up = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    # every difference positive: 2 of the 32 sign patterns are as extreme → 1/16
    assert signed_rank_p(up + 10, np.full(5, 10.0)) == pytest.approx(1 / 16) == smallest_p(5)
    # a paired comparison of 5 seeds knows its floor: 1/16 (must catch the floor taken for
    # the 3 wins, or a fixed number of seeds)
    assert paired(np.array([11.0, 12, 13, 9, 8]), np.full(5, 10.0)).floor_p == 1 / 16
    assert paired(up[:3], up[:3] - 1).floor_p == 1 / 4
    # the smallest difference negative: rank sum 1 or less on either side, 4 of 32 patterns
    assert signed_rank_p(np.array([-1.0, 2, 3, 4, 5]), np.zeros(5)) == pytest.approx(4 / 32)
    assert math.isnan(signed_rank_p(up, up))
