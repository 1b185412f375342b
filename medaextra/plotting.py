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
