"""Figures of the self-organization study (:class:`medaextra.experiments.results.SelforgResult` cells):
relative phases, convergence, unloading gaps."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from medaextra.legs import LEGS
from medaextra.plots.style import column_width


def plot_relative_phases(results: dict, legs: tuple[str, ...] = ("LF", "RH"), events: str = "commanded") -> Figure:
    """Relative lift-off phase (cycles, against LH) per reference cycle, one line per seed; one column
    per condition (``results``: {name: SelforgResult}), one row per leg; ``events``: ``"commanded"``
    or ``"measured"`` (the footfalls)."""
    _check(events)
    fig, axes = plt.subplots(len(legs), len(results), figsize=(column_width(len(results), 3.3), 2.3 * len(legs) + 0.3),
                             sharex=True, sharey=True, constrained_layout=True, squeeze=False)
    for c, (name, res) in enumerate(results.items()):
        for r, leg in enumerate(legs):
            ax = axes[r, c]
            i = LEGS.index(leg)
            for k, s in enumerate(res.seeds):
                ph = np.asarray([[np.nan if v is None else v for v in row] for row in s.view(events).phases], float)
                if len(ph):
                    ax.plot(np.arange(len(ph)), ph[:, i], ".", ms=2.5, color=plt.cm.tab10(k % 10))
            ax.set_ylim(0, 1)
            if r == 0:
                ax.set_title(name, fontsize=9)
            if c == 0:
                ax.set_ylabel(f"{leg} phase vs LH")
            if r == len(legs) - 1:
                ax.set_xlabel("cycle after feedback onset")
    return fig


def _check(events: str) -> None:
    if events not in ("commanded", "measured"):
        raise ValueError(f"events = {events!r} is invalid: must be 'commanded' or 'measured'")


def plot_convergence(results: dict, events: str = "commanded") -> Figure:
    """Convergence cycle of the locked seeds per condition (a strip plot; unlocked seeds at the top);
    ``events`` as in :func:`plot_relative_phases`."""
    _check(events)
    fig, ax = plt.subplots(figsize=(6.5, 2.8), constrained_layout=True)
    names = list(results)
    top = 1
    for s_list in results.values():
        top = max([top] + [s.view(events).convergence_cycles or 0 for s in s_list.seeds])
    for k, name in enumerate(names):
        vals = [s.view(events).convergence_cycles for s in results[name].seeds]
        locked = [v for v in vals if v is not None]
        ax.plot(np.full(len(locked), k) + np.linspace(-0.15, 0.15, max(len(locked), 1))[:len(locked)], locked, "o",
                color="k", ms=4)
        n_un = sum(v is None for v in vals)
        if n_un:
            ax.plot([k], [top * 1.15 + 1], "x", color="#d62728", ms=7)
            ax.text(k + 0.08, top * 1.15 + 1, f"{n_un} not locked", fontsize=7, va="center", color="#d62728")
    ax.set_xticks(range(len(names)), names, fontsize=8)
    ax.set_ylabel("convergence [cycles after onset]")
    return fig


def plot_unloading_gaps(stance_runs: np.ndarray, swing_runs: np.ndarray, dt_s: float, min_swing_s: float) -> Figure:
    """How long a foot is unloaded: runs that start in commanded stance (brief unloadings) against runs
    that start in commanded swing, with the shortest swing the footfall definition accepts."""
    fig, ax = plt.subplots(figsize=(6.5, 2.8), constrained_layout=True)
    top = max([1] + list(stance_runs) + list(swing_runs))
    bins = np.arange(0.5, top + 1.5) * dt_s * 1e3
    ax.hist(np.asarray(stance_runs) * dt_s * 1e3, bins=bins, color="#1f77b4", alpha=0.7, label="starts in commanded stance")
    ax.hist(np.asarray(swing_runs) * dt_s * 1e3, bins=bins, color="#ff7f0e", alpha=0.7, label="starts in commanded swing")
    ax.axvline(min_swing_s * 1e3, color="k", ls="--", lw=1, label=f"shortest swing counted ({min_swing_s * 1e3:.0f} ms)")
    ax.set_yscale("log")
    ax.set_xlabel("foot unloaded for [ms]")
    ax.set_ylabel("runs")
    ax.legend(fontsize=7)
    return fig
