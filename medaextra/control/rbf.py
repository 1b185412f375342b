"""The RBF premotor network (thesis Eq 3.4-3.6, thesis §3.2.2; §3.2): kernels, two
training methods, two ways of placing the centres.

Each leg maps its CPG output ``o = (o1, o2)`` to four outputs (TC, CTr, FTi angles in rad and the
expected-contact channel) through ``N = 40`` Gaussian kernels::

    phi_k(o) = exp(-|o - mu_k|^2 / (2 sigma^2)),   sigma = 0.2  (Eq 3.4, denominator 0.08)
    y_j(o)   = sum_k w_jk phi_k(o)

The centres ``mu_k`` are CPG states, one per training sample, so the kernel matrix
``K[i, t] = phi_i(o(t))`` is square and symmetric.

Training
--------
:func:`delta_rule` is the rule as the original code ran it (§3.2): weights start at 1; each epoch
visits the samples ``k = 0 .. N-1`` in order, predicts ``y_k = sum_i K[i, k] W[i]`` with the
weights as they are at that moment, and updates only ``W[k] += eta (T[k] - y_k)`` with
``eta = 0.01``; it stops after the first epoch whose largest ``|T[k] - y_k|`` is below 0.01, or
after 10 000 epochs. That sweep is linear in ``W``: with ``G = K^T = L + D + U`` (strict lower,
diagonal, strict upper), one epoch is ``(I + eta L) W' = (I - eta (D + U)) W + eta T``, and the
epoch's largest error is ``max |W' - W| / eta``. :func:`delta_rule` iterates that affine map for
many networks at once; :func:`delta_rule_loop` is the literal per-sample loop (the reference and
the benchmark baseline). :func:`closed_form` is the regularised least-squares solution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medaextra.control.cpg import INITIAL_STATE, CPGParams, limit_cycle, run
from medaextra.data.footloops import LOOP_SAMPLES
from medaextra.data.reference import THESIS_TABLE_4_4
from medaextra.validation import (
    check_finite,
    check_in_range,
    check_int,
    check_non_negative,
    check_positive,
    invalid,
)

OUTPUTS: tuple[str, ...] = ("TC", "CTr", "FTi", "contact")
"""Output channels: three joint angles (rad) and the expected-contact (stance) label."""


@dataclass(frozen=True, kw_only=True)
class RBFParams:
    """Kernel and training constants.

    Attributes
    ----------
    n_kernels : int
        Kernels per leg (§3.2: 40, one per training sample).
    sigma : float
        Kernel width (Eq 3.4: 0.2).
    eta : float
        Delta-rule learning rate (§3.2: 0.01).
    initial_weight : float
        Delta-rule start value of every weight (§3.2: 1).
    tolerance : float
        Stop when an epoch's largest absolute error is below this (§3.2 code: 0.01; thesis text 0.001).
    max_epochs : int
        Hard stop (§3.2 code: 10 000; thesis §5.1 text: 1000).
    ridge : float
        Regularisation of :func:`closed_form` (squared singular values are shifted by it).
    """

    n_kernels: int = LOOP_SAMPLES  # §3.2: N = 40, one per training sample
    sigma: float = 0.2  # Eq 3.4 / §3.2
    eta: float = 0.01  # §3.2
    initial_weight: float = 1.0  # §3.2: "Weights start at 1"
    tolerance: float = 0.01  # §3.2 learning_precision (bug 9: the thesis says 0.001)
    max_epochs: int = 10_000  # §3.2 (bug 9: the thesis says 1000)
    ridge: float = 1e-6  # keeps closed-form weights below ~100 while fitting better than the delta rule

    def __post_init__(self) -> None:
        owner = "RBFParams"
        check_int(owner, "n_kernels", self.n_kernels, 2, 1000)
        # CPG outputs lie in [-1, 1]: a kernel wider than 10 is flat, a delta-rule rate above 1 overshoots,
        # a tolerance above 1 (rad, or a 0/1 label) stops before learning
        for name, high in (("sigma", 10.0), ("eta", 1.0), ("tolerance", 1.0)):
            check_in_range(owner, name, getattr(self, name), 0.0, high, low_open=True)
        check_in_range(owner, "initial_weight", self.initial_weight, -100.0, 100.0)  # trained weights stay below 100
        check_int(owner, "max_epochs", self.max_epochs, 1, 1_000_000)
        check_in_range(owner, "ridge", self.ridge, 0.0, 1.0)  # kernel sums are O(1): a ridge of 1 already flattens the fit

    @property
    def denominator(self) -> float:
        """The kernel's denominator 2 sigma^2 (0.08; the original's online widths are an evaluation
        choice, :func:`medaextra.control.networks.online_denominators`)."""
        return 2.0 * self.sigma**2


def parameter_table(params: "RBFParams | None" = None):
    """Thesis Table 4.4 (and the training limits of thesis §4.3.2 and §5.1) beside the package's values."""
    import pandas as pd

    p = params or RBFParams()
    rows = [{"thesis": name, "thesis value": f"{value:g}", "RBFParams field": key, "value here": f"{getattr(p, key):g}"}
            for name, value, key in THESIS_TABLE_4_4]
    return pd.DataFrame(rows).set_index("thesis")


