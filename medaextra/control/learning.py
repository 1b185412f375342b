"""Adaptive feedback strength: the thesis's dual-rate learner (thesis §3.2.4; §4.3 step 7 of the original)
and an error-budget gain (:class:`BudgetParams`, chapter 10).

Two leaky integrators of the contact-prediction error ``e``, one fast and one slow::

    k_f <- A_f k_f + B_f e,    k_s <- A_s k_s + B_s e,    alpha = k_f + k_s

with A_f = 0.57, A_s = 0.998, B_f = 0.006, B_s = 0.0004. The thesis text says "B_s > B_f"; the code
has B_s < B_f, the usual convention (bug 1). For a constant error ``e`` the learner settles at
``alpha* = e (B_f / (1 - A_f) + B_s / (1 - A_s)) = 0.2140 e`` with time constants
``-1 / ln(A_f) = 1.78`` and ``-1 / ln(A_s) = 500`` ticks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from medaextra.validation import check_in_range, check_non_negative


@dataclass(frozen=True, kw_only=True)
class DualRateParams:
    """Learner constants (§4.3: A_f 0.57, A_s 0.998, B_f 0.006, B_s 0.0004)."""

    a_fast: float = 0.57  # §4.3
    a_slow: float = 0.998  # §4.3
    b_fast: float = 0.006  # §4.3 (bug 1: the thesis text has B_s > B_f)
    b_slow: float = 0.0004  # §4.3

    def __post_init__(self) -> None:
        for name in ("a_fast", "a_slow"):
            check_in_range("DualRateParams", name, getattr(self, name), 0.0, 1.0 - 1e-12)
        for name in ("b_fast", "b_slow"):  # error gains per step (0.006, 0.0004): above 1 alpha jumps by the error
            check_in_range("DualRateParams", name, getattr(self, name), 0.0, 1.0)

    def fixed_point(self, error: float = 1.0) -> float:
        """alpha reached for a constant ``error``: ``error (B_f/(1-A_f) + B_s/(1-A_s))`` (0.2140 for 1)."""
        return error * (self.b_fast / (1.0 - self.a_fast) + self.b_slow / (1.0 - self.a_slow))

    @property
    def time_constants(self) -> tuple[float, float]:
        """(fast, slow) e-folding times in ticks: ``-1 / ln(A)``."""
        return -1.0 / math.log(self.a_fast), -1.0 / math.log(self.a_slow)


def dual_rate_step(k_fast: np.ndarray, k_slow: np.ndarray, error: np.ndarray, params: DualRateParams
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One learner update for any number of legs: returns (k_fast, k_slow, alpha), each shape (6,)."""
    kf = params.a_fast * np.asarray(k_fast, float) + params.b_fast * np.asarray(error, float)
    ks = params.a_slow * np.asarray(k_slow, float) + params.b_slow * np.asarray(error, float)
    return kf, ks, kf + ks


def dual_rate_response(params: DualRateParams, ticks: int = 3000, error: float = 1.0) -> np.ndarray:
    """The learner's two states under a constant ``error``, from zero: shape (ticks, 2), (k_fast, k_slow)
    after each of ``ticks`` updates (thesis Fig 3.7 as a response; their sum approaches
    :meth:`DualRateParams.fixed_point`)."""
    kf = ks = np.zeros(1)
    out = np.empty((ticks, 2))
    for k in range(ticks):
        kf, ks, _ = dual_rate_step(kf, ks, np.full(1, error), params)
        out[k] = kf[0], ks[0]
    return out


def near_fixed_point(alpha, error, params: DualRateParams, rtol: float = 0.35, atol: float = 0.005):
    """Whether each ``alpha`` (numbers or a Series, e.g. one per seed) lies near the learner's fixed point
    for its mean ``error``: within ``rtol`` of it plus ``atol``. Same type and shape as ``alpha``."""
    target = error.map(params.fixed_point) if hasattr(error, "map") else params.fixed_point(error)
    return abs(alpha - target) < rtol * target + atol


@dataclass(frozen=True, kw_only=True)
class BudgetParams:
    """An error-budget gain (chapter 10): each leg's alpha grows while its contact-prediction error is
    under a budget and shrinks above it, an integral term with a floor and a ceiling::

        e_bar <- e_bar + (dt / memory_s) (e - e_bar)
        alpha <- clip(alpha + rate_per_s dt (budget - e_bar), floor, ceiling)

    Its fixed point is where the mean error equals the budget, ``e_bar(alpha*) = budget``; it is
    stable where the error grows with alpha (feedback that holds a CPG makes prediction and contact
    disagree more), which chapter 10 measures. The thesis's dual-rate learner instead settles at
    ``alpha* = 0.214 e_bar`` (:meth:`DualRateParams.fixed_point`), so more error asks for more feedback.

    Attributes
    ----------
    budget : float
        Mean error |G - c| per tick the gain aims at (chapter 10: the error of the emergent operating point).
    rate_per_s : float
        Integral gain, 1/s (alpha changes by at most ``rate_per_s x budget`` per second).
    memory_s : float
        Time constant of the running mean error, s (a few CPG cycles).
    floor, ceiling : float
        Bounds of alpha (it starts at the floor when feedback starts).
    shared : bool
        One gain for all legs, integrating the legs' mean error (the fixed-alpha scan's single alpha;
        the legs then share one number, as the neighbour rule already shares their loads), or one gain
        per leg from its own error. Chapter 10 measured the per-leg version first: the middle legs'
        error stays under any budget the others can meet, so their gains climb and the legs' gains
        spread apart.
    """

    budget: float = 0.11  # chapter 10: the mean error of the emergent preset's fixed-alpha point (0.113)
    rate_per_s: float = 0.2  # design choice: from the floor to alpha 0.03 in about 1-2 s of error-free steps
    memory_s: float = 2.0  # design choice: about three CPG cycles at MI 0.1
    floor: float = 0.005  # design choice: some own-load feedback always
    ceiling: float = 0.1  # design choice: above chapter 9's alpha scan
    shared: bool = True  # design choice (chapter 10): per-leg gains spread apart

    def __post_init__(self) -> None:
        owner = "BudgetParams"
        check_in_range(owner, "budget", self.budget, 0.0, 1.0, low_open=True)
        check_in_range(owner, "rate_per_s", self.rate_per_s, 0.0, 100.0)
        check_in_range(owner, "memory_s", self.memory_s, 0.0, 3600.0, low_open=True)
        check_in_range(owner, "floor", self.floor, 0.0, 10.0)
        check_in_range(owner, "ceiling", self.ceiling, self.floor, 10.0)
        if not isinstance(self.shared, bool):
            raise ValueError(f"BudgetParams.shared = {self.shared!r} is invalid: must be True or False")


def budget_step(error_mean: np.ndarray, alpha: np.ndarray, error: np.ndarray, params: BudgetParams, dt_s: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """One error-budget update for any number of legs: returns (error_mean, alpha), each shape (6,)
    (with ``shared``, every leg's alpha is the same number, driven by the legs' mean error)."""
    e_bar = np.asarray(error_mean, float) + (dt_s / params.memory_s) * (np.asarray(error, float) - error_mean)
    drive = np.full_like(e_bar, e_bar.mean()) if params.shared else e_bar
    a = np.asarray(alpha, float)
    a = np.full_like(a, a.mean()) if params.shared else a
    return e_bar, np.clip(a + params.rate_per_s * dt_s * (params.budget - drive), params.floor, params.ceiling)
