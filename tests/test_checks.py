"""The simulated robot is what the book says: IK in pybullet, standing, replay, servo."""

import numpy as np
import pytest

from medaextra.body import trajectories as T
from medaextra.data.footloops import analyse_recording
from medaextra.experiments import checks as D


@pytest.fixture(scope="module")
def traj():
    return T.metric_trajectories(analyse_recording().loops)


def test_package_ik_agrees_with_pybullets_own_links():
    res = D.ik_against_pybullet(60, seed=3)
    assert res["package_max_error_m"] < 1e-9
    assert res["pybullet_max_error_m"] < 1e-6


@pytest.mark.parametrize("masses", ["thesis", "insect"])
def test_standing_is_far_below_the_torque_limit(masses):
    s = D.standing(masses, seconds=1.5)
    assert s.load_share == pytest.approx(1.0, abs=0.02)
    assert 0.12 < s.body_height_m < 0.15
    assert s.max_torque_nm < 0.5 * 30.0
    assert s.drift_m < 0.01


def test_replay_error_shrinks_when_the_cycle_is_slower(traj):
    fast = D.replay(traj, 0.45, cycles=1)
    slow = D.replay(traj, 3.0, cycles=1)
    assert np.all(slow.rmse_mm < fast.rmse_mm)
    assert np.all(slow.rmse_mm < 5.0)  # the servo follows a slow loop within millimetres
    np.testing.assert_allclose(fast.rmse_mm[3:], fast.rmse_mm[:3], rtol=1e-6)  # mirror symmetry


def test_feed_forward_velocity_reduces_the_lag(traj):
    plain = D.replay(traj, 0.45, cycles=1)
    ff = D.replay(traj, 0.45, cycles=1, feed_forward=True)
    assert np.all(ff.rmse_mm < plain.rmse_mm)


def test_servo_is_a_first_order_p_controller_with_a_velocity_limit():
    t, q, qd = D.servo_step(0.1, seconds=0.1)
    remaining = 1 - q / 0.1
    k = np.flatnonzero(np.isclose(t, 0.05))[0]
    assert remaining[k] == pytest.approx(np.exp(-50 * 0.05), abs=0.03)  # P = 0.1 per 2 ms -> 50 s^-1
    t, q, qd = D.servo_step(0.6, seconds=0.1)
    assert qd.max() == pytest.approx(8.727, rel=0.01)  # the large step runs at the velocity limit


def test_model_numbers_are_the_models_constants():
    from medaextra.body.masses import MASS_MODELS
    from medaextra.sim.physics import SimParams

    n = D.model_numbers()
    p = SimParams()
    assert n["servo_rate"] == p.actuation.position_rate_per_s and n["servo_tau_ms"] == 1e3 / n["servo_rate"]
    assert n["position_gain"] == n["servo_rate"] * p.physics_dt_s and n["tick_ms"] == p.control_dt_s * 1e3
    assert n["thesis_kg"] == MASS_MODELS["thesis"].total_kg and n["torque_limit"] == p.actuation.max_torque_nm
    assert n["init_tc"].shape == (3,) and n["init_depths"].shape == (3,) and np.all(n["init_depths"] > 0)
    assert n["start_ctr"] == pytest.approx([20.0, 10.0, 20.0])
    assert D.model_numbers(params=SimParams(solver_iterations=50))["solver_default"] == 50


def test_standing_numbers_and_table():
    stands = [D.standing(name, seconds=1.0) for name in ("thesis", "insect")]
    n = D.standing_numbers(stands, 30.0)
    assert n["tau_thesis"] == stands[0].max_torque_nm and n["insect_torque_ratio"] == 30.0 / stands[1].max_torque_nm
    f = stands[0].foot_force_n
    assert n["mid_share"] == pytest.approx((f[1] + f[4]) / f.sum())
    table = D.standing_table(stands)
    assert list(table.columns) == ["thesis", "insect"] and table.loc["RF load [N]", "thesis"] == f[0]


def test_replay_table_and_step_remaining(traj):
    r = D.replay(traj, 1.0, cycles=1)
    table = D.replay_table({"a": {1.0: r}, "b": {0.5: r, 1.0: r}})
    assert list(table.index) == [("a", "1.000 s"), ("b", "0.500 s"), ("b", "1.000 s")]
    assert table.loc[("a", "1.000 s"), "RM RMSE [mm]"] == r.rmse_mm[1]
    t = np.array([0.01, 0.02, 0.03])
    assert D.step_remaining(t, np.array([0.05, 0.08, 0.1]), 0.1, at_s=0.02) == pytest.approx(0.2)


def test_solver_rows_against_the_reference():
    import pandas as pd

    from medaextra.sim.physics import SimParams

    study = pd.DataFrame({"solver_iterations": [100, 30], "physics_dt_ms": [2.0, 2.0], "forward_m": [1.0, 0.98],
                          "real_time_factor": [3.0, 9.0]})
    p = SimParams(solver_iterations=30)
    assert D.solver_setting(study, p).real_time_factor == 9.0
    n = D.solver_numbers(study, p)
    assert n == {"solver_default_rtf": 9.0, "solver_walk_dev": pytest.approx(0.02),
                 "solver_ref": "100 iterations at 2 ms"}
    with pytest.raises(ValueError, match="no row at 20 iterations"):
        D.solver_setting(study, SimParams(solver_iterations=20))
