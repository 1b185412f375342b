"""Footfalls from foot forces: debounced contact, lift-offs and duty factors.

The robot's own footfalls are measured from the normal force on each foot (:func:`footfalls`): a
threshold on the force, then :func:`debounce` removes swings and stances too short to be steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medaextra.body.masses import CONTACT_THRESHOLD_FRACTION
from medaextra.validation import check_in_range


def debounce(contact: np.ndarray, min_on: int = 2, min_off: int = 2) -> np.ndarray:
    """Remove off-gaps shorter than ``min_off`` ticks and on-runs shorter than ``min_on`` ticks.

    The runs are removed shortest first, measured against their own limit (a run of length ``n``
    counts as ``n / min_off`` or ``n / min_on``), and a removed run merges with its neighbours. So a
    toe scuff in the middle of a swing is removed before the two halves of the swing around it
    could be taken for unloadings, and a brief unloading inside a stance before the stance pieces
    around it could be taken for touches. Runs at the very start or end are kept (they are cut off
    by the recording, not short).

    Parameters
    ----------
    contact : array, shape (m, 6), bool or 0/1

    Returns
    -------
    array, shape (m, 6), bool
    """
    c = np.asarray(contact).astype(bool).copy()
    if min_on <= 1 and min_off <= 1:  # every run is at least one tick long: nothing to remove
        return c
    for i in range(c.shape[1]):
        c[:, i] = _debounce_column(c[:, i], min_on, min_off)
    return c


def _debounce_column(col: np.ndarray, min_on: int, min_off: int) -> np.ndarray:
    import heapq

    edges = np.flatnonzero(np.diff(np.r_[~col[0], col, ~col[-1]].astype(int)))
    starts, ends = [int(a) for a in edges[:-1]], [int(b) for b in edges[1:]]
    n = len(starts)
    if n < 3:
        return col
    value = [bool(col[a]) for a in starts]
    length = [b - a for a, b in zip(starts, ends)]
    prev, nxt = list(range(-1, n - 1)), list(range(1, n + 1))
    alive = [True] * n

    def score(k):
        return length[k] / (min_on if value[k] else min_off)

    heap = [(score(k), starts[k], k) for k in range(1, n - 1)]
    heapq.heapify(heap)
    while heap:
        sc, start, k = heapq.heappop(heap)
        if sc >= 1.0:
            break
        if not alive[k] or start != starts[k] or sc != score(k) or prev[k] < 0 or nxt[k] >= n:
            continue  # a stale entry, or a run that now touches an end of the recording
        a, b = prev[k], nxt[k]  # both carry the other value: flipping k merges a, k and b into a
        length[a] += length[k] + length[b]
        alive[k] = alive[b] = False
        nxt[a] = nxt[b]
        if nxt[b] < n:
            prev[nxt[b]] = a
        if prev[a] >= 0 and nxt[a] < n:
            heapq.heappush(heap, (score(a), starts[a], a))
    out = np.empty_like(col)
    k = 0
    while k < n:
        out[starts[k]:starts[k] + length[k]] = value[k]
        k = nxt[k]
    return out


@dataclass(frozen=True, kw_only=True)
class FootfallParams:
    """How a foot's measured normal force becomes footfalls (touch-downs and lift-offs).

    Attributes
    ----------
    threshold_fraction : float
        A foot is loaded when its normal force exceeds this fraction of the robot's weight (the
        original's 5 N on its 18.02 kg scene).
    min_swing_s : float
        A swing is the foot unloaded for at least this long; shorter unloadings inside a stance are
        bridged. The selforg chapter shows the gap in the distribution it rests on: unloadings inside
        stance last up to about 90 ms, swings at MI 0.05 about 200 ms.
    min_stance_s : float
        A stance is the foot loaded for at least this long; shorter touches (a toe scuffing in swing)
        are ignored.
    """

    threshold_fraction: float = CONTACT_THRESHOLD_FRACTION
    min_swing_s: float = 0.10  # half the commanded swing at MI 0.05 (0.3 x 0.68 s)
    min_stance_s: float = 0.04  # shorter touches are scuffs (a tenth of the commanded stance)

    def __post_init__(self) -> None:
        check_in_range("FootfallParams", "threshold_fraction", self.threshold_fraction, 1e-6, 1.0)
        check_in_range("FootfallParams", "min_swing_s", self.min_swing_s, 0.0, 10.0)
        check_in_range("FootfallParams", "min_stance_s", self.min_stance_s, 0.0, 10.0)


def footfalls(force: np.ndarray, dt: float, weight_n: float, params: FootfallParams | None = None) -> np.ndarray:
    """Measured stance per tick and leg from the feet's normal forces.

    Parameters
    ----------
    force : array, shape (m, 6), N
        The floor's normal force on each foot, per tick.
    dt : float
        Tick length, s.
    weight_n : float
        The robot's weight, N (the threshold is a fraction of it).

    Returns
    -------
    array, shape (m, 6), bool: loaded above the threshold, with unloadings shorter than
    ``min_swing_s`` bridged and touches shorter than ``min_stance_s`` removed (:func:`debounce`).
    """
    p = params or FootfallParams()
    loaded = np.asarray(force, float) > p.threshold_fraction * weight_n
    return debounce(loaded, min_on=max(1, int(round(p.min_stance_s / dt))),
                    min_off=max(1, int(round(p.min_swing_s / dt))))


def unloading_runs(force: np.ndarray, commanded: np.ndarray, threshold_n: float) -> tuple[np.ndarray, np.ndarray]:
    """Durations (ticks) of every run of ticks with a foot's force at or below ``threshold_n``, split by
    whether the run starts in commanded stance or in commanded swing; ``force`` and ``commanded``
    shape (m, 6)."""
    stance_runs, swing_runs = [], []
    for i in range(force.shape[1]):
        off = np.asarray(force[:, i]) <= threshold_n
        edges = np.flatnonzero(np.diff(np.r_[0, off.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            if a == 0 or b == len(off):
                continue  # cut off by the recording
            (stance_runs if commanded[a, i] else swing_runs).append(b - a)
    return np.array(stance_runs, int), np.array(swing_runs, int)


def liftoffs(contact: np.ndarray, t: np.ndarray) -> list[np.ndarray]:
    """Lift-off times (falling edges) per leg; ``contact`` shape (m, 6) (debounce it first)."""
    c = np.asarray(contact).astype(int)
    edges = np.diff(c, axis=0) < 0
    return [np.asarray(t)[1:][edges[:, i]] for i in range(c.shape[1])]


def touchdowns(contact: np.ndarray, t: np.ndarray) -> list[np.ndarray]:
    """Touch-down times (rising edges) per leg; ``contact`` shape (m, 6)."""
    return liftoffs(~np.asarray(contact, bool), t)


CLEAN_SWING_S: float = 0.08  # a swing is the foot off the ground for at least 80 ms
"""Shortest unloading that counts as a swing when footfalls are judged clean (:func:`swings_per_cycle`)."""


def swings_per_cycle(measured: np.ndarray, commanded: np.ndarray, t: np.ndarray, after_s: float = 0.0) -> list[np.ndarray]:
    """How many measured swings fall into each of a leg's commanded cycles.

    A leg's cycles are cut at the middles of its commanded stances (far from either event, so a measured
    lift-off a little early or late stays in its own cycle); only commanded stances that start at or after
    ``after_s`` count. A clean step is exactly one measured swing per cycle.

    Parameters
    ----------
    measured, commanded : array, shape (m, 6), bool
        Measured footfalls (:func:`footfalls`) and commanded stance per tick.
    t : array, shape (m,)
        Tick times, s.

    Returns
    -------
    list of 6 int arrays, one count per full commanded cycle of that leg.
    """
    lift = liftoffs(measured, t)
    c_down, c_lift = touchdowns(commanded, t), liftoffs(commanded, t)
    out = []
    for i in range(np.asarray(commanded).shape[1]):
        down = c_down[i][c_down[i] >= after_s]
        end = np.searchsorted(c_lift[i], down)  # the first commanded lift-off after each touch-down
        ok = end < len(c_lift[i])
        mids = 0.5 * (down[ok] + c_lift[i][end[ok]])
        out.append(np.histogram(lift[i], bins=mids)[0] if len(mids) >= 2 else np.zeros(0, int))
    return out


def clean_share(counts: list[np.ndarray]) -> np.ndarray:
    """Per leg, the share of its cycles with exactly one swing (:func:`swings_per_cycle`), shape (6,);
    NaN for a leg without a full cycle."""
    return np.array([np.mean(c == 1) if len(c) else np.nan for c in counts])


def duty_factor(contact: np.ndarray) -> np.ndarray:
    """Fraction of ticks in contact per leg, shape (6,), from contacts of shape (ticks, 6); NaN for
    every leg when there are no ticks (e.g. a run that fell before the window it is asked about)."""
    c = np.asarray(contact, float)
    if c.shape[0] == 0:
        return np.full(c.shape[1:], np.nan)
    return c.mean(axis=0)


def synthetic_contact(phases_cycles, period_s: float, duty: float, seconds: float, dt: float = 0.01,
                      jitter_s: float = 0.0, rng: np.random.Generator | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A contact sequence with known answers: leg i lifts off at ``phases_cycles[i]`` of every cycle,
    stays in swing for ``1 - duty`` of it; optional Gaussian timing jitter (for tests and the chapter)."""
    rng = rng or np.random.default_rng(0)
    t = np.arange(int(round(seconds / dt))) * dt
    c = np.ones((len(t), len(phases_cycles)), bool)
    n_cycles = int(seconds / period_s) + 2
    for i, ph in enumerate(phases_cycles):
        for k in range(-1, n_cycles):
            lo = (k + ph) * period_s + (rng.normal(0, jitter_s) if jitter_s else 0.0)
            c[(t >= lo) & (t < lo + (1 - duty) * period_s), i] = False
    return c, t


