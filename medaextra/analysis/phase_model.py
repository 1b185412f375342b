"""A reduced model of the walking robot: six phase oscillators, the body's load sharing, and the mechanism.

Each leg is its step phase ``psi_i`` (cycles; 0 at touch-down, stance ``[0, D_i)``): it advances at
the body's step rate ``1 / T`` and the coordination mechanism changes that advance, with the very
functions the controller runs (:func:`medaextra.control.coordination.coordinated`, applied to many
starts at once). What the body contributes is reduced to fitted numbers
(:func:`medaextra.experiments.coordination.fitted_model`): the step period, and the **load sharing**:
the body's weight is carried by the legs in stance, ``N_i = b_i s_i 6 / n`` with ``s_i = [psi_i < D_i]``
and ``n`` the number of legs in stance (so every leg reads 1 standing on all six, the controller's
standing normalisation), ``b_i`` each leg's share. An optional phase noise stands for the body's
timing scatter. Rules that feed load into the CPG's input (:mod:`medaextra.control.feedback`) are not
modelled: chapter 12 measures their phase response on the body instead.

:func:`predict` runs the model from many random starts and reads its footfalls exactly as the body's
are read (:func:`medaextra.analysis.gait.analyse`): the patterns it settles into, their basins (the
share of starts in each) and how many cycles that takes.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from medaextra.analysis.gait import PATTERN_TOLERANCE_CYCLES, analyse, circular_mean
from medaextra.legs import MIRROR_INDEX
from medaextra.control.coordination import CoordinationParams, coordinated
from medaextra.validation import check_finite_tuple, check_in_range, check_instance, invalid


@dataclass(frozen=True, kw_only=True)
class PhaseModel:
    """The reduced model of one controller on the body.

    Attributes
    ----------
    period_s : float
        The free step period, s (the CPG's).
    duty : tuple of 6 float
        Stance share of each leg's step (the network's).
    load_share : tuple of 6 float
        ``b_i`` of the load sharing (1: an equal share).
    coordination : CoordinationParams
        The phase mechanism (``none``: the legs are uncoupled).
    noise : float
        Phase diffusion: each tick every phase moves by a Gaussian of this standard deviation times
        ``sqrt(dt)``, cycles per square-root second (the body's step-to-step jitter; 0: none).
    dt_s : float
        The tick, s.
    """

    period_s: float
    duty: tuple
    load_share: tuple = (1.0,) * 6
    coordination: CoordinationParams = field(default_factory=CoordinationParams)
    noise: float = 0.0
    dt_s: float = 0.01

    def __post_init__(self) -> None:
        owner = "PhaseModel"
        check_in_range(owner, "period_s", self.period_s, 0.0, 100.0, low_open=True)
        check_finite_tuple(owner, "duty", self.duty, 6)
        if not all(0.0 < d < 1.0 for d in self.duty):
            raise invalid(owner, "duty", self.duty, "six stance shares in (0, 1)")
        check_finite_tuple(owner, "load_share", self.load_share, 6)
        check_instance(owner, "coordination", self.coordination, CoordinationParams)
        check_in_range(owner, "noise", self.noise, 0.0, 1.0)
        check_in_range(owner, "dt_s", self.dt_s, 0.0, 1.0, low_open=True)


def model_loads(psi: np.ndarray, duty: np.ndarray, share: np.ndarray) -> np.ndarray:
    """Normalised loads (..., 6) of legs at phases ``psi`` (..., 6): ``b_i s_i 6 / n`` (0 with no leg down)."""
    stance = (psi < duty).astype(float)
    n = stance.sum(axis=-1, keepdims=True)
    return share * stance * 6.0 / np.maximum(n, 1.0)


def simulate(model: PhaseModel, starts: np.ndarray, seconds: float,
             rng: np.random.Generator | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Run the model from ``starts`` (R, 6) phases for ``seconds`` (``rng`` draws the phase noise).

    Returns
    -------
    t : array, shape (m,), s
    stance : array, shape (m, R, 6), bool (the model's footfalls: ``psi < D``)
    """
    psi = np.mod(np.asarray(starts, float), 1.0)
    duty, share = np.asarray(model.duty), np.asarray(model.load_share)
    n = int(round(seconds / model.dt_s))
    z = np.zeros(psi.shape)
    lp, armed, held = z.copy(), np.ones(psi.shape, bool), z.copy()
    stance = np.empty((n,) + psi.shape, bool)
    rng = rng or np.random.default_rng(0)
    jitter = model.noise * np.sqrt(model.dt_s)
    for k in range(n):
        load = model_loads(psi, duty, share)
        free = psi + model.dt_s / model.period_s
        if jitter:
            free = free + rng.normal(0.0, jitter, psi.shape)
        if model.coordination.active:
            psi, _, lp, armed, held, _ = coordinated(psi, np.mod(free, 1.0), duty, load, lp, armed, held,
                                                  model.period_s, model.dt_s, model.coordination)
        else:
            psi = np.mod(free, 1.0)
        stance[k] = psi < duty
    return (np.arange(n) + 1) * model.dt_s, stance


@dataclass(frozen=True)
class Prediction:
    """What the model predicts from many random starts.

    Attributes
    ----------
    n_starts : int
    locked_share : float
        Share of starts whose footfalls lock (:class:`medaextra.analysis.gait.LockCriterion`).
    classes : dict of str -> float
        Share of starts locked in each gait class (``unclassified`` among them).
    pattern : array, shape (6,) or None
        The mean lift-off phases relative to LH of the largest cluster of locked starts (the main basin).
    basin : float
        Share of all starts in that cluster.
    convergence_cycles : float or None
        Median over the locked starts of the cycles until the lock holds.
    duty : array, shape (6,)
        Mean measured stance share.
    """

    n_starts: int
    locked_share: float
    classes: dict
    pattern: np.ndarray | None
    basin: float
    convergence_cycles: float | None
    duty: np.ndarray


def predict(model: PhaseModel, n_starts: int = 1000, seconds: float = 30.0, seed: int = 0) -> Prediction:
    """The model from ``n_starts`` random phases (drawn from ``seed``), judged as the body is judged."""
    rng = np.random.default_rng(seed)
    starts = rng.uniform(0.0, 1.0, (n_starts, 6))
    t, stance = simulate(model, starts, seconds, rng)
    runs = [analyse(stance[:, r].astype(float), t, min_on=1, min_off=1) for r in range(n_starts)]
    locked = [g for g in runs if g.locked]
    classes = Counter(g.gait_class for g in locked)
    members, pattern = main_basin(np.array([g.mean_phases for g in locked]).reshape(-1, 6))
    conv = [g.convergence_cycle for g in locked]
    return Prediction(n_starts=n_starts, locked_share=len(locked) / n_starts,
                      classes={k: v / n_starts for k, v in sorted(classes.items())},
                      pattern=pattern, basin=members / n_starts,
                      convergence_cycles=float(np.median(conv)) if conv else None,
                      duty=np.mean([g.duty for g in runs], axis=0))


def main_basin(patterns: np.ndarray, tolerance: float = PATTERN_TOLERANCE_CYCLES) -> tuple[int, np.ndarray | None]:
    """The largest group of phase vectors (K, 6) within ``tolerance`` cycles (max over legs) of one member,
    a vector's left-right mirror counting as the same pattern (as
    :func:`medaextra.analysis.clusters.largest_cluster`, vectorised for many starts): its size and its
    members' circular mean, each member taken in the orientation nearer the centre (None if K = 0)."""
    p = np.asarray(patterns, float)
    p = p[np.all(np.isfinite(p), axis=1)]
    if not len(p):
        return 0, None
    mirrored = np.mod(p[:, MIRROR_INDEX] - p[:, MIRROR_INDEX][:, 5:6], 1.0)

    def distance(a, b):  # (K, 6), (K, 6) -> (K, K), cycles
        d = np.mod(a[:, None, :] - b[None, :, :], 1.0)
        return np.minimum(d, 1.0 - d).max(axis=2)

    direct, mirror = distance(p, p), distance(mirrored, p)  # [j, c]: member j against centre c
    near = np.minimum(direct, mirror) <= tolerance
    c = int(np.argmax(near.sum(axis=0)))
    inside = near[:, c]
    oriented = np.where((mirror[:, c] < direct[:, c])[:, None], mirrored, p)[inside]
    return int(inside.sum()), circular_mean(oriented, axis=0)
