"""Statistics over seeds: bootstrap intervals, separation, shares."""

import math

import numpy as np
import pytest

from medaextra.analysis import stats


def test_interval_brackets_the_statistic_and_is_reproducible():
    values = np.random.default_rng(3).normal(1.0, 0.2, 20)
    low, high = stats.bootstrap_interval(values)
    assert low <= np.median(values) <= high
    assert (low, high) == stats.bootstrap_interval(values)  # seeded
    assert high - low < 0.3  # about 2 * 1.645 * 1.25 * 0.2 / sqrt(20) ~ 0.18
    m_low, m_high = stats.bootstrap_interval(values, np.mean)
    assert m_low <= values.mean() <= m_high


def test_interval_of_degenerate_inputs():
    assert stats.bootstrap_interval([2.0]) == (2.0, 2.0)
    assert all(math.isnan(v) for v in stats.bootstrap_interval([None, float("nan")]))
    assert stats.bootstrap_interval([1.0, None, 1.0]) == (1.0, 1.0)  # missing values left out
    with pytest.raises(ValueError, match="level"):
        stats.bootstrap_interval([1.0], level=1.0)


def test_separated_needs_more_than_the_spread():
    rng = np.random.default_rng(0)
    a, b = rng.normal(0.0, 1.0, 20), rng.normal(3.0, 1.0, 20)
    assert stats.separated(a, b) and not stats.separated(b, a)
    near = a + 0.05  # a near-tie: no claim either way
    assert not stats.separated(a, near) and not stats.separated(near, a)
    assert not stats.separated([], b)


def test_shares_and_their_wilson_interval():
    assert stats.share([True, False, True, None]) == pytest.approx(2 / 3)
    assert math.isnan(stats.share([]))
    low, high = stats.share_interval([1] * 10 + [0] * 10)
    assert low < 0.5 < high and 0.0 <= low and high <= 1.0
    assert stats.share_interval([1] * 20)[1] == pytest.approx(1.0)
    low20, _ = stats.share_interval([1] * 20)
    assert 0.85 < low20 < 0.95  # 20 of 20 at 90 %: z^2 / (n + z^2) below 1
    assert stats._normal_quantile(0.95) == pytest.approx(1.6448536, abs=1e-6)


def test_wilson_interval_and_separated_shares():
    assert all(math.isnan(v) for v in stats.wilson_interval(0, 0))  # no seeds
    low, high = stats.wilson_interval(10, 20)
    assert low == pytest.approx(0.3284, abs=2e-3) and high == pytest.approx(0.6716, abs=2e-3)
    with pytest.raises(ValueError, match="successes"):
        stats.wilson_interval(21, 20)
    assert stats.shares_separated(0.05, 20, 0.5, 20)      # 1 of 20 against 10 of 20
    assert not stats.shares_separated(0.3, 20, 0.5, 20)   # 6 against 10 of 20: within chance
    assert not stats.shares_separated(0.5, 20, 0.05, 20)