def kernels(o: np.ndarray, centers: np.ndarray, params: RBFParams | None = None) -> np.ndarray:
    """Kernel activations.

    Parameters
    ----------
    o : array, shape (..., m, 2) or (..., 2)
        CPG outputs.
    centers : array, shape (..., N, 2)

    Returns
    -------
    array, shape (..., m, N) (or (..., N))
    """
    p = params or RBFParams()
    o = np.asarray(o, float)
    c = np.asarray(centers, float)
    d2 = ((o[..., :, None, :] - c[..., None, :, :]) ** 2).sum(axis=-1) if o.ndim == c.ndim else \
        ((o[..., None, :] - c) ** 2).sum(axis=-1)
    return np.exp(-d2 / p.denominator)


@dataclass(frozen=True)
class DeltaResult:
    """Outcome of the delta rule for a batch of networks.

    Attributes
    ----------
    weights : array, shape (..., N, K)
    errors : array, shape (max_epochs, ..., K) or None
        Largest absolute error of every epoch, zero after the network stopped (as the original's
        ``*_errors.csv``); None when run without history.
    last_error : array, shape (..., K)
        The largest absolute error of the last epoch run.
    epochs : array, shape (..., K), int
        Epochs run (the stopping epoch included).
    converged : array, shape (..., K), bool
        Stopped by the tolerance rather than by ``max_epochs``.
    """

    weights: np.ndarray
    errors: np.ndarray | None
    epochs: np.ndarray
    converged: np.ndarray
    last_error: np.ndarray


def _epoch_map(K: np.ndarray, eta: float) -> tuple[np.ndarray, np.ndarray]:
    """(M, A) with W' = M W + eta A^{-1} T for one sequential epoch; K shape (..., N, N)."""
    G = np.swapaxes(K, -1, -2)  # G[k, i] = K[i, k]
    n = G.shape[-1]
    eye = np.eye(n)
    lower = np.tril(G, -1)
    A = eye + eta * lower
    M = np.linalg.solve(A, eye - eta * (G - lower))
    return M, A


def delta_rule(K: np.ndarray, T: np.ndarray, params: RBFParams | None = None, history: bool = True) -> DeltaResult:
    """The original's sequential delta rule for many networks at once.

    Parameters
    ----------
    K : array, shape (..., N, N)
        Kernel matrices ``K[i, t] = phi_i(o(t))``.
    T : array, shape (..., N, K)
        Targets, one column per output.
    history : bool
        Keep every epoch's error (``max_epochs`` x batch floats).
    """
    p = params or RBFParams()
    K = np.asarray(K, float)
    T = np.asarray(T, float)
    if K.shape[-1] != K.shape[-2] or T.shape[-2] != K.shape[-1]:
        raise ValueError(f"delta_rule: need K (..., N, N) and T (..., N, K); got {K.shape} and {T.shape}")
    M, A = _epoch_map(K, p.eta)
    c = p.eta * np.linalg.solve(A, T)
    # work transposed, (..., K, N) @ (..., N, N): about 1.5x faster than M @ W for these sizes
    Mt = np.ascontiguousarray(np.swapaxes(M, -1, -2))
    ct = np.ascontiguousarray(np.swapaxes(c, -1, -2))
    W = np.full(ct.shape, p.initial_weight)
    batch = ct.shape[:-1]
    errors = np.zeros((p.max_epochs,) + batch) if history else None
    final = np.empty_like(W)
    last = np.empty(batch)
    epochs = np.full(batch, p.max_epochs, dtype=int)
    done = np.zeros(batch, dtype=bool)
    for ep in range(p.max_epochs):
        Wn = W @ Mt
        Wn += ct
        e = np.abs(Wn - W).max(axis=-1) / p.eta
        if history:
            errors[ep] = np.where(done, 0.0, e)
        newly = ~done & (e < p.tolerance)
        if newly.any():
            final[newly] = Wn[newly]
            last[newly] = e[newly]
            epochs[newly] = ep + 1
            done |= newly
            if done.all():
                break
        W = Wn
    final[~done] = Wn[~done]
    last[~done] = e[~done]
    return DeltaResult(weights=np.swapaxes(final, -1, -2), errors=errors, epochs=epochs, converged=done,
                       last_error=last)


