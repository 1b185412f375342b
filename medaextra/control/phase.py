"""The target phase of a CPG state: where on a network's centres (laid out in time) the CPG is.

A premotor network's centres are CPG states sampled once around the limit cycle; the phase of a
state ``o`` is its angle ``atan2(o2, o1)`` located between the centres' angles (:func:`centre_phase`).
:class:`PhaseTable` prepares the centres' side once per network (:meth:`PremotorNetwork.phase
<medaextra.control.premotor.PremotorNetwork.phase>` asks it every tick, twice with the touch-down
gate on); for one tick's six states it computes in plain floats the same operations as
:func:`numpy.interp` does, so the same bits, without numpy's per-call overhead.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from functools import cached_property

import numpy as np


def centre_phase(o: np.ndarray, centers: np.ndarray) -> np.ndarray:
    """Target phase (cycles, [0, 1)) of CPG states ``o`` (..., 6, 2) for centres ``centers`` (6, N, 2)
    laid out in time (centre k stands for sample k): the CPG angle located between the centres' angles.

    A network evaluates the same with its centres' angles prepared once (:class:`PhaseTable`)."""
    return PhaseTable.of(centers)(o)


@dataclass(frozen=True, eq=False)
class PhaseTable:
    """The centres' side of :func:`centre_phase`, prepared once: per leg the turning direction
    (+-1) and the unwrapped centre angles closed into a cycle (rad, shape (N + 1,); after centre
    N - 1 comes centre 0). Calling it on CPG states ``o`` (..., 6, 2) gives their target phase."""

    direction: np.ndarray  # (6,)
    angles: tuple  # 6 arrays, shape (N + 1,), rad
    samples: np.ndarray  # 0 .. N

    @cached_property
    def _lists(self) -> tuple | None:
        """Per leg (direction, angles, samples) as Python floats, for :func:`_interp`; None unless every
        leg's angles rise strictly (then :func:`numpy.interp` is used, whatever it does with ties)."""
        if not all(np.all(np.diff(xp) > 0) for xp in self.angles):
            return None
        fp = self.samples.tolist()
        return tuple((float(d), xp.tolist(), fp) for d, xp in zip(self.direction, self.angles))

    @classmethod
    def of(cls, centers: np.ndarray) -> PhaseTable:
        """The table of centres ``centers``, shape (6, N, 2)."""
        c = np.asarray(centers, float)
        ang_c = np.unwrap(np.arctan2(c[..., 1], c[..., 0]), axis=-1)
        direction = np.sign(ang_c[:, -1] - ang_c[:, 0])
        angles = []
        for i in range(c.shape[0]):
            a = direction[i] * ang_c[i]
            angles.append(np.r_[a, a[0] + 2 * np.pi])
        return cls(direction=direction, angles=tuple(angles), samples=np.arange(c.shape[1] + 1, dtype=float))

    @cached_property
    def _last(self) -> list:
        """The last tick's six states (as bytes) and their phases: a tick asks for the phase of the state
        it starts from, which the tick before computed last."""
        return [None, None]

    def __call__(self, o: np.ndarray) -> np.ndarray:
        o = np.asarray(o, float)
        n = len(self.samples) - 1
        if o.shape == (6, 2) and self._lists is not None:  # one tick's six states: plain floats
            key, last = o.tobytes(), self._last
            if key != last[0]:
                ang = np.arctan2(o[..., 1], o[..., 0])
                phases = [_interp(self._lists[i], a) for i, a in enumerate(ang.tolist())]
                last[0], last[1] = key, np.mod(np.array(phases) / n, 1.0)
            return last[1].copy()
        ang = np.arctan2(o[..., 1], o[..., 0])
        out = np.empty(ang.shape)
        for i, xp in enumerate(self.angles):
            x = xp[0] + np.mod(self.direction[i] * ang[..., i] - xp[0], 2 * np.pi)
            out[..., i] = np.interp(x, xp, self.samples) / n
        return np.mod(out, 1.0)


def _interp(table: tuple, angle: float) -> float:
    """:meth:`PhaseTable.__call__` for one leg's CPG angle (rad), in plain floats: the same operations
    in the same order as there (the angle moved into the table's cycle, then :func:`numpy.interp`'s
    rule: the segment ``xp[j] <= x < xp[j + 1]``, ``slope * (x - xp[j]) + fp[j]``), so the same bits."""
    direction, xp, fp = table
    x = xp[0] + (direction * angle - xp[0]) % TWO_PI
    if x != x:  # NaN
        return x
    j = bisect_right(xp, x) - 1
    if j < 0:
        return fp[0]
    if j >= len(xp) - 1:  # x at (or past) the cycle's end
        return fp[-1]
    if xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    return slope * (x - xp[j]) + fp[j]


TWO_PI: float = 2 * np.pi
