"""The SO(2) central pattern generator (thesis Eqs 3.1-3.3), vectorized over legs.

Two recurrent tanh neurons (Pasemann's SO(2) network) per leg:

.. math::

    a_1(t+1) = w_{11} o_1(t) + w_{12} o_2(t) + b + S_1(t), \\qquad
    a_2(t+1) = w_{22} o_2(t) + w_{21} o_1(t) + b + S_2(t), \\qquad o_i = \\tanh a_i,

with :math:`w_{11} = w_{22} = 1.4`, :math:`w_{12} = 0.18 + MI`, :math:`w_{21} = -0.18 - MI`. The bias
:math:`b = 0.01` is what the thesis's Table 4.3 calls "α = 0.01" (§3.1, bug 8);
:math:`S_1, S_2` are the sensory feedback inputs (zero when the CPG runs open loop). One step is one
control tick. The free-running state turns clockwise in the (o1, o2) plane.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from medaextra.data.reference import THESIS_TABLE_4_3
from medaextra.validation import check_finite, check_in_range

MIN_OSCILLATING_MI: float = 0.00818
"""The CPG oscillates only above this MI (with the default weights and b = 0.01).

Below about MI = 0.008176 (found by bisection, checked in the tests) the state settles at a fixed
point; just above it the period grows without bound (at MI 0.01 it is already 229 steps). Parameter
classes that need a rhythm require MI > this value."""


@dataclass(frozen=True, kw_only=True)
class CPGParams:
    """Weights of one SO(2) oscillator.

    Attributes
    ----------
    mi : float
        Extrinsic modulatory input; sets the frequency (thesis §3.2.1; 0.1 in Table 4.3 and online).
    w_self : float
        w11 = w22 (thesis §3.2.1).
    w_cross : float
        Base mutual weight: w12 = w_cross + MI, w21 = -(w_cross + MI) (thesis §3.2.1).
    bias : float
        Constant input on both neurons (§3.1, the thesis's "α = 0.01").
    """

    mi: float = 0.1  # thesis Table 4.3; the original controller sets MI = 0.1 (§4.1)
    w_self: float = 1.4  # thesis §3.2.1
    w_cross: float = 0.18  # thesis §3.2.1
    bias: float = 0.01  # §3.1 / §4.3 step 4

    def __post_init__(self) -> None:
        check_in_range("CPGParams", "mi", self.mi, -0.17, 1.0)
        # SO(2) weights alpha (cos phi, sin phi) with alpha just above 1 (the thesis's 1.4, 0.18): a self
        # weight <= 0 or above 10 drives tanh neurons into saturation, not into a limit cycle
        check_in_range("CPGParams", "w_self", self.w_self, 0.0, 10.0, low_open=True)
        check_in_range("CPGParams", "w_cross", self.w_cross, -10.0, 10.0)  # its sign sets the rotation
        check_in_range("CPGParams", "bias", self.bias, -1.0, 1.0)  # an input beyond +-1 saturates tanh

    @property
    def weights(self) -> np.ndarray:
        """[[w11, w12], [w21, w22]], shape (2, 2)."""
        c = self.w_cross + self.mi
        return np.array([[self.w_self, c], [-c, self.w_self]])


INITIAL_STATE: tuple[float, float] = (0.0, 0.2)
"""The offline CPG's initial outputs (o1, o2) (thesis Table 4.3, §3.1)."""


def parameter_table(params: CPGParams | None = None):
    """Thesis Table 4.3 beside the package's values: what each entry is, and its value here.

    The thesis's α and S_1 = S_2 = 1 multiply to the constant bias (bug 8); O_N1, O_N2 are the
    initial outputs (:data:`INITIAL_STATE`).
    """
    import pandas as pd

    p = params or CPGParams()
    here = {"bias": p.bias, "w_self": p.w_self, "w_cross": p.w_cross, "mi": p.mi,
            "o1(0)": INITIAL_STATE[0], "o2(0)": INITIAL_STATE[1]}
    meaning = {"bias": "constant input b on both neurons (alpha x S)", "w_self": "self weights w11 = w22",
               "w_cross": "mutual weight: w12 = -w21 = w_cross + MI", "mi": "modulatory input MI",
               "o1(0)": "initial output of neuron 1", "o2(0)": "initial output of neuron 2"}
    rows = []
    for name, value, key in THESIS_TABLE_4_3:
        shown = "alpha x S = b" if name.startswith("S_") else f"{here[key]:g}"
        rows.append({"thesis Table 4.3": name, "thesis value": f"{value:g}", "is, in this book": meaning[key],
                     "field": "cpg.INITIAL_STATE" if key.startswith("o") else f"CPGParams.{key}",
                     "value here": shown})
    return pd.DataFrame(rows).set_index("thesis Table 4.3")


def so2_step(o: np.ndarray, params: CPGParams, feedback: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One CPG step for any number of oscillators.

    Parameters
    ----------
    o : array, shape (..., 2)
        Neuron outputs (o1, o2) at t.
    params : CPGParams
    feedback : array, shape (..., 2), optional
        Sensory inputs (S1, S2) at t; zero if omitted.

    Returns
    -------
    o_next, a_next : arrays, shape (..., 2)
        Outputs and pre-activations at t + 1.
    """
    o = np.asarray(o, dtype=float)
    (w11, w12), (w21, w22) = params.weights
    # written out element-wise (no BLAS): identical bits whatever the number of oscillators
    a = np.empty_like(o)
    a[..., 0] = w11 * o[..., 0] + w12 * o[..., 1] + params.bias
    a[..., 1] = w22 * o[..., 1] + w21 * o[..., 0] + params.bias
    if feedback is not None:
        a = a + feedback
    return np.tanh(a), a


def run(n: int, params: CPGParams | None = None, o0=INITIAL_STATE) -> np.ndarray:
    """Free-running outputs for ``n`` steps, shape (n + 1, ..., 2), including the initial state."""
    params = params or CPGParams()
    o = np.asarray(o0, dtype=float)
    out = np.empty((n + 1, *o.shape))
    out[0] = o
    for t in range(n):
        o, _ = so2_step(o, params)
        out[t + 1] = o
    return out


def period(mi: float | None = None, params: CPGParams | None = None, transient: int = 2000,
           cycles: int = 40, max_steps: int = 2_000_000) -> float:
    """Period of the free-running limit cycle, in steps (fractional).

    Measured from upward zero crossings of o1 (linearly interpolated) after a transient, averaged
    over ``cycles`` cycles. Close to :data:`MIN_OSCILLATING_MI` a cycle lasts thousands of steps; the
    run is then extended (up to ``max_steps``) until enough cycles have been seen.

    Raises
    ------
    ValueError
        If the network does not oscillate at this MI (the state settles at a fixed point, e.g. at
        MI <= :data:`MIN_OSCILLATING_MI` with the default bias), or no ``cycles`` cycles fit in
        ``max_steps``.
    """
    params = params or CPGParams()
    if mi is not None:
        params = CPGParams(mi=mi, w_self=params.w_self, w_cross=params.w_cross, bias=params.bias)
    if params.mi <= MIN_OSCILLATING_MI and params == CPGParams(mi=params.mi):
        # the documented bound, not the measured one (~0.008176), so that the message and the check agree
        raise ValueError(_no_rhythm(params))
    return _period(params, transient, cycles, max_steps)


def _no_rhythm(params: CPGParams) -> str:
    return (f"CPGParams.mi = {params.mi!r} does not oscillate: the SO(2) network settles to a fixed point "
            f"(it needs MI > {MIN_OSCILLATING_MI} with bias {params.bias})")


@lru_cache(maxsize=256)
def _period(params: CPGParams, transient: int, cycles: int, max_steps: int) -> float:
    """:func:`period`, computed once per process for each set of arguments (a pure function of them;
    the controllers ask for it at every parameter check and every seed)."""
    guess = 2 * np.pi / max(np.arctan2(params.w_cross + params.mi, params.w_self), 1e-3)
    n = transient + int((cycles + 2) * guess * 1.5) + 10
    o1 = run(n, params)[transient:, 0]
    up = np.flatnonzero((o1[:-1] < 0) & (o1[1:] >= 0))
    if np.ptp(o1) >= 1e-3 and len(up) >= 3:
        frac = up + o1[up] / (o1[up] - o1[up + 1])
        return float((frac[-1] - frac[0]) / (len(frac) - 1))
    return _long_period(params, transient, cycles, max_steps)


def _long_period(params: CPGParams, transient: int, cycles: int, max_steps: int) -> float:
    """:func:`period` for slow rhythms: run in chunks until ``cycles`` cycles or a fixed point."""
    chunk = 50_000
    state = run(transient, params)[-1]
    crossings: list[float] = []
    done = 0
    while done < max_steps:
        block = run(chunk, params, state)
        o1 = block[:, 0]
        up = np.flatnonzero((o1[:-1] < 0) & (o1[1:] >= 0))
        crossings.extend((done + up + o1[up] / (o1[up] - o1[up + 1])).tolist())
        if len(crossings) > cycles:
            return float((crossings[-1] - crossings[0]) / (len(crossings) - 1))
        if np.abs(np.diff(block[-100:], axis=0)).max() < 1e-12:
            raise ValueError(_no_rhythm(params))
        state, done = block[-1], done + chunk
    raise ValueError(f"CPGParams.mi = {params.mi!r}: fewer than {cycles} cycles in {max_steps} steps "
                     f"(the rhythm is too slow to measure this close to MI = {MIN_OSCILLATING_MI})")


def limit_cycle(mi: float = 0.1, cpg: CPGParams | None = None, transient: int = 2000, cycles: int = 3
                ) -> tuple[np.ndarray, float, float]:
    """States on the free-running limit cycle, its period and where it starts.

    Returns
    -------
    o : array, shape (m, 2)
        Consecutive states; ``o[0, 0] < 0 <= o[1, 0]`` (an upward zero crossing of o1 follows o[0]).
        Read-only: computed once per process and shared (copy it to change it).
    period_steps : float
    t0 : float
        Fractional step index (relative to ``o``) of that zero crossing, in (0, 1].
    """
    return _limit_cycle(cpg or CPGParams(mi=mi), transient, cycles)


@lru_cache(maxsize=64)
def _limit_cycle(cp: CPGParams, transient: int, cycles: int) -> tuple[np.ndarray, float, float]:
    """:func:`limit_cycle`, computed once per process for each set of arguments; the states come back
    read-only, as they are shared by every caller."""
    per = period(params=cp)
    n = transient + int(np.ceil((cycles + 2) * per)) + 2
    o = run(n, cp)[transient:]
    up = int(np.flatnonzero((o[:-1, 0] < 0) & (o[1:, 0] >= 0))[0])
    o = o[up:]
    o.setflags(write=False)
    return o, per, float(o[0, 0] / (o[0, 0] - o[1, 0]))
