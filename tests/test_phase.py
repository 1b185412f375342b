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
