"""Gait metrics from foot-contact sequences: events, event phases, locking, convergence, gait class.

Event phases. Lift-offs are the falling edges of the debounced contact signal
(:mod:`medaextra.analysis.footfalls`). For every cycle ``k`` of the reference leg (default LH, the
thesis's L3) from its lift-off ``t_k`` to the next one, the phase of leg ``i`` is
``(first lift-off of i in [t_k, t_k+1) - t_k) / T_k`` in [0, 1) (NaN when leg ``i`` did not lift off
in that cycle).

Locking (:class:`LockCriterion`, the criterion chapter 9 states): over the last 10 cycles, every leg's
circular standard deviation of its phase is below 0.15 rad and the reference period's coefficient of
variation is below 5 %. Identical uncoupled oscillators pass this too, so emergence is judged across
seeds (:mod:`medaextra.experiments.study`).

A new gait metric is one function here and one field of the typed result
(:class:`medaextra.experiments.results.SeedResult`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from medaextra.analysis.footfalls import debounce, duty_factor, liftoffs
from medaextra.cache import json_ready
from medaextra.legs import MIRROR_INDEX
from medaextra.validation import check_in_range, check_int, check_positive

TEMPLATES: dict[str, tuple[float, ...]] = {
    # lift-off phase of RF RM RH LF LM LH relative to LH (cycles)
    "tripod": (0.5, 0.0, 0.5, 0.0, 0.5, 0.0),  # {RF, RH, LM} against {RM, LF, LH}
    "tetrapod": (0.0, 2 / 3, 1 / 3, 2 / 3, 1 / 3, 0.0),  # back-to-front thirds, right side 1/3 later
    "tetrapod-mirror": (1 / 3, 0.0, 2 / 3, 2 / 3, 1 / 3, 0.0),  # right side 2/3 later
    "wave": (5 / 6, 4 / 6, 3 / 6, 2 / 6, 1 / 6, 0.0),  # LH, LM, LF, RH, RM, RF a sixth apart
}
"""Template phase vectors. Mirror solutions count as one class (:func:`class_name`)."""


CLASS_DISTANCE_MAX: float = 0.15  # chapter 9: unclassified beyond 0.15 cycle from every template


def class_name(template: str) -> str:
    """The gait class of a template (a mirror solution belongs to its original's class)."""
    return template.replace("-mirror", "")


def event_phases(lift: list[np.ndarray], reference: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Phases of every leg's lift-off in each reference cycle.

    First pass: the first lift-off of leg ``i`` in ``[t_k, t_k+1)``. A leg lifting off
    in step with the reference, or half a cycle away, sits at a window edge, and one tick of timing noise
    would move its lift-off into the neighbouring cycle (a NaN here, a double there). The second pass
    therefore takes, from the lift-offs within half a cycle of the window, the one closest in phase
    (circularly) to the leg's mean phase of the first pass.

    Returns
    -------
    phases : array, shape (K, 6), cycles in [0, 1) (NaN: no lift-off of that leg near the cycle)
    periods : array, shape (K,), s
    starts : array, shape (K,), s (the reference lift-offs)
    """
    ref = np.asarray(lift[reference], float)
    lifts = [np.sort(np.asarray(lo, float)) for lo in lift]
    k = max(len(ref) - 1, 0)
    t0, t1 = ref[:-1], ref[1:]  # (k,) each reference cycle's window
    first = np.full((k, len(lifts)), np.nan)
    for i, lo in enumerate(lifts):  # the first lift-off in [t0, t1): a searchsorted per leg, not a loop per cycle
        if k and len(lo):
            j = np.minimum(np.searchsorted(lo, t0, side="left"), len(lo) - 1)
            inside = (lo[j] >= t0) & (lo[j] < t1)
            first[inside, i] = (lo[j[inside]] - t0[inside]) / (t1[inside] - t0[inside])
    if k == 0:
        return first, np.diff(ref), ref[:-1]
    mean = np.full(first.shape[1], np.nan)  # a leg that never lifts off keeps NaN
    have = np.isfinite(first).any(axis=0)
    mean[have] = np.angle(np.nanmean(np.exp(2j * np.pi * first[:, have]), axis=0)) / (2 * np.pi)
    phases = np.full_like(first, np.nan)
    period = t1 - t0
    rows = np.arange(k)
    for i, lo in enumerate(lifts):
        if not len(lo) or not np.isfinite(mean[i]):
            continue
        # the candidates within half a cycle of each window: lo[a:b] (lo is sorted), padded to the most
        a = np.searchsorted(lo, t0 - period / 2, side="left")
        b = np.searchsorted(lo, t1 + period / 2, side="left")
        width = int((b - a).max())
        if width <= 0:
            continue
        idx = a[:, None] + np.arange(width)[None, :]
        ph = np.mod((lo[np.minimum(idx, len(lo) - 1)] - t0[:, None]) / period[:, None], 1.0)
        d = np.where(idx < b[:, None], np.abs(np.mod(ph - mean[i] + 0.5, 1.0) - 0.5), np.inf)
        best = np.argmin(d, axis=1)  # the first of equal distances, as in order of time
        near = d[rows, best] < 0.5
        phases[near, i] = ph[rows, best][near]
    phases[:, reference] = 0.0
    return phases, np.diff(ref), ref[:-1]


def circular_std(phases: np.ndarray, axis: int = 0) -> np.ndarray:
    """Circular standard deviation (rad) of phases in cycles; NaN entries make the result inf."""
    return _resultant_std(np.mean(np.exp(2j * np.pi * np.asarray(phases, float)), axis=axis))


def _resultant_std(mean: np.ndarray) -> np.ndarray:
    """The circular standard deviation (rad) of a mean resultant vector ``mean`` (complex); inf for NaN."""
    r = np.minimum(np.abs(mean), 1.0)  # rounding can push |mean| a hair above 1
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.sqrt(-2.0 * np.log(r))
    return np.where(np.isfinite(out), out, np.inf)


def circular_mean(phases: np.ndarray, axis: int = 0) -> np.ndarray:
    """Circular mean of phases in cycles, in [0, 1)."""
    with warnings.catch_warnings():  # an all-NaN column (a leg without events) is NaN, silently
        warnings.simplefilter("ignore", RuntimeWarning)
        z = np.nanmean(np.exp(2j * np.pi * np.asarray(phases, float)), axis=axis)
    return np.mod(np.angle(z) / (2 * np.pi), 1.0)


def phase_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest circular distance (cycles, 0..0.5) between two phase vectors."""
    d = np.mod(np.asarray(a, float) - np.asarray(b, float), 1.0)
    return float(np.max(np.minimum(d, 1.0 - d)))


def mirror_phases(phases: np.ndarray, reference: int = 5) -> np.ndarray:
    """The left-right mirror of a phase vector, re-referenced to the same leg."""
    m = np.asarray(phases, float)[MIRROR_INDEX]
    return np.mod(m - m[reference], 1.0)


def classify(phases: np.ndarray) -> tuple[str, float, str]:
    """Nearest template: (class, distance in cycles, template name); ``unclassified`` beyond 0.15."""
    best = min(TEMPLATES, key=lambda name: phase_distance(phases, TEMPLATES[name]))
    d = phase_distance(phases, TEMPLATES[best])
    return (class_name(best) if d <= CLASS_DISTANCE_MAX else "unclassified"), d, best


def wave_direction(phases: np.ndarray) -> str:
    """``back-to-front`` when, on both sides, the mid leg lifts off after the hind leg and the fore leg
    after the mid leg (each within half a cycle); ``front-to-back`` for the reverse; else ``mixed``."""
    p = np.asarray(phases, float)
    lags = []
    for hind, mid, fore in ((2, 1, 0), (5, 4, 3)):
        for a, b in ((hind, mid), (mid, fore)):
            lags.append(np.mod(p[b] - p[a], 1.0))
    lags = np.array(lags)
    if np.all((lags > 0.02) & (lags < 0.5)):
        return "back-to-front"
    if np.all(lags > 0.5):
        return "front-to-back"
    return "mixed"


@dataclass(frozen=True)
class GaitAnalysis:
    """Gait metrics of one run (see the module docstring).

    Attributes
    ----------
    duty : (6,) duty factors
    phases : (K, 6) event phases per reference cycle
    periods, starts : (K,) s
    window_std : (K - window + 1, 6) circular std (rad) over each window of cycles
    window_cv : (K - window + 1,) period CV over each window
    locked_windows : (K - window + 1,) bool
    locked : bool (the last window passes)
    convergence_cycle : int or None (first cycle from which every later window passes)
    convergence_s : float or None (from ``onset_s``)
    mean_phases : (6,) circular mean over the last window
    gait_class, template : str; class_distance : float (cycles)
    direction : str
    steps_per_cycle : (6,) lift-offs per reference cycle (1 in a regular gait; 2: the leg steps twice)
    """
    duty: np.ndarray
    phases: np.ndarray
    periods: np.ndarray
    starts: np.ndarray
    window_std: np.ndarray
    window_cv: np.ndarray
    locked_windows: np.ndarray
    locked: bool
    convergence_cycle: int | None
    convergence_s: float | None
    mean_phases: np.ndarray
    gait_class: str
    template: str
    class_distance: float
    direction: str
    steps_per_cycle: np.ndarray

    def summary(self) -> dict:
        """The per-run numbers :mod:`medaextra.experiments.selforg` reports (JSON-ready; None where undefined)."""
        return json_ready({
            "locked": self.locked, "gait_class": self.gait_class, "template": self.template,
            "class_distance": self.class_distance, "convergence_cycles": self.convergence_cycle,
            "convergence_s": self.convergence_s, "mean_phases": self.mean_phases,
            "max_window_std_rad": self.window_std[-1].max() if len(self.window_std) else None,
            "period_cv": self.window_cv[-1] if len(self.window_cv) else None,
            "duty": self.duty, "direction": self.direction, "steps_per_cycle": self.steps_per_cycle,
            "cycles": len(self.periods)})


@dataclass(frozen=True, kw_only=True)
class LockCriterion:
    """When a run's gait counts as locked (chapter 9's criterion).

    Attributes
    ----------
    window : int
        Cycles of the reference leg looked at together (10).
    std_max_rad : float
        Every leg's circular standard deviation of its event phase within the window stays below this, rad.
    cv_max : float
        The reference period's coefficient of variation within the window stays below this.
    """

    window: int = 10  # chapter 9: ten reference cycles
    std_max_rad: float = 0.15  # chapter 9: about 2.4 % of a cycle
    cv_max: float = 0.05  # chapter 9: the cycle's duration varies by less than 5 %

    def __post_init__(self) -> None:
        check_int("LockCriterion", "window", self.window, 2, 10_000)
        # a circular std above 2 pi and a period CV above 1 accept any phases: no criterion
        check_in_range("LockCriterion", "std_max_rad", self.std_max_rad, 0.0, 2 * np.pi, low_open=True)
        check_in_range("LockCriterion", "cv_max", self.cv_max, 0.0, 1.0, low_open=True)


PATTERN_TOLERANCE_CYCLES: float = 0.10  # chapter 9: two phase vectors within 0.1 cycle are one pattern
"""Largest phase difference (cycles, over the legs) at which two phase vectors count as the same pattern
(:func:`~medaextra.analysis.clusters.largest_cluster`, :func:`recovery`)."""


def lock_windows(phases: np.ndarray, periods: np.ndarray, lock: LockCriterion | None = None,
                 keep: np.ndarray | None = None):
    """The lock test over every ``window``-cycle window of event phases (K, 6) and periods (K,).

    Returns ``window_std`` (K - window + 1, 6) rad, ``window_cv`` (K - window + 1,) and ``ok``
    (K - window + 1,) bool: every leg in ``keep`` (default all) below ``std_max_rad`` and the CV below
    ``cv_max`` (:class:`LockCriterion`, default chapter 9's).
    """
    lock = lock or LockCriterion()
    window, std_max, cv_max = lock.window, lock.std_max_rad, lock.cv_max
    phases, periods = np.asarray(phases, float), np.asarray(periods, float)
    n_win = max(len(phases) - window + 1, 0)
    if n_win:  # every window at once: the sums run over the window's rows in order, as circular_std's mean
        z = np.exp(2j * np.pi * phases)  # does, so that each window's value is bit for bit circular_std's
        total = z[:n_win].copy()
        for j in range(1, window):
            total += z[j:j + n_win]
        wstd = _resultant_std(total / window)
        view = np.lib.stride_tricks.sliding_window_view(periods, window)
        wcv = view.std(axis=1) / view.mean(axis=1)
    else:
        wstd, wcv = np.zeros((0, phases.shape[1])), np.zeros(0)
    kept = wstd if keep is None else wstd[:, keep]
    ok = np.all(kept < std_max, axis=1) & (wcv < cv_max) if n_win else np.zeros(0, bool)
    return wstd, wcv, ok


def _final_run_start(ok: np.ndarray) -> int | None:
    """First window from which every later window passes (None if the last one fails)."""
    if not len(ok) or not ok[-1]:
        return None
    bad = np.flatnonzero(~ok)
    return int(bad[-1] + 1) if len(bad) else 0


def analyse(contact: np.ndarray, t: np.ndarray, onset_s: float = 0.0, reference: int = 5,
            lock: LockCriterion | None = None, min_on: int = 2, min_off: int = 2) -> GaitAnalysis:
    """All gait metrics of a contact sequence (shape (m, 6), ticks at times ``t``), locking judged by
    ``lock`` (default :class:`LockCriterion`).

    Only cycles starting at or after ``onset_s`` (the feedback onset) count for locking and convergence.
    """
    lock = lock or LockCriterion()
    window = lock.window
    c = debounce(contact, min_on, min_off)
    lift = liftoffs(c, t)
    phases, periods, starts = event_phases(lift, reference)
    keep = starts >= onset_s
    phases, periods, starts = phases[keep], periods[keep], starts[keep]
    wstd, wcv, ok = lock_windows(phases, periods, lock)
    locked = bool(len(ok) and ok[-1])
    conv = _final_run_start(ok)
    conv_s = float(starts[conv] - onset_s) if conv is not None else None
    last = phases[-window:] if len(phases) else np.full((1, c.shape[1]), np.nan)
    mean = circular_mean(last, axis=0) if np.isfinite(last).any() else np.full(c.shape[1], np.nan)
    if np.all(np.isfinite(mean)):
        cls, dist, tmpl = classify(mean)
        direction = wave_direction(mean)
    else:
        cls, dist, tmpl, direction = "unclassified", np.inf, "", "mixed"
    if len(starts):
        t0, t1 = starts[0], starts[-1] + periods[-1]
        steps = np.array([((lo >= t0) & (lo < t1)).sum() for lo in lift], float) / len(starts)
    else:
        steps = np.full(c.shape[1], np.nan)
    return GaitAnalysis(duty=duty_factor(c), phases=phases, periods=periods, starts=starts, window_std=wstd,
                        window_cv=wcv, locked_windows=ok, locked=locked, convergence_cycle=conv,
                        convergence_s=conv_s, mean_phases=mean, gait_class=cls, template=tmpl,
                        class_distance=dist, direction=direction, steps_per_cycle=steps)


def analyse_footfalls(steps: np.ndarray, t: np.ndarray, onset_s: float = 0.0) -> GaitAnalysis:
    """:func:`analyse` of measured footfalls (:func:`medaextra.analysis.footfalls.footfalls`, shape
    (m, 6)): they are debounced already, so every tick counts (``min_on = min_off = 1``)."""
    return analyse(steps, t, onset_s=onset_s, min_on=1, min_off=1)


def recovery(analysis: GaitAnalysis, at_s: float, ignore: tuple[int, ...] = (), lock: LockCriterion | None = None,
             tolerance: float = PATTERN_TOLERANCE_CYCLES) -> dict:
    """How a locked pattern comes back after a perturbation at ``at_s`` (a knock, a lost leg).

    The pattern before is the circular mean of the last ``window`` cycles that start before ``at_s``.
    After it, cycle by cycle, the distance of the phase vector to that pattern is the largest circular
    distance over the legs not in ``ignore`` (a disabled leg, for instance).

    Returns
    -------
    dict with
        ``pre_locked`` (the window before passes the lock test on the kept legs), ``pre_phases`` (6,),
        ``returned_cycles`` / ``returned_s``: first cycle after ``at_s`` from which ``window``
        consecutive cycles all lie within ``tolerance`` cycles of the pattern before (None if never),
        ``relocked_cycles`` / ``relocked_s``: first cycle after ``at_s`` from which every later
        ``window``-cycle window passes the lock test on the kept legs (None if the end is unlocked),
        ``final_phases`` (6,) and ``final_distance`` to the pattern before, ``cycles_after``.
        Values that do not exist (a disabled leg's phase, too few cycles) are None (JSON-ready).
    """
    lock = lock or LockCriterion()
    window = lock.window
    starts, phases, periods = analysis.starts, analysis.phases, analysis.periods
    keep = np.array([i not in ignore for i in range(phases.shape[1])])
    before, p_before = phases[starts < at_s][-window:], periods[starts < at_s][-window:]
    after, t_after, p_after = phases[starts >= at_s], starts[starts >= at_s], periods[starts >= at_s]
    out = {"pre_locked": False, "pre_phases": [None] * len(keep), "returned_cycles": None,
           "returned_s": None, "relocked_cycles": None, "relocked_s": None,
           "final_phases": [None] * len(keep), "final_distance": None, "cycles_after": len(after)}
    if len(before) < window or len(after) < window:
        return out
    pre = circular_mean(before, axis=0)
    out["pre_phases"] = [float(v) if np.isfinite(v) else None for v in pre]
    out["pre_locked"] = bool(lock_windows(before, p_before, lock, keep)[2][-1])
    d = np.mod(after[:, keep] - pre[keep], 1.0)
    dist = np.where(np.isfinite(d), np.minimum(d, 1.0 - d), np.inf).max(axis=1)
    close = dist <= tolerance
    for c in range(len(after) - window + 1):
        if close[c:c + window].all():
            out["returned_cycles"], out["returned_s"] = c, float(t_after[c] - at_s)
            break
    c = _final_run_start(lock_windows(after, p_after, lock, keep)[2])
    if c is not None:
        out["relocked_cycles"], out["relocked_s"] = c, float(t_after[c] - at_s)
    final = circular_mean(after[-window:], axis=0)
    out["final_phases"] = [float(v) if np.isfinite(v) else None for v in final]
    dist_final = phase_distance(final[keep], pre[keep])
    out["final_distance"] = dist_final if np.isfinite(dist_final) else None
    return out


def phase_coherence(cpg: np.ndarray, t: np.ndarray, t0: float, t1: float,
                    reference: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """How steady each leg's CPG phase is relative to a reference leg within ``[t0, t1)``.

    The CPG phase is the angle of (o1, o2) (``cpg``: shape (m, 6, 2); ``t``: shape (m,), s). Returns
    the resultant length R (1: a constant phase difference, 0: drifting uniformly) and the mean
    relative phase (rad), each shape (6,).
    """
    m = (t >= t0) & (t < t1)
    if not m.any():
        raise ValueError(f"phase_coherence: no ticks in [{t0}, {t1}) s")
    theta = np.arctan2(cpg[m, :, 1], cpg[m, :, 0])
    z = np.exp(1j * (theta - theta[:, [reference]])).mean(axis=0)
    return np.abs(z), np.angle(z)


def cpg_cycles(cpg: np.ndarray, t: np.ndarray, dt: float, after_s: float = 0.0) -> np.ndarray:
    """Each leg's CPG cycle after ``after_s``: mean period and cycle-to-cycle standard deviation (s),
    from the upward zero crossings of o1 (``cpg``: shape (m, 6, 2); ``t``: shape (m,), s; ``dt``: the
    tick, s). Shape (6, 2); NaN for a leg with fewer than two complete cycles."""
    out = []
    for leg in range(cpg.shape[1]):
        o1 = cpg[t > after_s, leg, 0]
        d = np.diff(np.flatnonzero((o1[:-1] < 0) & (o1[1:] >= 0))) * dt
        out.append((d.mean(), d.std()) if len(d) > 1 else (np.nan, np.nan))
    return np.array(out)
