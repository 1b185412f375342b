"""Figures of the emergence study (chapter 10): the scan's heat maps, stance share against MI, the
error-budget gain's fixed point."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from medaextra.legs import LEGS
from medaextra.plots.style import LEG_COLOURS, column_width


def plot_heatmaps(tables: dict[str, pd.DataFrame], best: tuple | None = None) -> Figure:
    """One heat map per table (rows alpha, columns g / alpha, values in [0, 1] unless the title says
    otherwise), each cell labelled with its value; ``best`` (alpha, ratio) is outlined. Two maps per row,
    so the figure fits the book's column."""
    cols = min(2, len(tables))
    rows = -(-len(tables) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(column_width(cols, 4.2), 3.0 * rows), constrained_layout=True,
                             squeeze=False)
    for ax in axes.ravel()[len(tables):]:
        ax.set_visible(False)
    for ax, (title, t) in zip(axes.ravel(), tables.items()):
        values = t.to_numpy(float)
        top = 1.0 if np.nanmax(values) <= 1.0 else float(np.nanmax(values))
        im = ax.imshow(values, cmap="viridis", vmin=0.0, vmax=top, origin="lower", aspect="auto")
        for (i, j), v in np.ndenumerate(values):
            ax.text(j, i, "-" if not np.isfinite(v) else f"{v:.2f}", ha="center", va="center", fontsize=8,
                    color="white" if np.isfinite(v) and v < 0.6 * top else "black")
        ax.set_xticks(range(t.shape[1]), [f"{c:.2f}" for c in t.columns])
        ax.set_yticks(range(t.shape[0]), [f"{r:g}" for r in t.index])
        ax.set_xlabel("neighbour gain g / α")
        ax.set_ylabel("own-load gain α")
        ax.set_title(title, fontsize=9)
        if best is not None and best[0] in t.index:
            i, j = list(t.index).index(best[0]), [round(c, 3) for c in t.columns].index(round(best[1], 3))
            ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", linewidth=2))
        fig.colorbar(im, ax=ax, shrink=0.8)
    return fig


def plot_duty_vs_mi(mis: list[float], measured: np.ndarray, commanded: np.ndarray,
                    templates: dict[str, float] | None = None) -> Figure:
    """Stance share per leg against MI: measured (markers, one per leg) and commanded (line, mean over
    legs), with the duty factors of the canonical gaits as dashed lines."""
    fig, ax = plt.subplots(figsize=(5.5, 3.6), constrained_layout=True)
    measured, commanded = np.asarray(measured, float), np.asarray(commanded, float)
    for i, leg in enumerate(LEGS):
        ax.plot(np.asarray(mis) + (i - 2.5) * 0.0015, measured[:, i], "o", ms=4, color=LEG_COLOURS[leg], label=leg)
    ax.plot(mis, commanded.mean(axis=1), "k-", lw=1.5, label="commanded (mean)")
    for name, duty in (templates or {}).items():
        ax.axhline(duty, color="0.6", ls="--", lw=0.8)
        ax.text(mis[-1], duty, f" {name}", va="center", fontsize=7, color="0.4")
    ax.set_xlabel("MI")
    ax.set_ylabel("stance share (duty factor)")
    ax.legend(fontsize=7, ncol=4)
    return fig


def plot_budget(curves: dict[float, tuple[np.ndarray, np.ndarray]], budget: float,
                settled: dict[float, tuple[float, float]] | None = None) -> Figure:
    """Mean contact-prediction error against the fixed alpha, one line per MI, with the error budget;
    where a line crosses the budget is the error-budget gain's fixed point. ``settled`` marks, per MI,
    the (mean final alpha, mean error) the adaptive runs reached."""
    fig, ax = plt.subplots(figsize=(5.5, 3.6), constrained_layout=True)
    colours = plt.cm.plasma(np.linspace(0.1, 0.8, len(curves)))
    for c, (mi, (alphas, errors)) in zip(colours, sorted(curves.items())):
        ax.plot(alphas, errors, "o-", color=c, label=f"fixed α, MI {mi:g}")
        if settled and mi in settled:
            ax.plot(*settled[mi], "*", ms=12, color=c, markeredgecolor="k", label=f"error-budget gain, MI {mi:g}")
    ax.axhline(budget, color="k", ls="--", lw=1, label=f"budget {budget:g}")
    ax.set_xlabel("feedback strength α")
    ax.set_ylabel("mean error |G − c| per tick")
    ax.legend(fontsize=7)
    return fig
