import numpy as np
import pytest

from medaextra.control import rbf
from medaextra.experiments import mi_sweep as E


@pytest.fixture(scope="module")
def short_thesis():
    return E.mi_sweep(E.SweepParams(preset="thesis", mi_values=(0.1, 0.3), seconds=2.0, settle_s=1.0))


def test_error_grows_from_the_training_mi_to_the_largest(short_thesis):
    at_train, at_max = short_thesis.runs
    assert np.all(at_train.rmse_mm[:3] < at_max.rmse_mm[:3])
    assert np.all(at_train.command_rmse_mm[:3] < at_max.command_rmse_mm[:3])  # the network's own share too
    assert at_max.period_s == pytest.approx(0.214, abs=0.002)


def test_same_seed_bit_identical():
    p = E.SweepParams(preset="corrected", mi_values=(0.15,), seconds=1.0, settle_s=0.5)
    a = E.mi_sweep(p, seed=3).runs[0]
    b = E.mi_sweep(p, seed=3).runs[0]
    for x, y in ((a.trace["cpg"], b.trace["cpg"]), (a.trace.q, b.trace.q), (a.trace.feet, b.trace.feet),
                 (a.error_mm, b.error_mm)):
        assert x.tobytes() == y.tobytes()
    c = E.mi_sweep(p, seed=4).runs[0]
    assert not np.array_equal(a.trace["cpg"], c.trace["cpg"])  # the seed sets the corrected preset's initial phases  # the seed sets the corrected preset's initial phases


@pytest.mark.parametrize("mi", [0.006, 0.008, 0.005, 0.0, -0.1, float("nan"), None, "0.1"])
def test_non_oscillating_mi_is_a_clear_error(mi):
    with pytest.raises(ValueError, match=r"SweepParams\.mi_values = .* is invalid: must be MI in \(0\.00818, 1\]"):
        E.SweepParams(mi_values=(0.1, mi))


def test_records_are_tidy(short_thesis, tmp_path):
    df = short_thesis.to_frame()
    assert len(df) == 2 * 200 * 6
    assert set(df.leg) == {"RF", "RM", "RH", "LF", "LM", "LH"}
    for col in ("target_x", "foot_z", "tc_target", "fti", "o1", "phase", "error_mm"):
        assert col in df
    short_thesis.to_csv(tmp_path / "s.csv")
    assert (tmp_path / "s.csv").read_text().startswith("mi,tick,t,leg")
    rows = short_thesis.summary()
    assert rows[0].keys() >= {"mi", "leg", "rmse_mm", "period_s"} and len(rows) == 12


def test_network_phase_maps_centres_to_their_samples():
    c = rbf.uniform_centers(0.1)
    centers = np.broadcast_to(c, (6, 40, 2))
    ph = E.network_phase(np.broadcast_to(c[:, None, :], (40, 6, 2)), centers)
    np.testing.assert_allclose(ph[:, 0], np.arange(40) / 40, atol=1e-12)
    mid = (c[3] + c[4]) / 2
    assert 3 / 40 < E.network_phase(np.broadcast_to(mid, (6, 2)), centers)[0] < 4 / 40


def test_sweep_summaries_per_mi(short_thesis):
    sw = short_thesis
    r = sw.runs[1]
    assert sw.median_mm(1) == pytest.approx(np.median(r.error_mm[r.settle_ticks:, :3]))
    assert sw.rms_mm(-1, "foot") == pytest.approx(r.rmse_mm[:3].mean())
    assert sw.rms_mm(-1, "command") == pytest.approx(r.command_rmse_mm[:3].mean())
    assert sw.index_of(0.3) == 1
    with pytest.raises(ValueError, match="kind"):
        sw.rms_mm(0, "servo")
    with pytest.raises(ValueError, match=r"one of \[0.1, 0.3\]"):
        sw.index_of(0.2)
    table = E.sweep_table({"a": sw, "b": sw})
    assert list(table.index) == [("a", 0.1), ("a", 0.3), ("b", 0.1), ("b", 0.3)]
    assert table.loc[("a", 0.3), "RF RMSE [mm]"] == r.rmse_mm[0]
    assert table.loc[("b", 0.1), "period [s]"] == sw.runs[0].period_s
