"""Tests for medaextra.control.impedance: the stiffness learner's fixed point, time constant and bounds."""

import numpy as np
import pytest

from medaextra.control.impedance import ImpedanceParams, impedance_step
from medaextra.control.presets import preset

DT = 0.01


def _settle(params, share_error, k0, seconds):
    """Run the rule on a body whose measured minus commanded stance share is ``share_error(k)``."""
    k, path = k0, []
    for _ in range(int(round(seconds / DT))):
        k = float(impedance_step(k, np.full(6, share_error(k)), np.zeros(6), DT, params))
        path.append(k)
    return np.array(path)


def test_the_rule_settles_where_the_share_error_meets_its_target():
    """u(k) = a - b ln k falls with stiffness: the fixed point is k* = exp((a - target) / b), approached as
    exp(-t / tau) in ln k with tau = 1 / (rate b)."""
    p = ImpedanceParams(rule="stance", low_nm_per_rad=10.0, high_nm_per_rad=1000.0)
    a, b = 0.5, 0.1
    k_star = np.exp((a - p.target) / b)
    path = _settle(p, lambda k: a - b * np.log(k), p.start_nm_per_rad, 60.0)
    assert path[-1] == pytest.approx(k_star, rel=1e-6)
    tau = 1.0 / (p.rate_per_s * b)  # 5 s
    left = np.log(path[int(round(tau / DT)) - 1] / k_star) / np.log(p.start_nm_per_rad / k_star)
    assert left == pytest.approx(np.exp(-1.0), abs=0.01)


def test_without_a_fixed_point_the_springs_go_to_a_bound():
    p = ImpedanceParams(rule="stance")
    assert _settle(p, lambda k: 0.2, p.start_nm_per_rad, 20.0)[-1] == p.high_nm_per_rad  # feet stay down: stiffen
    assert _settle(p, lambda k: -0.2, p.start_nm_per_rad, 20.0)[-1] == p.low_nm_per_rad  # feet lift early: soften


def test_contact_and_stance_as_legs_and_many_robots_at_once():
    p = ImpedanceParams(rule="stance")
    contact = np.array([[1, 1, 1, 0, 0, 0], [1, 1, 1, 1, 1, 1]], bool)
    stance = np.array([[1, 1, 1, 1, 1, 1], [1, 1, 1, 1, 1, 1]], bool)
    k = impedance_step(np.array([100.0, 100.0]), contact, stance, DT, p)
    np.testing.assert_allclose(k, 100.0 * np.exp(p.rate_per_s * DT * (np.array([-0.5, 0.0]) - p.target)))
    assert k[0] < 100.0 < k[1]


def test_bad_settings_name_the_field():
    with pytest.raises(ValueError, match=r"ImpedanceParams\.rule"):
        ImpedanceParams(rule="always")
    with pytest.raises(ValueError, match=r"ImpedanceParams\.start_nm_per_rad"):
        ImpedanceParams(start_nm_per_rad=500.0)
    with pytest.raises(ValueError, match=r"ImpedanceParams\.rate_per_s"):
        ImpedanceParams(rate_per_s=-1.0)


def test_only_the_adapted_preset_learns_its_springs():
    assert preset("adapted").impedance.active and preset("adapted").coordination.rule == "cruse"
    assert not any(preset(name).impedance.active for name in ("thesis", "selforg", "emergent", "coordinated", "scheduled"))
