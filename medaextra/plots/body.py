"""Figures of the insect, the robot and its joint trajectories (the book's chapters 0 and 3).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from medaextra.body.masses import MassModel
from medaextra.body.robot import (
    JOINTS,
    MAX_JOINT_TORQUE_NM,
    MAX_JOINT_VELOCITY_RAD_S,
    RobotGeometry,
    compare_scene_to_insect,
)
from medaextra.legs import LEGS, SEGMENTS
from medaextra.plots.style import FULL_WIDTH_IN, LEG_COLOURS, _stance_spans, column_width


def plot_segment_lengths(geometry: RobotGeometry | None = None) -> Figure:
    """Robot leg links (scene) against ``scale`` x the insect's (Table 4.2), with the 5x spread."""
    geometry = geometry or RobotGeometry()
    cmp = compare_scene_to_insect(geometry)
    links = ("coxa", "femur", "tibia")
    fig, axes = plt.subplots(1, 3, figsize=(FULL_WIDTH_IN, 3.2), sharey=True, constrained_layout=True)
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
    r = geometry.body_radius_m * 1e3
    for seg in geometry.body_cylinders:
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




def plot_joint_trajectories(trajectories: list, legs: tuple[str, ...] = ("RF", "RM", "RH")) -> Figure:
    """Thesis Fig 4.3: TC, CTr, FTi angles over one cycle per leg, stance shaded, one line per preset.

    ``trajectories`` are :class:`medaextra.body.trajectories.JointTrajectory`; the first one's stance is
    shaded, every preset's stance is drawn as a bar under the angle panels.
    """
    styles = ["-", "--", ":"]
    fig, axes = plt.subplots(4, len(legs), figsize=(column_width(len(legs), 3.2), 7.2), sharex=True, constrained_layout=True,
                             gridspec_kw={"height_ratios": [3, 3, 3, 1]})
    for c, leg in enumerate(legs):
        i = LEGS.index(leg)
        for r in range(3):
            ax = axes[r, c]
            for k, tr in enumerate(trajectories):
                if k == 0:
                    _stance_spans(ax, tr.phase, tr.stance[:, i], LEG_COLOURS[leg])
                ph = np.r_[tr.phase, 1.0]
                ang = np.degrees(np.r_[tr.angles[:, i, r], tr.angles[0, i, r]])
                ax.plot(ph, ang, styles[k % 3], color=LEG_COLOURS[leg] if k == 0 else "0.3",
                        label=f"{tr.preset} ({tr.period_s[i]:.2f} s cycle)")
            if c == 0:
                ax.set_ylabel(f"{JOINTS[r]} [deg]")
            if r == 0:
                ax.set_title(f"{leg}")
        bar = axes[3, c]
        n_tr = len(trajectories)
        for k, tr in enumerate(trajectories):
            edges = np.r_[tr.phase, 1.0]
            spans = [(edges[s], edges[s + 1] - edges[s]) for s in np.flatnonzero(tr.stance[:, i])]
            bar.broken_barh(spans, (n_tr - 1 - k + 0.15, 0.7), color=LEG_COLOURS[leg] if k == 0 else "0.3")
        bar.set_ylim(0, n_tr)
        bar.set_yticks(np.arange(n_tr) + 0.5, [tr.preset for tr in reversed(trajectories)], fontsize=7)
        bar.set_xlabel("cycle phase" + ("; bars: stance" if c == 0 else ""))
        bar.set_xlim(0, 1)
    axes[0, 0].legend(fontsize=7, loc="best")
    names = " / ".join(f"{tr.preset}" for tr in trajectories)
    fig.suptitle(f"Joint trajectories ({names}); data: {trajectories[0].source}", fontsize=9)
    return fig


def plot_robot_pictures(images: list[np.ndarray], titles: list[str]) -> Figure:
    """Rendered pictures side by side (Fig 3.1 counterpart, Fig 5.9 snapshots)."""
    n = len(images)
    h, w = images[0].shape[:2]
    each = column_width(n, 3.6) / n
    fig, axes = plt.subplots(1, n, figsize=(each * n, each * h / w + 0.4), constrained_layout=True, squeeze=False)
    for ax, img, title in zip(axes[0], images, titles):
        ax.imshow(img)
        ax.set_title(title, fontsize=9)
        ax.axis("off")
    return fig


def plot_replay(replays: list, legs: tuple[str, ...] = ("RF", "RM", "RH")) -> Figure:
    """Commanded and achieved foot loops (side view, body frame) of open-loop replays on the held robot."""
    fig, axes = plt.subplots(1, len(legs), figsize=(column_width(len(legs), 3.4), 3.2), constrained_layout=True, squeeze=False)
    for c, leg in enumerate(legs):
        i = LEGS.index(leg)
        ax = axes[0, c]
        tgt = replays[0].target_feet[:, i] * 1e3
        ax.plot(tgt[:, 0], tgt[:, 2], color="k", lw=2.5, alpha=0.35, label="commanded")
        for k, rp in enumerate(replays):
            f = rp.trace.feet[:, i] * 1e3
            ax.plot(f[:, 0], f[:, 2], lw=1, color=plt.cm.viridis(k / max(1, len(replays) - 1) * 0.85),
                    label=f"{rp.period_s:.2f} s cycle: RMSE {rp.rmse_mm[i]:.1f} mm")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(leg)
        ax.set_xlabel("x forward [mm]")
        if c == 0:
            ax.set_ylabel("z up [mm]")
        ax.legend(fontsize=6.5, loc="upper left")
    return fig


