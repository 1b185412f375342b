"""Footfalls from foot forces: debouncing, brief unloadings, scuffs."""

import numpy as np

from medaextra.analysis import footfalls
from medaextra.analysis import gait as G

TRIPOD = G.TEMPLATES["tripod"]


def test_debounce_removes_short_gaps_and_blips():
    c = np.array([1, 1, 1, 0, 1, 1, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1], bool)[:, None].repeat(6, 1)
    d = footfalls.debounce(c, min_on=2, min_off=2)[:, 0]
    assert d[3]  # one-tick gap filled
    assert not d[10]  # one-tick blip removed
    assert d[:7].all() and not d[7:14].any()


def test_debounce_of_one_tick_limits_keeps_every_run_as_the_run_by_run_merge_does():
    c = np.random.default_rng(3).uniform(size=(400, 6)) < 0.5  # runs of every length from one tick on
    kept = footfalls.debounce(c.astype(float), min_on=1, min_off=1)
    assert kept.dtype == bool and kept is not c
    np.testing.assert_array_equal(kept, c)
    for i in range(6):  # the merge itself, which the short cut skips, removes nothing either
        np.testing.assert_array_equal(footfalls._debounce_column(c[:, i].copy(), 1, 1), c[:, i])


def test_footfalls_bridge_brief_unloading_and_ignore_scuffs():
    dt, weight = 0.01, 100.0
    c, t = footfalls.synthetic_contact((0.0, 0.5, 0.0, 0.5, 0.0, 0.5), 0.7, 0.7, 14.0, dt)
    force = np.where(c, 40.0, 0.0)
    chattered = force.copy()
    inside = lambda col, value: [i for i in range(8, len(t) - 16) if np.all(c[i - 6:i + 11, col] == value)]
    chattered[np.array(inside(0, True)[::25])[:, None] + np.arange(5), 0] = 0.0  # 50-ms unloadings in stance
    chattered[np.array(inside(1, False)[::10])[:, None] + np.arange(2), 1] = 30.0  # 20-ms toe scuffs in swing
    raw = chattered > footfalls.FootfallParams().threshold_fraction * weight
    assert (np.diff(raw[:, 0].astype(int)) < 0).sum() > 2 * (np.diff(c[:, 0].astype(int)) < 0).sum()
    ff = footfalls.footfalls(chattered, dt, weight)
    np.testing.assert_array_equal(ff[20:-20], c[20:-20])
    a = G.analyse(ff, t, min_on=1, min_off=1)
    np.testing.assert_allclose(a.steps_per_cycle, 1.0, atol=0.05)


def test_unloading_runs_split_by_commanded_phase():
    force = np.full((30, 6), 50.0)
    force[5:8, 0] = 0.0  # 3 ticks, inside commanded stance
    force[15:27, 0] = 0.0  # 12 ticks, a swing
    commanded = np.ones((30, 6), bool)
    commanded[14:28, :] = False
    stance, swing = footfalls.unloading_runs(force, commanded, 5.0)
    assert list(stance) == [3] and list(swing) == [12]


def test_swings_per_cycle_counts_each_commanded_cycle():
    period, duty = 0.7, 0.7
    commanded, t = footfalls.synthetic_contact([0.0] * 6, period, duty, seconds=14.0)
    measured = commanded.copy()
    shifted = np.roll(measured[:, 1], 5)  # RM lifts 50 ms late: still one swing per cycle
    measured[:, 1] = shifted
    k = int(round(0.4 / 0.01)) + np.arange(int(round(0.12 / 0.01)))  # mid-stance of each RF cycle ...
    for c in range(3, 8):  # ... an extra 120-ms swing in 5 of its cycles
        measured[k + int(round(c * period / 0.01)), 0] = False
    measured[:, 2] = True  # RH never lifts
    counts = footfalls.swings_per_cycle(measured, commanded, t, after_s=1.0)
    n = len(counts[3])
    assert 16 <= n <= 19 and all(len(c) == n for c in counts)
    np.testing.assert_array_equal(counts[3], 1)
    np.testing.assert_array_equal(counts[1], 1)
    assert (counts[0] == 2).sum() == 5 and counts[0].max() == 2
    np.testing.assert_array_equal(counts[2], 0)
    share = footfalls.clean_share(counts)
    np.testing.assert_allclose(share[[1, 2, 3]], [1.0, 0.0, 1.0])
    assert share[0] == 1 - (counts[0] == 2).sum() / n
    assert np.isnan(footfalls.clean_share([np.zeros(0, int)])[0])


def test_duty_factor_is_the_contact_share_and_nan_without_ticks():
    import warnings

    contact = np.zeros((4, 6), bool)
    contact[:3, 0] = True
    contact[:, 5] = True
    assert np.array_equal(footfalls.duty_factor(contact), [0.75, 0, 0, 0, 0, 1.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an empty window is undefined, quietly: no numpy warning
        empty = footfalls.duty_factor(contact[4:])
    assert empty.shape == (6,) and np.isnan(empty).all()


def test_tripod_coordination_strength_is_one_for_a_perfect_tripod_and_falls_with_the_spread():
    from medaextra.analysis.footfalls import synthetic_contact, tripod_coordination

    c, t = synthetic_contact((0.5, 0.0, 0.5, 0.0, 0.5, 0.0), 0.5, 0.6, 10.0)
    tcs = tripod_coordination(c, t, after_s=1.0)
    assert len(tcs) >= 30 and np.allclose(tcs, 1.0)
    d = 0.02  # cycles between the legs of a tripod: onsets 0, d, 2d, swing 0.2 s -> (0.2 - 2 x 0.01) / (0.2 + 2 x 0.01)
    c, t = synthetic_contact((0.5 + d, 0.0, 0.5 + 2 * d, d, 0.5, 2 * d), 0.5, 0.6, 10.0)
    np.testing.assert_allclose(tripod_coordination(c, t, after_s=1.0), 0.18 / 0.22, atol=1e-9)
    c, t = synthetic_contact(tuple(np.arange(6) / 6), 0.5, 0.6, 10.0)  # a wave: never three swing together
    assert np.all(tripod_coordination(c, t, after_s=1.0) == 0)
