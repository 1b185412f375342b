import math

import numpy as np
import pytest

from medaextra.control.learning import DualRateParams, dual_rate_step


def test_fixed_point_for_a_constant_error():
    p = DualRateParams()
    assert p.fixed_point(1.0) == pytest.approx(0.006 / 0.43 + 0.0004 / 0.002, rel=1e-12)
    assert p.fixed_point(1.0) == pytest.approx(0.2140, abs=5e-5)
    kf = ks = np.zeros(6)
    for _ in range(20000):
        kf, ks, alpha = dual_rate_step(kf, ks, np.ones(6), p)
    np.testing.assert_allclose(alpha, p.fixed_point(1.0), rtol=1e-9)
    np.testing.assert_allclose(kf, 0.006 / 0.43, rtol=1e-12)


def test_time_constants():
    p = DualRateParams()
    fast, slow = p.time_constants
    assert fast == pytest.approx(-1 / math.log(0.57)) and slow == pytest.approx(499.5, abs=0.5)
    # the slow state reaches 1 - 1/e of its fixed point after about `slow` ticks
    kf = ks = np.zeros(1)
    for _ in range(int(round(slow))):
        kf, ks, _ = dual_rate_step(kf, ks, np.ones(1), p)
    assert ks[0] / (0.0004 / 0.002) == pytest.approx(1 - math.exp(-1), abs=0.002)
    # the fast state is 1 - A_f^n of its fixed point after n ticks
    kf = ks = np.zeros(1)
    for _ in range(3):
        kf, ks, _ = dual_rate_step(kf, ks, np.ones(1), p)
    assert kf[0] == pytest.approx(0.006 / 0.43 * (1 - 0.57**3), rel=1e-12)


def test_zero_error_decays_and_params_validated():
    p = DualRateParams()
    kf, ks, alpha = dual_rate_step(np.full(2, 0.1), np.full(2, 0.1), np.zeros(2), p)
    np.testing.assert_allclose(alpha, 0.1 * 0.57 + 0.1 * 0.998)
    with pytest.raises(ValueError, match=r"DualRateParams\.a_slow"):
        DualRateParams(a_slow=1.0)


@pytest.mark.slow
def test_budget_gain_settles_where_the_error_meets_the_budget():
    """With an error that grows with alpha, e(alpha) = e0 + k alpha, the gain's fixed point is
    alpha* = (budget - e0) / k, whatever it starts from."""
    from medaextra.control.learning import BudgetParams, budget_step

    p = BudgetParams(budget=0.12, rate_per_s=1.0, memory_s=0.5, floor=0.0, ceiling=1.0, shared=False)
    e0, k = 0.08, 1.0
    for start in (0.0, 0.2):
        e_bar, alpha = np.full(6, e0), np.full(6, start)
        for _ in range(200_000):
            e_bar, alpha = budget_step(e_bar, alpha, e0 + k * alpha, p, 0.01)
        np.testing.assert_allclose(alpha, (p.budget - e0) / k, atol=1e-6)
        np.testing.assert_allclose(e_bar, p.budget, atol=1e-6)


def test_budget_gain_stays_within_floor_and_ceiling():
    from medaextra.control.learning import BudgetParams, budget_step

    p = BudgetParams()
    e_bar, alpha = np.zeros(6), np.zeros(6)
    e_bar, alpha = budget_step(e_bar, alpha, np.zeros(6), p, 0.01)
    assert np.all(alpha == p.floor)  # from 0 (before feedback starts): clipped up to the floor
    for _ in range(5000):  # no error at all: up to the ceiling
        e_bar, alpha = budget_step(e_bar, alpha, np.zeros(6), p, 0.01)
    assert np.all(alpha == p.ceiling)
    for _ in range(5000):  # always wrong: down to the floor
        e_bar, alpha = budget_step(e_bar, alpha, np.ones(6), p, 0.01)
    assert np.all(alpha == p.floor)
    # the running mean is a first-order low-pass with time constant memory_s
    e_bar, _ = budget_step(np.zeros(6), np.zeros(6), np.ones(6), p, 0.01)
    assert e_bar[0] == pytest.approx(0.01 / p.memory_s)


@pytest.mark.parametrize("field,value", [("budget", 0.0), ("budget", 1.5), ("rate_per_s", -1.0), ("memory_s", 0.0),
                                         ("floor", -0.1), ("ceiling", 0.001), ("ceiling", float("nan")),
                                         ("shared", 1)])
def test_budget_params_reject_bad_values(field, value):
    from medaextra.control.learning import BudgetParams

    with pytest.raises(ValueError, match=f"BudgetParams.{field}"):
        BudgetParams(**{field: value})


@pytest.mark.slow
def test_shared_budget_gain_settles_where_the_legs_mean_error_meets_the_budget():
    from medaextra.control.learning import BudgetParams, budget_step

    p = BudgetParams(budget=0.12, rate_per_s=1.0, memory_s=0.5, floor=0.0, ceiling=1.0)
    assert p.shared
    e0, k = np.array([0.05, 0.02, 0.08, 0.05, 0.02, 0.08]), 1.0  # the middle legs err least
    e_bar, alpha = e0.copy(), np.zeros(6)
    for _ in range(200_000):
        e_bar, alpha = budget_step(e_bar, alpha, e0 + k * alpha, p, 0.01)
    np.testing.assert_allclose(alpha, (p.budget - e0.mean()) / k, atol=1e-6)  # one number for every leg
    per_leg = BudgetParams(budget=0.12, rate_per_s=1.0, memory_s=0.5, floor=0.0, ceiling=1.0, shared=False)
    e_bar, alpha = e0.copy(), np.zeros(6)
    for _ in range(200_000):
        e_bar, alpha = budget_step(e_bar, alpha, e0 + k * alpha, per_leg, 0.01)
    np.testing.assert_allclose(alpha, (p.budget - e0) / k, atol=1e-6)  # the legs' gains spread apart


def test_dual_rate_response_approaches_the_fixed_point():
    from medaextra.control.learning import dual_rate_response

    p = DualRateParams()
    hist = dual_rate_response(p, ticks=3000)
    assert hist.shape == (3000, 2)
    assert hist[0, 0] == pytest.approx(p.b_fast) and hist[0, 1] == pytest.approx(p.b_slow)
    assert hist[-1].sum() == pytest.approx(p.fixed_point(1.0), abs=0.01)
    np.testing.assert_allclose(dual_rate_response(p, ticks=10, error=2.0), 2 * dual_rate_response(p, ticks=10))


def test_near_fixed_point_of_each_error():
    import pandas as pd

    from medaextra.control.learning import near_fixed_point

    p = DualRateParams()
    error = pd.Series([1.0, 2.0, 1.0])
    alpha = pd.Series([p.fixed_point(1.0), 1.3 * p.fixed_point(2.0), 2 * p.fixed_point(1.0)])
    assert list(near_fixed_point(alpha, error, p)) == [True, True, False]
    assert bool(near_fixed_point(0.21, 1.0, p)) and not near_fixed_point(0.21, 1.0, p, rtol=0.0, atol=0.0)
