"""Walk figures draw the traces they are given."""

import numpy as np

from medaextra.plots import control
from medaextra.plots import walk as W
from tests.test_trace import make_trace


def test_walk_figures_draw_the_records():
    rec = make_trace(m=400)
    fig = W.plot_gait({"a": rec}, [(0.5, 2.0), (2.0, 3.5)])
    assert len(fig.axes) == 4  # (record + expected) x 2 windows
    fig = W.plot_alpha({"a": rec})
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), rec["alpha"][:, 0])
    fig = W.plot_paths({"a": rec})
    assert fig.axes[0].lines[0].get_xdata()[-1] == np.float64(rec.base_pos[-1, 0] - rec.start.base_pos[0])
    fig = W.plot_cpg_signals({"a": rec}, window=(0.5, 1.5))
    assert len(fig.axes) == 1
    fig = control.plot_dual_rate(np.arange(3), np.zeros(3), np.zeros(3), 0.214)
    assert len(fig.axes[0].lines) == 4


def test_gait_diagram_takes_the_commanded_row_from_the_named_record():
    a, b = make_trace(m=400), make_trace(m=400)
    b = __import__("dataclasses").replace(b, signals={**b.signals, "fp": 1.0 - a["fp"]})
    fig = W.plot_gait({"a": a, "b": b}, [(0.5, 2.0)], commanded_from="a")
    assert fig.axes[-1].get_ylabel() == "commanded stance (a)"
    assert W.plot_gait({"a": a, "b": b}, [(0.5, 2.0)]).axes[-1].get_ylabel() == "commanded stance (b)"
    import pytest

    with pytest.raises(ValueError, match="commanded_from"):
        W.plot_gait({"a": a}, [(0.5, 2.0)], commanded_from="z")


def test_tables_beside_the_walk_figures():
    a, b = make_trace(m=400), make_trace(m=400, yaw_rate=0.1)
    table = W.metrics_table({("x", "fixed 0.1"): a, "plain": b})
    assert list(table.index) == ["x, fixed 0.1", "plain"] and list(table.columns) == list(W.METRICS_SHOWN.values())
    assert table.loc["plain", "turn [deg]"] == b.metrics()["heading_change_deg"]
    alpha = W.alpha_table(a)
    assert list(alpha.index) == ["RF", "RM", "RH", "LF", "LM", "LH"]
    assert alpha.loc["RF", "10 s original"] == W.reference.ORIGINAL_ALPHA["RF"][0]
    assert alpha.loc["RF", "62.7 s here"] == a["alpha"][-1, 0]  # past the walk's end: its last tick
    contact = W.contact_table({("x", "y"): a})
    assert list(contact.index)[0] == "x, y" and len(contact) == 1 + len(W.reference.ORIGINAL_CONTACT_FRACTION)
    assert W.ORIGINAL_ALPHA_SERIES["t"][-1] == 62.7 and len(W.ORIGINAL_ALPHA_SERIES["LH"]) == 5


def test_full_width_figures_fit_the_column():
    from medaextra.plots.style import FULL_WIDTH_IN, column_width

    assert column_width(2, 3.6) == 7.2 and column_width(3, 3.6) == FULL_WIDTH_IN
    rec = make_trace(m=400)
    assert W.plot_gait({"a": rec}, [(0.5, 1.0), (1.0, 1.5), (1.5, 2.0)]).get_size_inches()[0] <= FULL_WIDTH_IN
    assert W.plot_alpha({"a": rec}).get_size_inches()[0] <= FULL_WIDTH_IN
