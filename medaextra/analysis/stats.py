"""Statistics over seeds: bootstrap intervals, and whether two cells differ by more than their spread.

A walk is chaotic: on another CPU, or under ``MEDAEXTRA_PERTURB``, one seed's trajectory is another
one, and only statistics over seeds carry over. A chapter therefore claims a difference between two
cells only where the bootstrap intervals of their medians (over seeds) do not overlap
(:func:`separated`), and a ranking only where the best cell's interval clears every other's.
"""

from __future__ import annotations

import math

import numpy as np

LEVEL: float = 0.9
"""Two-sided level of the book's bootstrap intervals (5 % in each tail)."""
RESAMPLES: int = 2000
"""Bootstrap resamples; the interval's ends move by well under 1 % of the spread between reruns."""
SEED: int = 0
"""Seed of the resampling (an interval is the same on every run)."""


def _finite(values) -> np.ndarray:
    a = np.asarray([np.nan if v is None else v for v in np.ravel(np.asarray(values, dtype=object))], float)
    return a[np.isfinite(a)]


def bootstrap_interval(values, statistic=np.median, level: float = LEVEL, resamples: int = RESAMPLES,
                       seed: int = SEED) -> tuple[float, float]:
    """Percentile bootstrap interval of ``statistic`` over the finite ``values`` (one per seed).

    Parameters
    ----------
    values : array-like, shape (n,)
        One value per seed; None and non-finite values are left out.
    statistic : callable
        Of an array of shape (resamples, n) along ``axis=1`` (``np.median``, ``np.mean``).
    level : float
        Two-sided coverage, in (0, 1).

    Returns
    -------
    (low, high) : tuple of float
        NaN for no finite value; both ends equal the value for a single one.
    """
    if not 0.0 < level < 1.0:
        raise ValueError(f"bootstrap_interval: level must be in (0, 1), got {level!r}")
    a = _finite(values)
    if a.size == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    draws = statistic(a[rng.integers(0, a.size, size=(int(resamples), a.size))], axis=1)
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(draws, [tail, 1.0 - tail])
    return float(low), float(high)


def separated(lower, higher, statistic=np.median, level: float = LEVEL) -> bool:
    """Whether ``higher``'s values (one per seed) exceed ``lower``'s by more than the seed-to-seed
    spread: the bootstrap interval of ``statistic`` of ``lower`` lies wholly below that of ``higher``."""
    lo = bootstrap_interval(lower, statistic, level)
    hi = bootstrap_interval(higher, statistic, level)
    return bool(np.isfinite(lo[1]) and np.isfinite(hi[0]) and lo[1] < hi[0])


def share(flags) -> float:
    """The share of true values among the non-missing ones (NaN for none)."""
    a = _finite(flags)
    return float(a.mean()) if a.size else math.nan


def share_interval(flags, level: float = LEVEL) -> tuple[float, float]:
    """Wilson score interval of the share of true values (one flag per seed), in [0, 1]."""
    a = _finite(flags)
    return wilson_interval(float(a.sum()), a.size, level)


def wilson_interval(successes: float, n: int, level: float = LEVEL) -> tuple[float, float]:
    """Wilson score interval of a share ``successes / n`` (e.g. seeds that lock, of ``n``), in [0, 1];
    NaN for ``n = 0``."""
    if n <= 0:
        return math.nan, math.nan
    if not 0.0 <= successes <= n:
        raise ValueError(f"wilson_interval: successes must be in [0, n = {n}], got {successes!r}")
    z = _normal_quantile(1.0 - (1.0 - level) / 2.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def shares_separated(lower: float, n_lower: int, higher: float, n_higher: int, level: float = LEVEL) -> bool:
    """Whether the share ``higher`` (of ``n_higher`` seeds) exceeds ``lower`` (of ``n_lower``) by more
    than chance: their Wilson intervals do not overlap."""
    lo = wilson_interval(round(lower * n_lower), n_lower, level)
    hi = wilson_interval(round(higher * n_higher), n_higher, level)
    return bool(lo[1] < hi[0])


def _normal_quantile(q: float) -> float:
    """Standard normal quantile by bisection on erf (no scipy)."""
    lo, hi = -10.0, 10.0
    for _ in range(100):
        mid = (lo + hi) / 2
        if 0.5 * (1 + math.erf(mid / math.sqrt(2))) < q:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2