TRIPODS: tuple[tuple[int, int, int], ...] = ((0, 2, 4), (1, 3, 5))
"""The two tripods (LEGS indices): {RF, RH, LM} and {RM, LF, LH}; the middle leg (LM, RM) is last."""


def swing_intervals(contact: np.ndarray, t: np.ndarray) -> list[np.ndarray]:
    """Per leg, its complete swings as rows ``(lift-off, touch-down)``, s (shape (k, 2)), from contacts (m, 6)."""
    c = np.asarray(contact, bool)
    t = np.asarray(t, float)
    out = []
    for i in range(c.shape[1]):
        edges = np.diff(c[:, i].astype(int))
        lifts, downs = t[1:][edges < 0], t[1:][edges > 0]
        rows = [(lo, downs[downs > lo][0]) for lo in lifts if np.any(downs > lo)]
        out.append(np.array(rows, float).reshape(-1, 2))
    return out


def tripod_coordination(contact: np.ndarray, t: np.ndarray, after_s: float = 0.0) -> np.ndarray:
    """Tripod coordination strength per tripod step (Wosnitza et al. 2013, as usually summarised):
    for each swing of a tripod's middle leg after ``after_s``, the swings of the tripod's other two legs
    whose midpoints lie nearest to it (within half that leg's step), ``t1`` = latest touch-down -
    earliest lift-off of the three, ``t2`` = the time all three swing together, TCS = ``t2 / t1``
    in [0, 1] (1: the three swing exactly together). A step where another leg has no such swing has TCS 0.

    Returns
    -------
    array, shape (steps,)
    """
    swings = swing_intervals(contact, t)
    out = []
    for tripod in TRIPODS:
        middle = swings[tripod[2]]
        for lo, hi in middle[middle[:, 0] >= after_s]:
            centre, rows = 0.5 * (lo + hi), [(lo, hi)]
            for leg in tripod[:2]:
                s = swings[leg]
                if not len(s):
                    break
                mid = s.mean(axis=1)
                k = int(np.argmin(np.abs(mid - centre)))
                step = np.median(np.diff(s[:, 0])) if len(s) > 1 else np.inf
                if abs(mid[k] - centre) > 0.5 * step:
                    break
                rows.append(tuple(s[k]))
            if len(rows) < 3:
                out.append(0.0)
                continue
            r = np.array(rows)
            t1 = r[:, 1].max() - r[:, 0].min()
            t2 = max(0.0, r[:, 1].min() - r[:, 0].max())
            out.append(t2 / t1 if t1 > 0 else 0.0)
    return np.array(out)
