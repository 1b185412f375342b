"""Figures of the book, one function per figure; each returns a :class:`matplotlib.figure.Figure`.

Functions only draw what they are given (no model code here). Units on axes are the ones a
reader expects: mm for insect and robot lengths, degrees for angles, kg for masses.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from medaextra.legs import LEGS, SEGMENTS
from medaextra.morphology import MassModel, RobotGeometry, compare_scene_to_insect

LEG_COLOURS: dict[str, str] = {
    "RF": "#1f77b4", "RM": "#2ca02c", "RH": "#d62728",
    "LF": "#6baed6", "LM": "#74c476", "LH": "#fb6a4a",
}
"""One colour per leg, used by every figure (left legs are lighter shades of their partners)."""


def plot_segment_lengths(geometry: RobotGeometry | None = None) -> Figure:
    """Robot leg links (scene) against ``scale`` x the insect's (Table 4.2), with the 5x spread."""
    geometry = geometry or RobotGeometry()
    cmp = compare_scene_to_insect(geometry)
    links = ("coxa", "femur", "tibia")
    fig, axes = plt.subplots(1, 3, figsize=(9, 3.2), sharey=True, constrained_layout=True)
    x = np.arange(len(links))
    for ax, seg in zip(axes, SEGMENTS):
        sub = cmp.loc[seg].loc[list(links)]
        ax.bar(x - 0.18, sub["length_m"] * 1e3, 0.36, yerr=sub["spread_m"] * 1e3, capsize=3,
               color="0.75", label=f"insect x {geometry.scale:g} (± {geometry.scale:g} sd)")
        ax.bar(x + 0.18, sub["scene_m"] * 1e3, 0.36, color=LEG_COLOURS[LEGS[SEGMENTS.index(seg)]],
               label="robot (thesis scene)")
        ax.set_xticks(x, links)
        ax.set_title(f"{seg} leg")
    axes[0].set_ylabel("length [mm]")
    axes[0].legend(fontsize=8, loc="upper left")
    return fig


def plot_robot_top_view(geometry: RobotGeometry | None = None) -> Figure:
    """Top view of the robot with every joint at 0 rad (legs straight out sideways)."""
    geometry = geometry or RobotGeometry()
    fig, ax = plt.subplots(figsize=(6.5, 5), constrained_layout=True)
    r = geometry.body_diameter_m / 2 * 1e3
    for seg in geometry.body:
        x0 = (seg.centre_x_m - seg.length_m / 2) * 1e3
        ax.add_patch(Rectangle((x0, -r), seg.length_m * 1e3, 2 * r, facecolor="0.85", edgecolor="0.3"))
        ax.text(seg.centre_x_m * 1e3, r + 6, seg.name.replace("_", " "), ha="center", fontsize=7, rotation=90,
                va="bottom")
    tc = geometry.tc_positions_m * 1e3
    feet = geometry.zero_pose_feet_m * 1e3
    for i, leg in enumerate(LEGS):
        ax.plot([tc[i, 0], feet[i, 0]], [tc[i, 1], feet[i, 1]], color=LEG_COLOURS[leg], lw=3,
                solid_capstyle="round")
        ax.plot(*feet[i, :2], "o", color=LEG_COLOURS[leg], ms=6)
        ax.annotate(leg, feet[i, :2], textcoords="offset points", xytext=(6, 0), va="center")
    ax.plot(tc[:, 0], tc[:, 1], "k.", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (forward) [mm]")
    ax.set_ylabel("y (left) [mm]")
    ax.grid(alpha=0.3)
    return fig


def plot_mass_models(models: list[MassModel]) -> Figure:
    """Where each mass model puts its mass: stacked shares of body, coxae, femora, tibiae, feet."""
    groups = ("body", "coxae", "femora", "tibiae", "feet")
    fig, ax = plt.subplots(figsize=(7, 0.9 + 0.7 * len(models)), constrained_layout=True)
    colours = ("0.6", "#8c6d31", "#bd9e39", "#e7ba52", "#843c39")
    for row, model in enumerate(models):
        leg = 2.0 * model.leg_kg.sum(axis=0)  # coxa, femur, tibia, foot over six legs
        parts = np.array([sum(model.body_kg), *leg]) / model.total_kg
        left = 0.0
        for share, name, colour in zip(parts, groups, colours):
            ax.barh(row, share, left=left, color=colour, label=name if row == 0 else None)
            if share > 0.06:
                ax.text(left + share / 2, row, f"{share:.0%}", ha="center", va="center", fontsize=8,
                        color="white")
            left += share
        ax.text(1.01, row, f"{model.total_kg:.3g} kg", va="center", fontsize=9)
    ax.set_yticks(range(len(models)), [m.name for m in models])
    ax.set_xlim(0, 1.12)
    ax.set_xlabel("share of total mass")
    ax.legend(ncol=5, fontsize=8, loc="lower center", bbox_to_anchor=(0.45, 1.0), frameon=False)
    return fig


# ----------------------------------------------------------------------------------------------
# Kiel traces (Fig 4.1) and foot loops (Fig 4.2)
# ----------------------------------------------------------------------------------------------

TRACE_COLUMNS: tuple[str, ...] = ("RH", "RM", "RF")  # hind, mid, fore: the order the swings happen in


def _source_note(fig: Figure, source: str) -> None:
    fig.text(0.995, 0.005, f"data: {source}", ha="right", va="bottom", fontsize=7, color="0.35")


def plot_raw_traces(traces) -> Figure:
    """Fig 4.1: the six raw trackers in image coordinates (px; image rows grow downward)."""
    fig, axes = plt.subplots(2, 3, figsize=(10, 5.2), constrained_layout=True)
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
    fig, axes = plt.subplots(3, 2, figsize=(10, 6.5), sharex=True, constrained_layout=True)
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
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(9, 4.6), sharex=True, constrained_layout=True,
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


def _axes3d_equal(ax, xyz: np.ndarray) -> None:
    span = np.maximum(np.ptp(xyz, axis=0), 1e-9)
    ax.set_box_aspect(span)


def plot_foot_loops_3d(loops: dict, legs: tuple[str, ...] = TRACE_COLUMNS, unit: str = "mm",
                       equal: bool = True, title: str = "", stance_share: dict | None = None) -> Figure:
    """Fig 4.2: closed 3-D foot loops, stance samples filled, swing open; true proportions if ``equal``.

    ``stance_share`` overrides the per-leg stance fraction printed in the titles (default: the
    loop's own duty factor, the share of its samples in stance).
    """
    fig = plt.figure(figsize=(10, 3.6), constrained_layout=True)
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
    fig, axes = plt.subplots(2, len(legs), figsize=(10, 4.2), sharex=True, constrained_layout=True)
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