def delta_rule_loop(K: np.ndarray, t: np.ndarray, params: RBFParams | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The delta rule for one network and one output, sample by sample, exactly as the original.

    Parameters
    ----------
    K : array, shape (N, N)
    t : array, shape (N,)

    Returns
    -------
    weights : array, shape (N,)
    errors : array, shape (epochs run,)
    """
    p = params or RBFParams()
    K = np.asarray(K, float)
    t = np.asarray(t, float)
    n = K.shape[0]
    W = np.full(n, p.initial_weight)
    history = []
    for _ in range(p.max_epochs):
        worst = 0.0
        for k in range(n):
            y = float(K[:, k] @ W)
            e = t[k] - y
            W[k] += p.eta * e
            worst = max(worst, abs(e))
        history.append(worst)
        if worst < p.tolerance:
            break
    return W, np.array(history)


def closed_form(K: np.ndarray, T: np.ndarray, params: RBFParams | None = None) -> np.ndarray:
    """Regularised least squares: ``argmin |K^T W - T|^2 + ridge |W|^2``, batched.

    Solved by SVD (``W = V diag(s / (s^2 + ridge)) U^T T``), which stays stable for the badly
    conditioned Gaussian kernel matrices.

    Returns
    -------
    array, shape (..., N, K)
    """
    p = params or RBFParams()
    G = np.swapaxes(np.asarray(K, float), -1, -2)
    U, s, Vt = np.linalg.svd(G)
    f = s / (s**2 + p.ridge)
    UtT = np.swapaxes(U, -1, -2) @ np.asarray(T, float)
    return np.swapaxes(Vt, -1, -2) @ (f[..., None] * UtT)


def rmse(K: np.ndarray, W: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Root-mean-square training error per output, shape (..., K)."""
    pred = np.swapaxes(K, -1, -2) @ W
    return np.sqrt(((pred - T) ** 2).mean(axis=-2))


N_RUN: int = 100  # §3.1: "100-element array"


THESIS_WINDOW: int = 8  # §3.1: CPG_8 hard-coded (bug 7)


def thesis_windows(mi: float = 0.1, n_run: int = N_RUN, n: int = LOOP_SAMPLES, cpg: CPGParams | None = None) -> np.ndarray:
    """The thesis's candidate centre sets: 40 consecutive CPG states starting at s = 0 .. 59.

    The CPG runs from its offline initial state (0, 0.2) for ``n_run`` states (the initial one
    included).

    Returns
    -------
    array, shape (n_run - n, n, 2)
    """
    cp = cpg or CPGParams(mi=mi)
    o = run(n_run - 1, cp, INITIAL_STATE)
    return np.stack([o[s:s + n] for s in range(n_run - n)])


def uniform_centers(mi: float = 0.1, n: int = LOOP_SAMPLES, phase_offset: float = 0.0, cpg: CPGParams | None = None
                    ) -> np.ndarray:
    """``n`` CPG states spread uniformly in time over one full period of the limit cycle at ``mi``.

    The limit cycle is sampled at the fractional times ``t_k = t0 + (phase_offset + k / n) * period``
    after the upward zero crossing of o1 at ``t0``, by interpolating angle and radius between the
    integer steps. ``phase_offset`` (cycles) shifts which CPG state lines up with sample 0 of the
    training targets.

    Returns
    -------
    array, shape (n, 2)
    """
    if not np.isfinite(phase_offset):
        raise invalid("uniform_centers", "phase_offset", phase_offset, "a finite number of cycles")
    if not isinstance(n, int) or n < 2:
        raise invalid("uniform_centers", "n", n, "an integer >= 2")
    o, per, t0 = limit_cycle(mi, cpg)
    theta = np.unwrap(np.arctan2(o[:, 1], o[:, 0]))
    radius = np.hypot(o[:, 0], o[:, 1])
    steps = np.arange(len(o), dtype=float)
    t = t0 + (np.mod(phase_offset, 1.0) + np.arange(n) / n) * per
    th = np.interp(t, steps, theta)
    r = np.interp(t, steps, radius)
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=1)


def phase_offset_for(angle_deg: float, phase: float, mi: float = 0.1, cpg: CPGParams | None = None) -> float:
    """The ``phase_offset`` of :func:`uniform_centers` that puts the CPG angle ``angle_deg``
    (``atan2(o2, o1)``) at target phase ``phase`` (cycles): e.g. the feedback's hold point at late stance."""
    o, per, t0 = limit_cycle(mi, cpg)
    theta = np.unwrap(np.arctan2(o[:, 1], o[:, 0]))
    steps = np.arange(len(o), dtype=float)
    th0 = np.interp(t0, steps, theta)
    direction = np.sign(theta[-1] - theta[0])
    # first time after t0 at which the angle reaches angle_deg (mod 360), as a fraction of the period
    target = np.radians(angle_deg)
    delta = np.mod(direction * (target - th0), 2 * np.pi)
    t_hit = np.interp(th0 + direction * delta, theta if direction > 0 else theta[::-1],
                      steps if direction > 0 else steps[::-1])
    frac = (t_hit - t0) / per
    return float(np.mod(frac - phase, 1.0))
