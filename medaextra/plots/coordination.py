"""Figures of the coordination study (chapter 12): the body's phase response to load pulses, the
winner's gait classes and stance share across MI."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from medaextra.legs import LEGS
from medaextra.plots.style import LEG_COLOURS, column_width

RECEIVERS: tuple[str, ...] = ("LM", "LF", "LH", "RM")
"""The legs a pulse on LM is read on: itself, the leg in front, the leg behind, its partner."""


def plot_phase_response(responses: dict, receivers: tuple[str, ...] = RECEIVERS) -> Figure:
    """One panel per mechanism: each receiving leg's phase change one step after a load pulse
    (:class:`medaextra.experiments.coordination.PhaseResponse`), against the pulsed leg's phase at the
    pulse; the pulsed leg's swing is shaded."""
    n = len(responses)
    fig, axes = plt.subplots(1, n, figsize=(column_width(n, 2.9), 2.9), constrained_layout=True, squeeze=False,
                             sharey=False)
    for ax, (name, r) in zip(axes[0], responses.items()):
        order = np.argsort(r.pulse_phases)
        for leg in receivers:
            i = LEGS.index(leg)
            ax.plot(r.pulse_phases[order], r.shift[order, i], "o-", ms=3, lw=1, color=LEG_COLOURS[leg],
                    label=f"{leg}{' (pulsed)' if leg == r.leg else ''}")
        if r.duty is not None:
            ax.axvspan(r.duty, 1.0, color="0.9", zorder=0)
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel(f"{r.leg}'s phase at the pulse [cycles]")
        ax.set_xlim(0, 1)
    axes[0, 0].set_ylabel("phase change [cycles]")
    axes[0, 0].legend(fontsize=7)
    return fig


def plot_transitions(mis, shares: dict[str, np.ndarray], duty: np.ndarray) -> Figure:
    """Left: the share of seeds locked in each gait class (and unclassified) against MI; right: the
    measured stance share (mean over the legs) against MI."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(column_width(2, 3.6), 3.0), constrained_layout=True)
    bottom = np.zeros(len(mis))
    x = np.arange(len(mis))
    for name, values in shares.items():
        left.bar(x, values, bottom=bottom, label=name)
        bottom = bottom + np.asarray(values, float)
    left.set_xticks(x, [f"{m:g}" for m in mis])
    left.set_xlabel("MI")
    left.set_ylabel("share of seeds")
    left.set_ylim(0, 1)
    left.legend(fontsize=7)
    right.plot(mis, duty, "ko-")
    right.set_xlabel("MI")
    right.set_ylabel("measured stance share")
    return fig
