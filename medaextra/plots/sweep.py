"""Figures of the MI experiment on the held robot (thesis Figs 5.3-5.5).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from medaextra.legs import LEGS
from medaextra.plots.style import LEG_COLOURS, column_width


def _mi_colour(k: int, n: int):
    return plt.cm.plasma(0.05 + 0.8 * k / max(1, n - 1))


def _window(run, seconds: float) -> slice:
    dt = run.trace.dt
    start = run.settle_ticks
    return slice(start, min(len(run.trace.t), start + int(round(seconds / dt))))


def plot_sweep_3d(sweep, legs: tuple[str, ...] = ("RF", "RM", "RH"), seconds: float = 1.0) -> Figure:
    """Thesis Fig 5.3: foot paths in the body frame (mm) for every MI, with the target loop."""
    fig = plt.figure(figsize=(column_width(len(legs), 4.0) - 0.4, 3.6), constrained_layout=True)  # 3-D labels overhang
    n = len(sweep.runs)
    for c, leg in enumerate(legs):
        i = LEGS.index(leg)
        ax = fig.add_subplot(1, len(legs), c + 1, projection="3d")
        for k, run in enumerate(sweep.runs):
            w = _window(run, seconds)
            f = run.trace.feet[w, i] * 1e3
            ax.plot(f[:, 0], f[:, 1], f[:, 2], color=_mi_colour(k, n), lw=1, label=f"MI {run.mi:.2f}")
        tgt = sweep.runs[0].target_feet[_window(sweep.runs[0], seconds), i] * 1e3
        ax.plot(tgt[:, 0], tgt[:, 1], tgt[:, 2], color="0.5", lw=2.5, alpha=0.5, label="target loop")
        ax.set_title(leg, fontsize=9)
        ax.set_xlabel("x [mm]", fontsize=7)
        ax.set_ylabel("y [mm]", fontsize=7)
        ax.set_zlabel("z [mm]", fontsize=7)
        ax.tick_params(labelsize=6)
    fig.axes[0].legend(fontsize=6, loc="upper left")
    return fig


def plot_sweep_2d(sweep, legs: tuple[str, ...] = ("RF", "RM", "RH"), seconds: float = 1.0) -> Figure:
    """Thesis Fig 5.4: side (x-z) and top (x-y) projections of the foot paths for every MI."""
    fig, axes = plt.subplots(2, len(legs), figsize=(column_width(len(legs), 3.4), 5.6), constrained_layout=True)
    n = len(sweep.runs)
    for c, leg in enumerate(legs):
        i = LEGS.index(leg)
        for r, (a, b, name) in enumerate(((0, 2, "z"), (0, 1, "y"))):
            ax = axes[r, c]
            tgt = sweep.runs[0].target_feet[_window(sweep.runs[0], seconds), i] * 1e3
            ax.plot(tgt[:, a], tgt[:, b], color="0.5", lw=3, alpha=0.5, label="target loop")
            for k, run in enumerate(sweep.runs):
                f = run.trace.feet[_window(run, seconds), i] * 1e3
                ax.plot(f[:, a], f[:, b], color=_mi_colour(k, n), lw=1, label=f"MI {run.mi:.2f}")
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel("x forward [mm]")
            ax.set_ylabel(f"{name} [mm]")
            if r == 0:
                ax.set_title(leg)
    axes[0, 0].legend(fontsize=6)
    return fig


def plot_error_distributions(sweeps: dict, legs: tuple[str, ...] = ("RF", "RM", "RH")) -> Figure:
    """Thesis Fig 5.5: distributions of the tracking error per leg and MI, one box per preset."""
    fig, axes = plt.subplots(1, len(legs), figsize=(column_width(len(legs), 3.6), 3.4), sharey=True, constrained_layout=True)
    names = list(sweeps)
    width = 0.8 / len(names)
    hatches = ["", "//", ".."]
    for c, leg in enumerate(legs):
        i = LEGS.index(leg)
        ax = axes[c]
        for m, name in enumerate(names):
            runs = sweeps[name].runs
            data = [r.error_mm[r.settle_ticks:, i] for r in runs]
            pos = np.arange(len(runs)) + (m - (len(names) - 1) / 2) * width
            bp = ax.boxplot(data, positions=pos, widths=width * 0.9, patch_artist=True, showfliers=False)
            for patch in bp["boxes"]:
                patch.set_facecolor(LEG_COLOURS[leg] if m == 0 else "0.85")
                patch.set_hatch(hatches[m % 3])
            ax.plot([], [], "s", color=LEG_COLOURS[leg] if m == 0 else "0.85", label=name)
        ax.set_xticks(np.arange(len(runs)), [f"{r.mi:.2f}" for r in runs])
        ax.set_xlabel("MI")
        ax.set_title(leg)
    axes[0].set_ylabel("foot distance from the target loop [mm]")
    axes[0].legend(fontsize=7)
    return fig


def plot_sweep_errors(sweeps: dict, legs: tuple[str, ...] = ("RF", "RM", "RH")) -> Figure:
    """RMS tracking error (solid) and the commanded foot's error (dashed) against MI, mean over ``legs``."""
    idx = [LEGS.index(leg) for leg in legs]
    fig, ax = plt.subplots(figsize=(6.0, 3.4), constrained_layout=True)
    for k, (name, sw) in enumerate(sweeps.items()):
        mi = [r.mi for r in sw.runs]
        colour = plt.cm.tab10(k)
        ax.plot(mi, [r.rmse_mm[idx].mean() for r in sw.runs], "o-", color=colour, label=f"{name}: foot")
        ax.plot(mi, [r.command_rmse_mm[idx].mean() for r in sw.runs], "s--", color=colour,
                label=f"{name}: commanded")
    ax.set_yscale("log")
    ax.set_xlabel("MI")
    ax.set_ylabel(f"RMS error, mean of {' '.join(legs)} [mm]")
    ax.legend(fontsize=7)
    return fig
