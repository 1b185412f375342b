"""The phase of CPG states on a network's centres: the one-tick float path against numpy's."""

import numpy as np

from medaextra.control import networks as N
from medaextra.control.phase import PhaseTable, centre_phase


def test_one_tick_phase_is_bit_identical_to_the_batched_path():
    """The six-state fast path of PhaseTable (plain floats) against its array path (numpy.interp)."""
    table = PhaseTable.of(table_centres())
    assert table._lists is not None
    rng = np.random.default_rng(5)
    states = np.concatenate([rng.normal(0.0, 0.5, (3000, 6, 2)), np.swapaxes(table_centres(), 0, 1)])
    batched = table(states)
    assert all(np.array_equal(table(s), b) for s, b in zip(states, batched))
    nan = np.full((6, 2), np.nan)
    nan[0] = (0.3, 0.2)
    assert np.array_equal(table(nan), table(nan[None])[0], equal_nan=True)


def table_centres():
    from medaextra.control.presets import preset

    return N.network_for(preset("selforg")).centers


def test_a_table_whose_angles_do_not_rise_uses_numpy_interp():
    c = table_centres().copy()
    c[0, 3] = c[0, 2]  # two equal centres: a tie in leg 0's angles
    table = PhaseTable.of(c)
    assert table._lists is None
    o = np.full((6, 2), 0.3)
    assert np.array_equal(table(o), centre_phase(o[None], c)[0])


def test_asking_again_for_the_last_states_gives_their_phases_as_a_new_array():
    """A tick asks for the phase of the states the tick before asked for last: it is kept, not recomputed,
    and handed out as a copy (changing it changes nothing kept)."""
    table = PhaseTable.of(table_centres())
    rng = np.random.default_rng(8)
    a, b = rng.normal(0.0, 0.5, (2, 6, 2))
    fresh_a, fresh_b = table(a[None])[0], table(b[None])[0]  # the batched path: never kept
    first = table(a)
    first[:] = -1.0
    np.testing.assert_array_equal(table(a), fresh_a)
    np.testing.assert_array_equal(table(b), fresh_b)
    np.testing.assert_array_equal(table(a.copy()), fresh_a)  # by value, not by identity
    changed = a.copy()
    changed[5, 1] = np.nextafter(changed[5, 1], 2.0)  # one bit of one state
    np.testing.assert_array_equal(table(changed), table(changed[None])[0])
