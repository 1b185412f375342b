"""Gait metrics on synthetic contact sequences with known answers."""

import numpy as np
import pytest

from medaextra.analysis import footfalls
from medaextra.analysis import gait as G

TRIPOD = G.TEMPLATES["tripod"]


WAVE = G.TEMPLATES["wave"]


def test_event_phases_of_a_known_tripod():
    c, t = footfalls.synthetic_contact(TRIPOD, period_s=0.45, duty=0.6, seconds=20.0)
    a = G.analyse(c, t)
    assert a.locked and a.convergence_cycle == 0
    np.testing.assert_allclose(a.mean_phases, TRIPOD, atol=0.03)
    np.testing.assert_allclose(a.periods, 0.45, atol=0.011)
    np.testing.assert_allclose(a.duty, 0.6, atol=0.02)
    assert a.gait_class == "tripod" and a.class_distance < 0.03


def test_event_phases_take_the_lift_off_nearest_the_legs_mean_phase():
    ref = np.arange(0.0, 10.0, 1.0)  # the reference leg (LH) lifts off every second
    steady = ref[:-1] + 0.25  # a leg a quarter cycle behind
    edge = ref + np.where(np.arange(len(ref)) % 2, 0.02, -0.02)  # in step with the reference, jittering
    double = np.sort(np.r_[ref[:-1] + 0.6, ref[3] + 0.1])  # 0.6 behind, with one extra lift-off early in cycle 3
    lift = [steady, edge, double, np.array([]), ref[:-1] + 0.5, ref]
    phases, periods, starts = G.event_phases(lift)
    np.testing.assert_allclose(phases[:, 0], 0.25)
    assert np.allclose(np.abs(np.mod(phases[:, 1] + 0.5, 1.0) - 0.5), 0.02)  # never a missed or doubled cycle
    np.testing.assert_allclose(phases[:, 2], 0.6)  # the extra lift-off (0.1) is not the nearest to the mean
    assert np.isnan(phases[:, 3]).all()  # a leg that never lifts off
    np.testing.assert_allclose(phases[:, 4], 0.5) and np.testing.assert_allclose(phases[:, 5], 0.0)
    np.testing.assert_allclose(periods, 1.0) and np.testing.assert_allclose(starts, ref[:-1])
    empty = G.event_phases([np.array([])] * 6)
    assert empty[0].shape == (0, 6) and len(empty[1]) == 0


def test_wave_class_and_direction():
    c, t = footfalls.synthetic_contact(WAVE, period_s=0.7, duty=0.8, seconds=30.0)
    a = G.analyse(c, t)
    assert a.gait_class == "wave" and a.direction == "back-to-front"
    rev = np.mod(-np.array(WAVE), 1.0)
    assert G.wave_direction(rev) == "front-to-back"


def test_mirror_tetrapod_is_the_same_class():
    m = G.mirror_phases(np.array(G.TEMPLATES["tetrapod"]))
    cls, d, tmpl = G.classify(m)
    assert cls == "tetrapod" and tmpl == "tetrapod-mirror" and d < 1e-9


def test_random_phases_are_unclassified_and_jitter_breaks_the_lock():
    rng = np.random.default_rng(3)
    cls, d, _ = G.classify(np.r_[rng.uniform(0, 1, 5), 0.0] * 0 + np.array([0.1, 0.3, 0.9, 0.55, 0.75, 0.0]))
    assert cls == "unclassified" and d > 0.15
    c, t = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 20.0, jitter_s=0.04, rng=rng)
    assert not G.analyse(c, t).locked


def test_convergence_cycle_of_a_pattern_that_locks_late():
    # drifting phases for 10 s, then a steady tripod
    c1, t1 = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 10.0, jitter_s=0.06, rng=np.random.default_rng(1))
    c2, t2 = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 10.0)
    c = np.vstack([c1, c2])
    t = np.r_[t1, t2 + 10.0]
    a = G.analyse(c, t)
    assert a.locked
    assert 10.0 - 10 * 0.45 <= a.starts[a.convergence_cycle] <= 10.0 + 0.5
    assert a.convergence_s == pytest.approx(a.starts[a.convergence_cycle])


def test_emergence_over_seeds():
    from medaextra.experiments.results import SeedResult, SelforgResult

    good = G.analyse(*footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0)).summary()
    bad = G.analyse(*footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0, jitter_s=0.05)).summary()
    seeds = [{"seed": i, **(good if i < 8 else bad), **{f"contact_{k}": v for k, v in bad.items()},
              "speed_bl_s": 0.3, "fell": False} for i in range(10)]
    e = SelforgResult(params=None, seeds=[SeedResult.from_json(d) for d in seeds]).aggregate
    assert e["fraction_locked"] == 0.8 and e["majority_class"] == "tripod" and e["majority_fraction"] == 0.8
    assert e["cluster_fraction"] == 1.0 and e["contact_fraction_locked"] == 0.0


