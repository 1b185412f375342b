"""Single walks in numbers, on traces with known answers."""

import numpy as np
import pytest

from medaextra.analysis import runs
from tests.test_trace import make_trace


def test_contacts_after_the_onset():
    tr = make_trace(m=400)  # feet alternate every 10 ticks, commanded stance where in contact
    assert runs.contact_share(tr, 1.0) == pytest.approx(tr["contact"][tr.t > 1.0].mean())
    assert runs.stance_agreement(tr, 1.0) == 1.0
    flipped = make_trace(m=400, signals={**tr.signals, "fp": 1.0 - tr["fp"]})
    assert runs.stance_agreement(flipped, 1.0) == 0.0
    edges = (np.diff(tr["contact"][tr.t > 1.0], axis=0) > 0).sum(axis=0).mean()
    assert runs.touchdowns_per_cycle(tr, 1.0, n_cycles=2.0) == pytest.approx(edges / 2.0)


def test_late_mean_is_over_the_last_seconds():
    tr = make_trace(m=400)
    error = np.zeros((400, 6))
    error[tr.t > tr.t[-1] - 1.0] = 2.0
    tr = make_trace(m=400, signals={**tr.signals, "error": error})
    assert runs.late_mean(tr, "error", 1.0) == 2.0
    assert runs.late_mean(tr, "error", 2.0) == pytest.approx(1.0, abs=0.01)
