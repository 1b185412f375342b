import matplotlib

matplotlib.use("Agg")
import numpy as np
import pandas as pd
import pytest

from medaextra.plots.emergence import plot_budget, plot_duty_vs_mi, plot_heatmaps


def test_heatmaps_label_every_cell_and_outline_the_best():
    t = pd.DataFrame([[0.1, 0.5], [0.9, np.nan]], index=pd.Index([0.01, 0.02], name="alpha"),
                     columns=pd.Index([0.0, 0.333], name="g / alpha"))
    fig = plot_heatmaps({"a": t, "b": t * 2}, best=(0.02, 0.0))
    axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"][:2]
    texts = sorted(t.get_text() for t in axes[0].texts)
    assert texts == ["-", "0.10", "0.50", "0.90"]
    rect = [p for p in axes[0].patches]
    assert len(rect) == 1 and rect[0].get_xy() == (-0.5, 0.5)  # row 0.02, column 0.0


def test_duty_and_budget_plots_show_their_data():
    mis = [0.05, 0.1]
    fig = plot_duty_vs_mi(mis, np.full((2, 6), 0.6), np.full((2, 6), 0.7), {"tripod": 0.5})
    ax = fig.axes[0]
    assert len(ax.lines) == 6 + 1 + 1  # six legs, the commanded mean, one template
    fig = plot_budget({0.1: (np.array([0.01, 0.02]), np.array([0.1, 0.12]))}, 0.11, {0.1: (0.015, 0.11)})
    ys = [line.get_ydata() for line in fig.axes[0].lines]
    assert any(np.allclose(y, [0.1, 0.12]) for y in ys) and any(np.allclose(y, [0.11, 0.11]) for y in ys)
    with pytest.raises(IndexError):
        plot_duty_vs_mi(mis, np.zeros((2, 5)), np.zeros((2, 6)))
