"""Shared plotting style: one colour per leg and small helpers used by every topic module.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

LEG_COLOURS: dict[str, str] = {
    "RF": "#1f77b4", "RM": "#2ca02c", "RH": "#d62728",
    "LF": "#6baed6", "LM": "#74c476", "LH": "#fb6a4a",
}
"""One colour per leg, used by every figure (left legs are lighter shades of their partners)."""

FULL_WIDTH_IN: float = 8.5
"""Width of a figure that fills the book's content column, in (at the figures' 100 dpi). Shown in the
676-px column of a 1280-px window it keeps 0.77 of its drawn size, so that its 10-pt labels stay legible;
a figure drawn wider is shrunk further (tests/test_book_browser.py checks every page)."""


def column_width(n: int, per_panel: float) -> float:
    """Width of a figure of ``n`` panels side by side, each ``per_panel`` in wide, but never wider than the
    content column (:data:`FULL_WIDTH_IN`), in."""
    return min(n * per_panel, FULL_WIDTH_IN)


def _source_note(fig: Figure, source: str) -> None:
    fig.text(0.995, 0.005, f"data: {source}", ha="right", va="bottom", fontsize=7, color="0.35")


def _axes3d_equal(ax, xyz: np.ndarray) -> None:
    span = np.maximum(np.ptp(xyz, axis=0), 1e-9)
    ax.set_box_aspect(span)


def _stance_spans(ax, phase: np.ndarray, stance: np.ndarray, colour: str, alpha: float = 0.12) -> None:
    n = len(phase)
    edges = np.r_[phase, 1.0]
    k = 0
    while k < n:
        if stance[k]:
            j = k
            while j + 1 < n and stance[j + 1]:
                j += 1
            ax.axvspan(edges[k], edges[j + 1], color=colour, alpha=alpha, lw=0)
            k = j + 1
        else:
            k += 1
