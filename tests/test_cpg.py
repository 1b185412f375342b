import numpy as np
import pytest

from medaextra.control import cpg
from medaextra.data import reference

# book appendix §3.1: periods in steps, computed independently (the oracle)
ORACLE = [(0.01, 229), (0.02, 118), (0.05, 68.0), (0.08, 51.3), (0.10, 44.68), (0.12, 39.8), (0.15, 34.4),
          (0.19, 29.4), (0.20, 28.4), (0.25, 24.3), (0.30, 21.4), (0.40, 17.4)]


@pytest.mark.parametrize("mi, expected", ORACLE)
def test_period_matches_the_known_values(mi, expected):
    tol = 1.0 if mi <= 0.02 else 0.1
    assert cpg.period(mi) == pytest.approx(expected, abs=tol)


@pytest.mark.parametrize("mi", [0.0, 0.005, 0.006, 0.008, -0.1])
def test_no_oscillation_is_a_clear_error(mi):
    with pytest.raises(ValueError, match=rf"CPGParams\.mi = {mi!r} does not oscillate"):
        cpg.period(mi)


def test_outputs_bounded_and_limit_cycle_amplitude():
    o = cpg.run(3000)
    assert np.all(np.abs(o) < 1)
    late = o[1000:]
    assert 0.85 < late[:, 0].max() < 0.92 and -0.92 < late[:, 0].min() < -0.85  # ~ +-0.88 (§3.1)


def test_vectorized_over_legs_equals_one_at_a_time():
    rng = np.random.default_rng(0)
    o0 = rng.uniform(-0.5, 0.5, size=(6, 2))
    fb = rng.normal(0, 0.05, size=(6, 2))
    p = cpg.CPGParams()
    o_all, a_all = cpg.so2_step(o0, p, fb)
    for i in range(6):
        o_i, a_i = cpg.so2_step(o0[i], p, fb[i])
        assert np.array_equal(o_i, o_all[i]) and np.array_equal(a_i, a_all[i])


def test_step_is_the_thesis_equations():
    p = cpg.CPGParams(mi=0.1)
    o = np.array([0.3, -0.2])
    s = np.array([0.01, -0.02])
    a1 = 1.4 * 0.3 + 0.28 * -0.2 + 0.01 + 0.01
    a2 = 1.4 * -0.2 - 0.28 * 0.3 + 0.01 - 0.02
    o_next, a = cpg.so2_step(o, p, s)
    assert np.allclose(a, [a1, a2]) and np.allclose(o_next, np.tanh([a1, a2]))


def test_rotation_is_clockwise():
    o = cpg.run(500)[400:]
    theta = np.unwrap(np.arctan2(o[:, 1], o[:, 0]))
    assert theta[-1] < theta[0]


def test_params_validation():
    with pytest.raises(ValueError, match=r"CPGParams\.mi = 2\.0 is invalid"):
        cpg.CPGParams(mi=2.0)


def test_the_oscillation_threshold_brackets_the_bifurcation():
    """Many CPGs at once, MI around the threshold: below 0.00817 every state settles, above 0.00818 none does."""
    mis = np.array([0.0080, 0.0081, 0.00817, 0.00818, 0.0083, 0.009])
    o = np.tile([0.0, 0.2], (len(mis), 1))
    w_self, w_cross, bias = 1.4, 0.18, 0.01
    for _ in range(60_000):
        c = w_cross + mis
        o = np.tanh(np.stack([w_self * o[:, 0] + c * o[:, 1] + bias, w_self * o[:, 1] - c * o[:, 0] + bias], axis=1))
    moved = np.zeros(len(mis))
    for _ in range(6000):
        c = w_cross + mis
        new = np.tanh(np.stack([w_self * o[:, 0] + c * o[:, 1] + bias, w_self * o[:, 1] - c * o[:, 0] + bias], axis=1))
        moved = np.maximum(moved, np.abs(new - o).max(axis=1))
        o = new
    settled = moved < 1e-9
    np.testing.assert_array_equal(settled, mis < cpg.MIN_OSCILLATING_MI)
    assert cpg.period(0.0083) > 500  # slow, but measured (the run is extended)


def test_table_4_3_maps_every_entry():
    t = cpg.parameter_table()
    assert list(t.index) == [name for name, _, _ in reference.THESIS_TABLE_4_3]
    assert t.loc["α", "value here"] == "0.01" and t.loc["MI", "field"] == "CPGParams.mi"
    assert t.loc["O_N2", "value here"] == f"{cpg.INITIAL_STATE[1]:g}"


def test_period_refuses_the_stated_threshold_as_its_message_says():
    with pytest.raises(ValueError, match=r"needs MI > 0\.00818"):
        cpg.period(cpg.MIN_OSCILLATING_MI)
    assert cpg.period(0.0083) > 500
