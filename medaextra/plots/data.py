"""Figures of the Kiel foot traces and the foot loops (thesis Figs 4.1, 4.2).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from medaextra.plots.style import FULL_WIDTH_IN, LEG_COLOURS, _axes3d_equal, _source_note

TRACE_COLUMNS: tuple[str, ...] = ("RH", "RM", "RF")  # hind, mid, fore: the order the swings happen in


def plot_raw_traces(traces) -> Figure:
    """Fig 4.1: the six raw trackers in image coordinates (px; image rows grow downward)."""
    fig, axes = plt.subplots(2, 3, figsize=(FULL_WIDTH_IN, 5.2), constrained_layout=True)
    for row, view in enumerate(("lateral", "dorsal")):
        for col, leg in enumerate(TRACE_COLUMNS):
            ax = axes[row, col]
            t = traces[(leg, view)]
            sc = ax.scatter(t.x, t.y, c=np.arange(t.n_frames), s=3, cmap="viridis")
            ax.invert_yaxis()
            ax.set_title(f"{t.path.name}: {leg} {view} ({'x-z' if view == 'lateral' else 'x-y'})", fontsize=9)
            ax.set_xlabel("image column [px]")
            if col == 0:
                ax.set_ylabel("image row [px]")
    fig.colorbar(sc, ax=axes, label="video frame", shrink=0.8)
    _source_note(fig, traces.source)
    return fig


def plot_cleaning(traces, cleaned) -> Figure:
    """The cleaning steps per tracker: x and image row over frames, idle segments and jumps marked."""
    fig, axes = plt.subplots(3, 2, figsize=(FULL_WIDTH_IN, 6.5), sharex=True, constrained_layout=True)
    for r, leg in enumerate(TRACE_COLUMNS):
        for c, view in enumerate(("lateral", "dorsal")):
            ax = axes[r, c]
            raw, cl = traces[(leg, view)], cleaned[(leg, view)]
            f = np.arange(raw.n_frames)
            ax.plot(f, raw.x - raw.x[0], color="0.6", lw=1, label="x (raw)")
            ax.plot(f, raw.y[0] - raw.y, color="0.8", lw=1, label="up / out (raw)")
            ax.plot(cl.frames, cl.x - cl.x[0], color=LEG_COLOURS[leg], lw=1.4, label="x (cleaned)")
            ax.plot(cl.frames, cl.v, color=LEG_COLOURS[leg], lw=1.4, ls="--", label="up / out (cleaned)")
            ax.axvspan(0, cl.frames[0], color="0.9", zorder=0)
            ax.axvspan(cl.frames[-1], raw.n_frames, color="0.9", zorder=0)
            for j in cl.jump_frames:
                ax.axvline(j, color="k", lw=0.8)
            ax.set_title(f"{raw.path.name} ({leg} {view}): idle {cl.idle_before} + {cl.idle_after} frames, "
                         f"{len(cl.jump_frames)} jumps", fontsize=8)
            if c == 0:
                ax.set_ylabel("px from first frame")
    axes[0, 0].legend(fontsize=7, ncol=2)
    for ax in axes[-1]:
        ax.set_xlabel("video frame")
    _source_note(fig, traces.source)
    return fig


def plot_swing_timing(recording) -> Figure:
    """Swing intervals per leg on one time axis (the metachronal sequence) and the foot heights."""
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(FULL_WIDTH_IN, 4.6), sharex=True, constrained_layout=True,
                                   gridspec_kw={"height_ratios": [1, 2]})
    for i, leg in enumerate(TRACE_COLUMNS):
        st, tr = recording.steps[leg], recording.tracks[leg]
        ax0.barh(i, st.swing_s, left=st.t_lift_off, color=LEG_COLOURS[leg], height=0.6)
        ax0.text(st.t_touch_down + 0.1, i, f"{st.swing_s:.2f} s", va="center", fontsize=8)
        ax1.plot(tr.t, tr.xyz[:, 2], color=LEG_COLOURS[leg], label=f"{leg} height")
        ax1.axvspan(st.t_lift_off, st.t_touch_down, color=LEG_COLOURS[leg], alpha=0.12)
    ax0.set_yticks(range(3), TRACE_COLUMNS)
    ax0.set_ylabel("swing")
    ax1.set_ylabel("foot height z [mm]")
    ax1.set_xlabel("time [s] (video frame / 50 fps)")
    ax1.legend(fontsize=8)
    _source_note(fig, recording.source)
    return fig


def plot_foot_loops_3d(loops: dict, legs: tuple[str, ...] = TRACE_COLUMNS, unit: str = "mm",
                       equal: bool = True, title: str = "", stance_share: dict | None = None) -> Figure:
    """Fig 4.2: closed 3-D foot loops, stance samples filled, swing open; true proportions if ``equal``.

    ``stance_share`` overrides the per-leg stance fraction printed in the titles (default: the
    loop's own duty factor, the share of its samples in stance).
    """
    fig = plt.figure(figsize=(FULL_WIDTH_IN - 0.4, 3.4), constrained_layout=True)  # 3-D labels overhang
    for i, leg in enumerate(legs):
        ax = fig.add_subplot(1, len(legs), i + 1, projection="3d")
        loop = loops[leg]
        p = np.vstack([loop.xyz, loop.xyz[:1]])
        ax.plot(*p.T, color=LEG_COLOURS[leg], lw=1.2)
        ax.scatter(*loop.xyz[loop.stance].T, color=LEG_COLOURS[leg], s=10)
        ax.scatter(*loop.xyz[~loop.stance].T, facecolor="none", edgecolor=LEG_COLOURS[leg], s=10)
        if equal:
            _axes3d_equal(ax, loop.xyz)
        share = loop.duty_factor if stance_share is None else stance_share[leg]
        ax.set_title(f"{leg}: stance {share:.2f} of the cycle", fontsize=9)
        ax.set_xlabel(f"x [{unit}]", fontsize=8)
        ax.set_ylabel(f"y [{unit}]", fontsize=8)
        ax.set_zlabel(f"z [{unit}]", fontsize=8)
        ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    _source_note(fig, next(iter(loops.values())).source)
    return fig


def plot_loop_timing(loops: dict, legs: tuple[str, ...] = TRACE_COLUMNS) -> Figure:
    """Foot x and z over one cycle (phase 0 = touch-down), stance shaded."""
    fig, axes = plt.subplots(2, len(legs), figsize=(FULL_WIDTH_IN, 4.2), sharex=True, constrained_layout=True)
    for i, leg in enumerate(legs):
        loop = loops[leg]
        phase = loop.t / loop.period_s
        for r, (k, name) in enumerate(((0, "x"), (2, "z"))):
            ax = axes[r, i]
            ax.plot(phase, loop.xyz[:, k], "o-", ms=3, color=LEG_COLOURS[leg])
            ax.axvspan(0, loop.duty_factor, color="0.9", zorder=0)
            if i == 0:
                ax.set_ylabel(f"{name} [mm]")
        axes[0, i].set_title(f"{leg}: period {loop.period_s:.2f} s, stance shaded", fontsize=9)
        axes[1, i].set_xlabel("phase (0 = touch-down)")
    _source_note(fig, next(iter(loops.values())).source)
    return fig


def plot_duty_comparison(metric: dict[str, float], thesis: dict[str, float], insect: dict[str, float],
                         source: str, legs: tuple[str, ...] = TRACE_COLUMNS) -> Figure:
    """Stance fraction per leg: the insect's, the metric loop's, and what the thesis pipeline produced."""
    fig, ax = plt.subplots(figsize=(6.5, 3), constrained_layout=True)
    x = np.arange(len(legs))
    for k, (values, label, colour) in enumerate(((insect, "insect (source paper)", "0.3"),
                                                 (metric, "metric loop (this book)", "#2ca02c"),
                                                 (thesis, "thesis pipeline", "#d62728"))):
        ax.bar(x + (k - 1) * 0.26, [values[l] for l in legs], 0.26, label=label, color=colour)
    ax.set_xticks(x, legs)
    ax.set_ylim(0, 1)
    ax.set_ylabel("stance fraction (duty factor)")
    ax.legend(fontsize=8, loc="upper right")
    _source_note(fig, source)
    return fig
