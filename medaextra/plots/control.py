"""Figures of the control network: CPG outputs, RBF kernels and fits, the controller's structure
(thesis Figs 3.6, 4.4, 4.6, 4.7, 5.1, 5.2).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from medaextra.control.rbf import OUTPUTS
from medaextra.legs import LEGS
from medaextra.plots.style import FULL_WIDTH_IN, LEG_COLOURS, column_width

OUTPUT_UNITS = {"TC": "deg", "CTr": "deg", "FTi": "deg", "contact": "label"}


def plot_cpg_outputs(o: np.ndarray, window: tuple[int, int] | None = None, n_run: int | None = None) -> Figure:
    """Thesis Fig 4.4: the two CPG outputs over time (steps), optionally marking the 100-step run
    and one 40-step training window."""
    fig, ax = plt.subplots(figsize=(8.5, 3.0), constrained_layout=True)
    t = np.arange(len(o))
    ax.plot(t, o[:, 0], label="$o_1$", color="#1f77b4")
    ax.plot(t, o[:, 1], label="$o_2$", color="#ff7f0e")
    if n_run is not None:
        ax.axvline(n_run - 1, color="0.4", ls=":", lw=1)
        ax.text(n_run - 1, 1.02, f" end of the {n_run}-step run", fontsize=7, va="bottom")
    if window is not None:
        ax.axvspan(window[0], window[1] - 1, color="0.85", zorder=0, label=f"training window s = {window[0]}")
    ax.set_xlabel("CPG step (10 ms)")
    ax.set_ylabel("output")
    ax.set_ylim(-1.05, 1.15)
    ax.legend(fontsize=8, loc="lower right", ncol=3)
    return fig


def plot_phase_portraits(cycles: dict[float, np.ndarray], transient: np.ndarray | None = None) -> Figure:
    """Limit cycles in the (o1, o2) plane for several MI values; ``transient``: the run from (0, 0.2)."""
    fig, ax = plt.subplots(figsize=(4.6, 4.4), constrained_layout=True)
    cmap = plt.cm.viridis
    mis = sorted(cycles)
    for k, mi in enumerate(mis):
        o = cycles[mi]
        ax.plot(o[:, 0], o[:, 1], ".-", ms=2.5, lw=0.6, color=cmap(k / max(1, len(mis) - 1) * 0.9),
                label=f"MI {mi:g}")
    if transient is not None:
        ax.plot(transient[:, 0], transient[:, 1], "-", color="k", lw=0.8, alpha=0.6, label="from (0, 0.2)")
        ax.plot(*transient[0], "ko", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("$o_1$")
    ax.set_ylabel("$o_2$")
    ax.legend(fontsize=7, loc="center", frameon=False)
    return fig


def plot_period_vs_mi(mi: np.ndarray, period_steps: np.ndarray, oracle: list[tuple[float, float]],
                      dt_s: float = 0.01) -> Figure:
    """Period (steps) and frequency (Hz at ``dt_s`` per step) of the free CPG against MI, with the
    reference periods of the notes."""
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.0), constrained_layout=True)
    axes[0].plot(mi, period_steps, color="k", lw=1.2, label="computed")
    om, op = np.array(oracle).T
    axes[0].plot(om, op, "o", mfc="none", color="#d62728", label="reference (appendix §3.1)")
    axes[0].set_yscale("log")
    axes[0].set_ylabel("period [steps]")
    axes[1].plot(mi, 1.0 / (period_steps * dt_s), color="k", lw=1.2)
    axes[1].plot(om, 1.0 / (op * dt_s), "o", mfc="none", color="#d62728")
    axes[1].set_ylabel(f"frequency [Hz] at {dt_s * 1000:g} ms per step")
    for ax in axes:
        ax.set_xlabel("MI")
    axes[0].legend(fontsize=8)
    return fig


def plot_window_scan(total: np.ndarray, joints: np.ndarray, thesis_window: int, best: int) -> Figure:
    """Thesis Fig 4.7 as a computed choice: the summed final delta-rule error for every window start."""
    fig, ax = plt.subplots(figsize=(8.5, 3.0), constrained_layout=True)
    s = np.arange(len(total))
    ax.plot(s, total, "o-", ms=3, color="k", label="all outputs (3 legs x 4)")
    ax.plot(s, joints, "s-", ms=3, color="#2ca02c", label="joints only (3 legs x 3)")
    ax.axvline(thesis_window, color="#d62728", ls="--", lw=1)
    ax.text(thesis_window, ax.get_ylim()[1], f" s = {thesis_window} (thesis)", color="#d62728", fontsize=8, va="top")
    ax.plot(best, total[best], "*", ms=14, color="#ff7f0e", label=f"lowest total: s = {best}")
    ax.set_xlabel("window start s (CPG step)")
    ax.set_ylabel("sum of final max |error|")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    return fig


def plot_kernels_plane(centers: dict[str, np.ndarray], denominator: float, cycle: np.ndarray | None = None,
                       highlight: int = 10) -> Figure:
    """Thesis Figs 3.4/3.5: the Gaussian kernels laid over the CPG's input plane.

    Colour: the sum of all kernels; one kernel (index ``highlight``) is drawn as contour lines;
    dots: the centres; line: the limit cycle.
    """
    fig, axes = plt.subplots(1, len(centers), figsize=(column_width(len(centers), 4.3), 4.2), constrained_layout=True,
                             squeeze=False)
    g = np.linspace(-1.25, 1.25, 201)
    X, Y = np.meshgrid(g, g)
    for ax, (name, c) in zip(axes[0], centers.items()):
        d2 = (X[..., None] - c[:, 0]) ** 2 + (Y[..., None] - c[:, 1]) ** 2
        phi = np.exp(-d2 / denominator)
        im = ax.pcolormesh(X, Y, phi.sum(-1), shading="auto", cmap="Greys", vmin=0)
        ax.contour(X, Y, phi[..., highlight], levels=[0.25, 0.5, 0.75], colors="#d62728", linewidths=0.8)
        if cycle is not None:
            ax.plot(cycle[:, 0], cycle[:, 1], color="#1f77b4", lw=0.8)
        ax.plot(c[:, 0], c[:, 1], "o", ms=3.5, color="#ff7f0e", mec="k", mew=0.4)
        ax.plot(*c[0], "o", ms=7, mfc="none", mec="#2ca02c", mew=1.5)
        ax.set_aspect("equal")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("$o_1$")
        ax.set_ylabel("$o_2$")
        fig.colorbar(im, ax=ax, shrink=0.75, label="sum of kernel activations")
    return fig


def plot_network_outputs(o: np.ndarray, outputs: dict[str, np.ndarray], leg: str = "RF") -> Figure:
    """Thesis Fig 4.6: CPG outputs and the premotor network's outputs of one leg over time.

    ``outputs``: {label: array (steps, 6, 4)}, e.g. one per preset, driven by the same CPG run ``o``.
    """
    i = LEGS.index(leg)
    fig, axes = plt.subplots(5, 1, figsize=(8.5, 8.0), sharex=True, constrained_layout=True)
    t = np.arange(len(o))
    axes[0].plot(t, o[:, 0], label="$o_1$")
    axes[0].plot(t, o[:, 1], label="$o_2$")
    axes[0].set_ylabel("CPG")
    axes[0].legend(fontsize=7, ncol=2, loc="upper right")
    styles = ["-", "--", ":"]
    for k, (label, y) in enumerate(outputs.items()):
        for j in range(len(OUTPUTS)):
            v = np.degrees(y[:, i, j]) if j < 3 else y[:, i, j]
            axes[j + 1].plot(t, v, styles[k % 3], color=LEG_COLOURS[leg] if k == 0 else "0.3", label=label)
    for j, out in enumerate(OUTPUTS):
        axes[j + 1].set_ylabel(f"{out} [{OUTPUT_UNITS[out]}]")
    axes[1].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("CPG step (10 ms)")
    return fig


def plot_error_evolution(errors: np.ndarray, epochs: np.ndarray, legs: tuple[str, ...] = ("RF", "RM", "RH"),
                         tolerance: float = 0.01) -> Figure:
    """Thesis Fig 5.1: the delta rule's per-epoch largest absolute error per leg and output.

    ``errors``: shape (max_epochs, 6, 4), zero after each network stopped; ``epochs``: (6, 4).
    """
    fig, axes = plt.subplots(1, len(legs), figsize=(column_width(len(legs), 3.3), 3.0), sharey=True, constrained_layout=True)
    for ax, leg in zip(np.atleast_1d(axes), legs):
        i = LEGS.index(leg)
        for j, out in enumerate(OUTPUTS):
            n = int(epochs[i, j])
            ax.plot(np.arange(1, n + 1), errors[:n, i, j], lw=1, label=f"{out} ({n} ep)")
        ax.axhline(tolerance, color="0.5", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(leg)
        ax.set_xlabel("epoch")
        ax.legend(fontsize=6.5)
    np.atleast_1d(axes)[0].set_ylabel("max |error| in the epoch")
    return fig


def plot_fit(targets: np.ndarray, predictions: dict[str, np.ndarray], legs: tuple[str, ...] = ("RF", "RM", "RH")
             ) -> Figure:
    """Thesis Fig 5.2: target against prediction per leg and output over the training samples.

    ``targets``: (N, 6, 4); ``predictions``: {label: (N, 6, 4)}.
    """
    fig, axes = plt.subplots(len(OUTPUTS), len(legs), figsize=(column_width(len(legs), 3.2), 7.5), sharex=True,
                             constrained_layout=True)
    k = np.arange(targets.shape[0])
    marks = ["o", "x", "+"]
    for c, leg in enumerate(legs):
        i = LEGS.index(leg)
        for j, out in enumerate(OUTPUTS):
            ax = axes[j, c]
            conv = np.degrees if j < 3 else (lambda v: v)
            ax.plot(k, conv(targets[:, i, j]), color="0.6", lw=3, alpha=0.6, label="target")
            for m, (label, y) in enumerate(predictions.items()):
                ax.plot(k, conv(y[:, i, j]), marks[m % 3], ms=3.5, color=LEG_COLOURS[leg] if m == 0 else "0.2",
                        label=label)
            if c == 0:
                ax.set_ylabel(f"{out} [{OUTPUT_UNITS[out]}]")
            if j == 0:
                ax.set_title(leg)
        axes[-1, c].set_xlabel("training sample")
    axes[0, 0].legend(fontsize=7)
    return fig


def _diagram(boxes: dict[str, tuple[float, float, str, str]], arrows: list[tuple[str, str, str]],
             size=(FULL_WIDTH_IN, 4.2), title: str = "") -> Figure:
    """Boxes {key: (x, y, label, colour)} in a 0..10 x 0..5 canvas; arrows (from, to, label)."""
    fig, ax = plt.subplots(figsize=size, constrained_layout=True)
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 5)
    ax.axis("off")
    w, h = 1.7, 0.72
    for x, y, label, colour in boxes.values():
        ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.05", fc=colour, ec="0.2"))
        ax.text(x, y, label, ha="center", va="center", fontsize=8)
    for a, b, label in arrows:
        (x0, y0), (x1, y1) = boxes[a][:2], boxes[b][:2]
        dx, dy = x1 - x0, y1 - y0
        # start and end on the box borders
        s = min(abs((w / 2 + 0.06) / dx) if dx else np.inf, abs((h / 2 + 0.06) / dy) if dy else np.inf)
        p0 = (x0 + dx * s, y0 + dy * s)
        p1 = (x1 - dx * s, y1 - dy * s)
        ax.add_patch(FancyArrowPatch(p0, p1, arrowstyle="-|>", mutation_scale=12, lw=1.1, color="0.15",
                                     connectionstyle="arc3,rad=0.0"))
        if label:
            ax.text((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2 + 0.12, label, fontsize=7, ha="center", color="0.25",
                    bbox={"fc": "w", "ec": "none", "pad": 0.5})
    if title:
        ax.set_title(title, fontsize=9)
    return fig


def plot_control_structure() -> Figure:
    """Thesis Fig 3.2: the decentralized control structure (one module per leg, no inter-leg links)."""
    boxes = {
        "cpg": (1.5, 3.8, "SO(2) CPG\n(MI)", "#dbe9f6"),
        "rbf": (4.0, 3.8, "RBF premotor\nnetwork (40)", "#dbe9f6"),
        "robot": (6.6, 3.8, "leg joints\nTC, CTr, FTi", "#e8e8e8"),
        "floor": (9.0, 3.8, "body and floor\n(pybullet)", "#e8e8e8"),
        "fm": (4.0, 2.4, "forward model\nP1, P2", "#fde2c8"),
        "learn": (6.6, 2.4, "dual-rate\nlearner", "#fde2c8"),
        "fb": (1.5, 1.0, "force feedback\nS1, S2", "#fde2c8"),
        "force": (9.0, 1.0, "foot force\nsensor", "#e8e8e8"),
    }
    arrows = [("cpg", "rbf", "o1, o2"), ("rbf", "robot", "targets"), ("robot", "floor", ""),
              ("floor", "force", "F"), ("rbf", "fm", "FP"), ("fm", "learn", "G"), ("force", "learn", "c"),
              ("learn", "fb", "alpha"), ("force", "fb", "F_tilde"), ("fb", "cpg", "S")]
    fig = _diagram(boxes, arrows, title="one module per leg, six in parallel, no neural links between legs")
    return fig


def plot_leg_module() -> Figure:
    """Thesis Fig 3.6: one tick of a leg's module, in the order the original computed it."""
    boxes = {
        "raw": (0.9, 4.2, "raw force\n+ N(0, 0.1 N)", "#e8e8e8"),
        "avg": (2.9, 4.2, "moving average\n4 ticks: F_bar", "#fde2c8"),
        "norm": (4.9, 4.2, "normalise\nF_tilde", "#fde2c8"),
        "fb": (6.9, 4.2, "S1 = -a F cos a1\nS2 = -a F sin a2", "#fde2c8"),
        "cpg": (9.0, 4.2, "CPG step\ntanh(W o + b + S)", "#dbe9f6"),
        "rbf": (9.0, 2.6, "RBF: TC, CTr,\nFTi, FP", "#dbe9f6"),
        "p1": (6.9, 2.6, "P1 low-pass\nlambda 0.3", "#dbe9f6"),
        "p2": (4.9, 2.6, "P2 threshold\n-> G", "#dbe9f6"),
        "err": (2.9, 2.6, "e = |G - c|", "#fde2c8"),
        "c": (0.9, 2.6, "contact c =\nF_bar > 5 N", "#fde2c8"),
        "dr": (2.9, 0.9, "dual-rate learner:\nalpha for the next tick", "#fde2c8"),
    }
    arrows = [("raw", "avg", ""), ("avg", "norm", ""), ("norm", "fb", ""), ("fb", "cpg", ""), ("cpg", "rbf", ""),
              ("rbf", "p1", "FP"), ("p1", "p2", "lp"), ("p2", "err", "G"), ("avg", "c", ""), ("c", "err", "c"),
              ("err", "dr", "e (t > 3 s)")]
    return _diagram(boxes, arrows, size=(FULL_WIDTH_IN, 4.4))


def plot_dual_rate(t: np.ndarray, k_fast: np.ndarray, k_slow: np.ndarray, fixed_point: float) -> Figure:
    """Thesis Fig 3.7: the dual-rate learner's response to a constant error of 1 (fast, slow, sum)."""
    fig, ax = plt.subplots(figsize=(6.5, 2.8), constrained_layout=True)
    ax.plot(t, k_fast, label="fast k_f (A 0.57, B 0.006)")
    ax.plot(t, k_slow, label="slow k_s (A 0.998, B 0.0004)")
    ax.plot(t, k_fast + k_slow, color="k", label="alpha = k_f + k_s")
    ax.axhline(fixed_point, color="0.5", ls=":", lw=1)
    ax.text(t[-1], fixed_point, f"fixed point {fixed_point:.4f}", ha="right", va="bottom", fontsize=7)
    ax.set_xlabel("ticks with error e = 1")
    ax.set_ylabel("learner state")
    ax.legend(fontsize=7, loc="center right")
    return fig
