"""Figures of closed-loop walks (:func:`medaextra.experiments.walk.walk` traces): CPG signals, alpha, gait
diagrams, paths (thesis Figs 5.6-5.8), and the tables beside them (:func:`metrics_table`,
:func:`alpha_table`, :func:`contact_table`)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from medaextra.data import reference
from medaextra.experiments.walk import summary
from medaextra.legs import LEGS
from medaextra.plots.style import FULL_WIDTH_IN, LEG_COLOURS, column_width


def plot_cpg_signals(records: dict, leg: str = "RF", window: tuple[float, float] = (20.0, 22.0)) -> Figure:
    """Thesis Fig 5.6: one leg's CPG outputs in a time window, one row per record (open/closed loop)."""
    i = LEGS.index(leg)
    fig, axes = plt.subplots(len(records), 1, figsize=(8.5, 1.6 * len(records) + 0.4), sharex=True,
                             constrained_layout=True, squeeze=False)
    for ax, (name, r) in zip(axes[:, 0], records.items()):
        m = (r.t >= window[0]) & (r.t <= window[1])
        ax.plot(r.t[m], r["cpg"][m, i, 0], label="$o_1$")
        ax.plot(r.t[m], r["cpg"][m, i, 1], label="$o_2$")
        ax.fill_between(r.t[m], -1, 1, where=r["contact"][m, i] > 0, color="0.85", lw=0,
                        label="measured contact")
        ax.set_ylabel(name, fontsize=8)
        ax.set_ylim(-1.05, 1.05)
    axes[0, 0].legend(fontsize=7, ncol=3, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    return fig


ORIGINAL_ALPHA_SERIES: dict[str, np.ndarray] = {"t": np.array(reference.ORIGINAL_ALPHA_TIMES_S),
                                                 **{leg: np.array(v) for leg, v in reference.ORIGINAL_ALPHA.items()}}
"""The original's α per leg at its report times (``"t"``, s), as :func:`plot_alpha` draws them (appendix §5)."""


def plot_alpha(records: dict, original: dict[str, list[float]] | None = None) -> Figure:
    """Thesis Fig 5.7: alpha per leg over time, right legs (left panel) and left legs (right panel); with
    ``original`` (e.g. :data:`ORIGINAL_ALPHA_SERIES`) the original's values as circles."""
    fig, axes = plt.subplots(1, 2, figsize=(FULL_WIDTH_IN, 3.2), sharey=True, constrained_layout=True)
    styles = ["-", "--", ":"]
    for k, (name, r) in enumerate(records.items()):
        for i, leg in enumerate(LEGS):
            ax = axes[0 if i < 3 else 1]
            ax.plot(r.t, r["alpha"][:, i], styles[k % 3], color=LEG_COLOURS[leg], lw=1,
                    label=f"{leg} {name}" if len(records) > 1 else leg)
    if original:
        for i, leg in enumerate(LEGS):
            ax = axes[0 if i < 3 else 1]
            ax.plot(original["t"], original[leg], "o", color=LEG_COLOURS[leg], mfc="none", ms=5)
        axes[0].plot([], [], "o", mfc="none", color="0.3", label="original (appendix §5)")
    for ax, side in zip(axes, ("right legs", "left legs")):
        ax.set_title(side, fontsize=9)
        ax.set_xlabel("time [s]")
        ax.legend(fontsize=6.5, ncol=2)
    axes[0].set_ylabel("feedback strength alpha")
    return fig


def plot_gait(records: dict, windows: list[tuple[float, float]], commanded_from: str | None = None) -> Figure:
    """Thesis Fig 5.8: gait diagrams of the controller's measured contact (``F_bar`` above 5 N), one row
    per record, and a last row with the commanded
    stance (the network's FP output above 0.5) of the record named ``commanded_from`` (default: the
    last record), one column per zoomed time window."""
    names = list(records)
    source = names[-1] if commanded_from is None else commanded_from
    if source not in records:
        raise ValueError(f"plot_gait: commanded_from = {source!r} is not one of the records {names}")
    rows = names + [f"commanded stance ({source})"]
    fig, axes = plt.subplots(len(rows), len(windows), figsize=(column_width(len(windows), 3.3), 1.5 * len(rows) + 0.4),
                             sharey=True, constrained_layout=True, squeeze=False)
    first = records[source]
    for c, (t0, t1) in enumerate(windows):
        for r_i, name in enumerate(rows):
            ax = axes[r_i, c]
            rec = records[name] if name in records else first
            m = (rec.t >= t0) & (rec.t <= t1)
            data = rec["contact"][m] if name in records else (rec["fp"][m] > 0.5).astype(float)
            for i, leg in enumerate(LEGS):
                on = data[:, i] > 0
                edges = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
                spans = [(rec.t[m][a], rec.t[m][min(b, m.sum() - 1)] - rec.t[m][a] + 0.01) for a, b in
                         zip(edges[::2], edges[1::2])]
                ax.broken_barh(spans, (5 - i + 0.15, 0.7), color=LEG_COLOURS[leg])
            ax.set_xlim(t0, t1)
            ax.set_yticks(np.arange(6) + 0.5, LEGS[::-1], fontsize=7)
            if c == 0:
                ax.set_ylabel(name, fontsize=8)
            if r_i == len(rows) - 1:
                ax.set_xlabel("time [s]")
    return fig


def plot_paths(records: dict) -> Figure:
    """Body paths on the floor (top view) of several walks, start at the origin."""
    fig, ax = plt.subplots(figsize=(5.5, 4.5), constrained_layout=True)
    for k, (name, r) in enumerate(records.items()):
        p = r.base_pos[:, :2] - r.start.base_pos[:2]
        ax.plot(p[:, 0], p[:, 1], lw=1.2, color=plt.cm.tab10(k), label=name)
        ax.plot(*p[-1], "o", color=plt.cm.tab10(k), ms=4)
    ax.plot(0, 0, "k+", ms=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m] (start heading)")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7)
    return fig


METRICS_SHOWN: dict[str, str] = {
    "distance_m": "distance [m]", "forward_speed_m_s": "forward [m/s]", "speed_bl_s": "speed [BL/s]",
    "heading_change_deg": "turn [deg]", "body_height_m": "height [m]", "max_roll_deg": "max roll [deg]",
    "max_pitch_deg": "max pitch [deg]", "fell": "fell", "on_floor_fraction": "on floor",
}
"""The walk metrics (:meth:`medaextra.sim.trace.Trace.metrics`) that :func:`metrics_table` shows, and
their headers: short enough that the table fits the page column."""


def _label(key) -> str:
    return ", ".join(key) if isinstance(key, tuple) else str(key)


def metrics_table(runs: dict) -> pd.DataFrame:
    """One row per walk of ``runs`` (label or tuple of label parts -> trace): the metrics of
    :data:`METRICS_SHOWN` under their short headers."""
    return pd.DataFrame({_label(key): {METRICS_SHOWN[k]: r.metrics()[k] for k in METRICS_SHOWN}
                         for key, r in runs.items()}).T


def alpha_table(trace, times_s=reference.ORIGINAL_ALPHA_TIMES_S, original=reference.ORIGINAL_ALPHA) -> pd.DataFrame:
    """α of each leg (rows, LEGS order) at the original's report ``times_s`` (the walk's last tick for a time
    past its end), beside the original's values (``original``: leg -> values at ``times_s``)."""
    rows = {}
    for i, leg in enumerate(LEGS):
        row = {}
        for t, orig in zip(times_s, original[leg]):
            k = min(len(trace.t) - 1, int(round(min(t, trace.t[-1]) / 0.01)) - 1)
            row[f"{t:g} s here"] = trace["alpha"][k, i]
            row[f"{t:g} s original"] = orig
        rows[leg] = row
    return pd.DataFrame(rows).T


def contact_table(runs: dict, original=reference.ORIGINAL_CONTACT_FRACTION) -> pd.DataFrame:
    """Each leg's share of ticks in measured contact, one row per walk of ``runs`` (label or tuple -> trace,
    :func:`medaextra.experiments.walk.summary`) and per run of the original (``original``: label -> shares)."""
    rows = {_label(key): {f"{leg} contact": v for leg, v in zip(LEGS, summary(r)["contact_fraction"])}
            for key, r in runs.items()}
    for label, fr in original.items():
        rows[f"original, {label}"] = {f"{leg} contact": v for leg, v in zip(LEGS, fr)}
    return pd.DataFrame(rows).T