def test_circular_std_values():
    assert G.circular_std(np.array([0.2, 0.2, 0.2]))[()] == pytest.approx(0.0, abs=1e-6)
    assert G.circular_std(np.array([0.0, 0.5])) > 5  # opposite phases: R ~ 0
    assert G.circular_std(np.array([0.0, np.nan])) == np.inf


@pytest.mark.parametrize("window", [3, 8, 10, 12])
def test_lock_windows_are_each_windows_circular_std_and_cv_to_the_bit(window):
    rng = np.random.default_rng(window)
    for k in (0, window - 1, window, 40):  # no window, still none, one, many
        phases = rng.random((k, 6)) * 0.3 + rng.random(6)
        periods = 0.5 + 0.05 * rng.standard_normal(k)
        if k > 5:
            phases[5, 2] = np.nan  # a leg without an event there: its windows are inf
        lock = G.LockCriterion(window=window)
        std, cv, ok = G.lock_windows(phases, periods, lock)
        n = max(k - window + 1, 0)
        assert std.shape == (n, 6) and cv.shape == ok.shape == (n,)
        for w in range(n):
            assert np.array_equal(std[w], G.circular_std(phases[w:w + window], axis=0))  # the same bits
            chunk = periods[w:w + window]
            assert cv[w] == chunk.std() / chunk.mean()
        assert np.array_equal(ok, np.all(std < lock.std_max_rad, axis=1) & (cv < lock.cv_max))
        if k > 5 and n:
            assert np.isinf(std[max(0, 6 - window):6, 2]).all() and not ok[max(0, 6 - window):6].any()


def test_recovery_after_a_knock_and_with_a_leg_left_out():
    tripod = np.array(TRIPOD)
    knocked = tripod.copy()
    knocked[3] = 0.5  # LF half a cycle off for a while
    parts = [footfalls.synthetic_contact(tripod, 0.45, 0.6, 9.0), footfalls.synthetic_contact(knocked, 0.45, 0.6, 0.45 * 3),
             footfalls.synthetic_contact(tripod, 0.45, 0.6, 9.0)]
    c = np.vstack([p[0] for p in parts])
    t = np.arange(len(c)) * 0.01
    a = G.analyse(c, t)
    r = G.recovery(a, 9.0)
    assert r["pre_locked"] and r["final_distance"] < 0.02
    assert 2 <= r["returned_cycles"] <= 5  # three knocked cycles, the first one partly before the knock
    assert r["relocked_cycles"] is not None
    # the same with LF left out: nothing changed on the kept legs
    r2 = G.recovery(a, 9.0, ignore=(3,))
    assert r2["returned_cycles"] == 0
    # never comes back: returned is None
    c3 = np.vstack([parts[0][0], footfalls.synthetic_contact(knocked, 0.45, 0.6, 9.0)[0]])
    r3 = G.recovery(G.analyse(c3, np.arange(len(c3)) * 0.01), 9.0)
    assert r3["returned_cycles"] is None and r3["final_distance"] == pytest.approx(0.5, abs=0.02)


def test_steps_per_cycle_counts_a_double_step():
    c, t = footfalls.synthetic_contact((0.0, 0.5, 0.0, 0.5, 0.0, 0.5), 0.6, 0.7, 12.0)
    c2 = c.copy()
    c2[:, 0] = footfalls.synthetic_contact((0.0,), 0.3, 0.7, 12.0)[0][:, 0]  # RF steps at twice the rhythm
    a = G.analyse(c2, t)
    assert a.steps_per_cycle[0] == pytest.approx(2.0, abs=0.1) and a.steps_per_cycle[1] == pytest.approx(1.0, abs=0.1)
    assert not a.locked or a.steps_per_cycle[0] > 1.5


def test_a_leg_that_never_lifts_off_has_no_phase_and_no_warning():
    import warnings

    contact, t = footfalls.synthetic_contact(G.TEMPLATES["tripod"], 0.45, 0.6, 12.0)
    contact[:, 0] = True  # RF stays down the whole run
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        phases, _, _ = G.event_phases(footfalls.liftoffs(contact, t))
        a = G.analyse(contact, t)
    assert np.isnan(phases[:, 0]).all() and np.isfinite(phases[:, 1:]).all()
    assert a.gait_class == "unclassified" and not a.locked
