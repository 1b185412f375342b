import numpy as np

from medaextra import plotting_walk as W
from tests.test_records import _record


def test_diagrams_have_their_boxes():
    fig = W.plot_control_structure()
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert any("CPG" in t for t in texts) and any("learner" in t for t in texts)
    assert len(W.plot_leg_module().axes[0].patches) >= 11 + 10  # boxes and arrows


def test_walk_figures_draw_the_records():
    rec = _record(m=400)
    fig = W.plot_gait({"a": rec}, [(0.5, 2.0), (2.0, 3.5)])
    assert len(fig.axes) == 4  # (record + expected) x 2 windows
    fig = W.plot_alpha({"a": rec})
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), rec.alpha[:, 0])
    fig = W.plot_paths({"a": rec})
    assert fig.axes[0].lines[0].get_xdata()[-1] == np.float64(rec.base_pos[-1, 0] - rec.base_pos[0, 0])
    fig = W.plot_cpg_signals({"a": rec}, window=(0.5, 1.5))
    assert len(fig.axes) == 1
    fig = W.plot_dual_rate(np.arange(3), np.zeros(3), np.zeros(3), 0.214)
    assert len(fig.axes[0].lines) == 4
