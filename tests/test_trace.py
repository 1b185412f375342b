"""Trace metrics on walks with known answers."""

import numpy as np
import pytest

from medaextra.analysis.gait import phase_coherence
from medaextra.body.robot import BODY_LENGTH_M
from medaextra.sim.trace import Start, Trace, cost_of_transport, touchdowns


def make_trace(m=101, yaw_rate=0.0, z=0.13, signals=None):
    """A walk at 0.2 m/s straight ahead from the origin (turning at ``yaw_rate`` rad/s), feet alternating
    every 10 ticks, each joint at 1 rad/s under 2 N m."""
    t = np.arange(1, m + 1) * 0.01
    base = np.zeros((m, 3))
    base[:, 0] = 0.2 * t
    base[:, 2] = z
    rpy = np.zeros((m, 3))
    rpy[:, 2] = yaw_rate * t
    force = (np.arange(m)[:, None] // 10 % 2 == 0) * np.full((m, 6), 50.0)
    z3 = np.zeros((m, 6, 3))
    sig = {"alpha": np.full((m, 6), 0.1), "cpg": np.zeros((m, 6, 2)), "contact": (force > 5.0).astype(float),
           "fp": (force > 5.0) * 0.8} if signals is None else signals
    return Trace(t=t, dt=0.01, start=Start(base_pos=np.array([0.0, 0.0, z]), rpy=np.zeros(3)), targets=z3, q=z3,
                 qd=np.ones((m, 6, 3)), tau=np.full((m, 6, 3), 2.0), foot_force=force, base_pos=base, rpy=rpy,
                 signals=sig, mass_kg=18.0, contact_threshold_n=5.0)


def test_metrics_of_a_known_walk():
    tr = make_trace()
    m = tr.metrics()
    assert m["distance_m"] == pytest.approx(0.202) and m["duration_s"] == pytest.approx(1.01)
    assert m["forward_speed_m_s"] == pytest.approx(0.2)
    assert m["speed_bl_s"] == pytest.approx(0.2 / BODY_LENGTH_M)
    assert m["heading_change_deg"] == pytest.approx(0.0)
    assert not m["fell"] and m["on_floor_fraction"] == 0.0
    assert m["cost_of_transport"] == pytest.approx(18 * 2.0 / (18.0 * 9.81 * 0.2))  # 18 joints x 2 W
    assert tr.touchdowns().tolist() == [5] * 6 and tr.contact_fraction()[0] == pytest.approx(51 / 101)
    assert tr["alpha"][-1].tolist() == [0.1] * 6
    assert tr.path_speed_m_s(0.5) == pytest.approx(0.2) and np.isnan(tr.path_speed_m_s(5.0))
    with pytest.raises(KeyError, match="signals are"):
        tr["beta"]


def test_turning_and_floor_drag():
    m = make_trace(yaw_rate=0.5, z=0.02).metrics()
    assert m["heading_change_deg"] == pytest.approx(np.degrees(0.5 * 1.01), rel=1e-6)
    tr = make_trace(yaw_rate=0.5)
    assert tr.turn_deg() == tr.heading_change_deg and tr.turn_deg(5.0) == 0.0  # after the last tick: no turn
    assert tr.turn_deg(0.5) == pytest.approx(np.degrees(0.5 * (1.01 - 0.5)), abs=np.degrees(0.5 * 0.01))
    assert tr.heading_rate_deg_s(0.5) == pytest.approx(np.degrees(0.5), rel=0.03)  # the ramp's rate
    assert tr.heading_rate_deg_s(5.0) is None  # no tick after 5 s
    tumbling = make_trace(yaw_rate=0.5)
    tumbling.rpy[-1, 0] = np.radians(90.0)  # rolled over at the end: fell
    assert tumbling.fell and tumbling.heading_rate_deg_s(0.5) is None
    assert m["on_floor_fraction"] == 1.0


def test_a_trace_without_an_array_says_so():
    tr = Trace(t=np.arange(1, 4) * 0.01, dt=0.01, start=Start(base_pos=np.zeros(3), rpy=np.zeros(3)),
               targets=np.zeros((3, 6, 3)), q=np.zeros((3, 6, 3)))
    with pytest.raises(ValueError, match="did not record 'foot_force'"):
        tr.contact


def test_touchdowns_count_rising_edges_and_cot_needs_progress():
    c = np.array([[0, 1], [1, 1], [0, 0], [1, 1], [1, 0]])
    np.testing.assert_array_equal(touchdowns(c), [2, 1])
    assert cost_of_transport(np.ones(5), 10.0, 0.0) is None


def test_csv_columns(tmp_path):
    make_trace().to_csv(tmp_path / "w.csv")
    header = (tmp_path / "w.csv").read_text().splitlines()[0].split(",")
    for col in ("t", "foot_force_LH", "foot_contact_RF", "alpha_LM", "cpg1_RH", "cpg2_LF", "base_x", "yaw"):
        assert col in header


def test_phase_coherence_of_locked_and_drifting_legs():
    t = np.arange(1, 1001) * 0.01
    theta = np.zeros((len(t), 6))
    theta[:] = 2 * np.pi * t[:, None] / 0.45
    theta[:, 1] += np.pi / 2  # locked a quarter cycle ahead
    theta[:, 2] += 2 * np.pi * t * 0.7  # drifting
    cpg = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    r, mean = phase_coherence(cpg, t, 0.0, 10.0)
    assert r[0] == pytest.approx(1.0) and r[1] == pytest.approx(1.0) and r[2] < 0.2
    assert mean[1] == pytest.approx(np.pi / 2)
    with pytest.raises(ValueError, match="no ticks"):
        phase_coherence(cpg, t, 50.0, 60.0)


def test_csv_keeps_the_schema_1_names_as_aliases(tmp_path):
    import pandas as pd

    from medaextra.sim.trace import LEGACY_CSV_ALIASES

    make_trace().to_csv(tmp_path / "w.csv")
    frame = pd.read_csv(tmp_path / "w.csv")
    assert list(LEGACY_CSV_ALIASES) == ["force", "o1", "o2"]
    assert (frame["force_LH"] == frame["foot_force_LH"]).all() and list(frame.columns)[-1].startswith(("force_", "o"))
    make_trace().to_csv(tmp_path / "lean.csv", legacy_columns=False)
    assert "force_RF" not in pd.read_csv(tmp_path / "lean.csv")