def plot_torque_margin(standings: list) -> Figure:
    """Static joint torque per leg and joint while standing, per mass model, against the 30 N m limit."""
    fig, axes = plt.subplots(1, len(standings), figsize=(column_width(len(standings), 4.2), 3.0), constrained_layout=True,
                             squeeze=False)
    x = np.arange(6)
    for ax, st in zip(axes[0], standings):
        for j in range(3):
            ax.bar(x + (j - 1) * 0.27, st.torque_nm[:, j], 0.27, label=JOINTS[j],
                   color=plt.cm.Greys(0.35 + 0.25 * j))
        ax.set_xticks(x, LEGS)
        ax.set_title(f"{st.masses} masses: max {st.max_torque_nm:.3g} N m "
                     f"({st.max_torque_nm / MAX_JOINT_TORQUE_NM:.1%} of {MAX_JOINT_TORQUE_NM:g})",
                     fontsize=9)
        ax.set_ylabel("|torque| [N m]")
    axes[0, 0].legend(fontsize=7)
    return fig


def plot_servo_step(responses: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]], rate_per_s: float = 50.0,
                    max_velocity: float = MAX_JOINT_VELOCITY_RAD_S) -> Figure:
    """Joint step responses (step size, t, q, qd) against the ideal P servo: ``dq/dt = rate * error``
    clipped to ``max_velocity``."""
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.0), constrained_layout=True)
    for k, (step, t, q, qd) in enumerate(responses):
        colour = plt.cm.viridis(0.15 + 0.6 * k / max(1, len(responses) - 1))
        tt = np.linspace(0, t[-1], 400)
        ideal = np.empty_like(tt)
        x, dtt = 0.0, tt[1] - tt[0]
        for i in range(len(tt)):  # Euler integration of the ideal clipped P servo (reference curve only)
            ideal[i] = x
            x += dtt * np.clip(rate_per_s * (step - x), -max_velocity, max_velocity)
        axes[0].plot(np.r_[0, t] * 1e3, np.r_[0, q] / step, "o-", ms=3, color=colour, label=f"simulated, step {step:g} rad")
        axes[0].plot(tt * 1e3, ideal / step, "--", color=colour, lw=1, label="ideal P servo")
        axes[1].plot(np.r_[0, t] * 1e3, np.r_[0, qd], "o-", ms=3, color=colour, label=f"step {step:g} rad")
    axes[1].axhline(max_velocity, color="0.5", ls=":", lw=1)
    axes[1].text(2, max_velocity * 0.93, "velocity limit", fontsize=7, va="top")
    axes[0].set_ylabel("angle / step")
    axes[1].set_ylabel("velocity [rad/s]")
    for ax in axes:
        ax.set_xlabel("time [ms]")
        ax.legend(fontsize=7)
    return fig


def plot_thesis_recording(rec, legs: tuple[str, ...] = ("RF", "RM", "RH"), seconds: float = 7.0) -> Figure:
    """The reconstructed recording (thesis §4.3 / §2.2-2.5): foot x and height with the
    kinematic "force" label, and the detected period."""
    fig, axes = plt.subplots(len(legs), 1, figsize=(8.5, 1.9 * len(legs)), sharex=True, constrained_layout=True)
    m = rec.t <= seconds
    for ax, leg in zip(np.atleast_1d(axes), legs):
        i = ("RF", "RM", "RH").index(leg)
        x = rec.reached[m, i, 0] - rec.reached[m, i, 0].min()
        z = rec.reached[m, i, 2] - rec.reached[m, i, 2].min()
        ax.fill_between(rec.t[m], 0, 0.16, where=rec.force[m, i], color=LEG_COLOURS[leg], alpha=0.15, lw=0,
                        label='"force" label = 1')
        ax.plot(rec.t[m], x, color=LEG_COLOURS[leg], label="foot x - min")
        ax.plot(rec.t[m], z, color="0.25", ls="--", label="foot z - min")
        per = rec.period_rows[i] * (rec.t[1] - rec.t[0])
        ax.axvline(per, color="k", lw=0.8)
        ax.text(per, 0.155, f" period {rec.period_rows[i]} rows", fontsize=7, va="top")
        ax.set_ylabel(f"{leg} [m]")
        ax.set_ylim(-0.005, 0.165)
    np.atleast_1d(axes)[0].legend(fontsize=7, ncol=3, loc="upper right")
    np.atleast_1d(axes)[-1].set_xlabel("time [s] (10 ms rows)")
    return fig
