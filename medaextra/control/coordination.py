"""Coordination on the step phase: mechanisms that change how fast each leg's phase runs.

The rules of :mod:`medaextra.control.feedback` feed load into the SO(2) CPG's inputs, and where that
stops the unit depends on each leg's premotor map (chapter 12). The mechanisms here act on the
*step phase* itself, ``psi`` in cycles (the network's phase: 0 at touch-down, stance ``[0, D_i)``,
swing ``[D_i, 1)``, with ``D_i`` the leg's stance share), so that where a leg is held is placed in its
step by construction. Per tick and leg the SO(2) CPG advances ``psi`` by ``step``; a mechanism then
sets the phase to ``psi_prev + rate * step + shift`` and the CPG state is put back on its limit cycle
at that phase (:class:`Orbit`). A leg the mechanism leaves alone (``rate = 1, shift = 0``) keeps the
CPG's own state bit for bit.

Mechanisms (``CoordinationParams.rule``, one entry of :data:`RULES` each):

``tegotae``
    Tegotae on the phase (:cite:`owaki2017`'s form, ``dtheta/dt = omega - sigma_1 N_i cos theta +
    sigma_2 sum_j w_ij N_j cos theta``) with the step mapped onto Owaki's angle: swing is
    ``theta in [0, pi)``, stance ``[pi, 2 pi)``, so a loaded leg is slowed and held in late stance and
    pushed on into swing once its neighbours carry the load.
``cruse``
    Cruse's rules 1-3 (:cite:`schilling2020`) on the phase: a swinging leg
    holds the leg in front at the end of its stance (rule 1); the start of stance of the leg behind
    (rule 2) and the late stance of the leg in front (rule 3), ipsilateral and contralateral, speed
    up late stance, so lift-off comes earlier.
``tegotae+cruse``
    Both: the Tegotae shift, then Cruse's rate and hold.

Cruse's rules skip a lost leg: one that has carried no load (normalised load at most ``absent_load``) for
``absent_after_cycles`` CPG periods sends and receives nothing, and its neighbours in front and behind on
its side become each other's neighbours (:func:`neighbour_matrices`), so that with both middle legs gone
the fore and hind legs are coupled directly. A leg walking on the ground carries load every cycle, so
this acts only on a leg that has lost its ground (folded up, say).

Independently of the rule, ``reset=True`` sets a leg to touch-down (``psi = 0``) when its low-passed
load rises through ``reset_up`` in the second half of its swing; it re-arms once the load has fallen
below ``reset_down`` (hysteresis, so one touch-down resets once).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from medaextra.control.cpg import limit_cycle
from medaextra.legs import ANTERIOR, CONTRALATERAL, POSTERIOR, SEGMENT_INDEX, SIDE_SIGN
from medaextra.validation import check_bool, check_choice, check_in_range

RULES: tuple[str, ...] = ("none", "tegotae", "cruse", "tegotae+cruse")
WEIGHTINGS: tuple[str, ...] = ("owaki", "normalised", "back-to-front")


@dataclass(frozen=True, kw_only=True)
class CoordinationParams:
    """Which phase mechanism runs, and its gains.

    Attributes
    ----------
    rule : ``"none"``, ``"tegotae"``, ``"cruse"`` or ``"tegotae+cruse"``
        See the module docstring (``none``: the phase is left to the CPG).
    own_gain, neighbour_gain : float
        ``tegotae``: ``sigma_1`` and ``sigma_2`` in units of the leg's stance angular rate
        ``pi / (D_i T)`` per unit of normalised load: with ``own_gain = 1`` a leg carrying its
        standing load (``F_tilde = 1``) just stops at lift-off, with twice that at two thirds of stance.
    weighting : ``"owaki"``, ``"normalised"`` or ``"back-to-front"``
        The neighbour weights of ``tegotae``: ``owaki``, the leg in front 0.7, the leg behind 0.1, the
        partner 0.2 (the book's choice: second-hand values for :cite:`owaki2017`, not found in its
        text); ``normalised``, the same weights divided by each leg's own sum (a fore leg has no leg
        in front); ``back-to-front``, the leg behind 0.7 and the leg in front 0.1, normalised alike
        (information flows from back to front, as in Cruse's rules).
    rule2_weight, rule2_contra, rule3_weight, rule3_contra : float
        ``cruse``: excitation weights of rules 2 and 3, ipsilateral and contralateral, in the
        proportions 2.5 : 1 : 3 : 2 of FlyGym's implementation (a second-hand source; the book's choice).
    cruse_gain : float
        ``cruse``: late stance runs ``1 + cruse_gain x excitation`` times faster.
    excite_from : float
        ``cruse``: the share of stance from which the excitation speeds the phase up.
    rule2_delay_s : float
        ``cruse``: rule 2's window opens this long after the exciting leg's touch-down, s, and lasts 30 %
        of its stance (0: at touch-down, as in Walknet's rule 2; chapter 12 tries a delay).
    rule1_contralateral : bool
        ``cruse``: the swinging partner holds a leg too (rule 1 is ipsilateral in Walknet).
    antiphase_weight, antiphase_window : float
        ``cruse``: a contralateral half-cycle target (the book's own rule, not one of Cruse's): a leg is
        excited with ``antiphase_weight`` while its partner is between ``0.5 - antiphase_window`` and
        half a cycle past the partner's own lift-off, so partners settle half a cycle apart, as the
        contralateral legs of insects alternate (:cite:`wilson1966`). 0: off.
    antiphase_max_duty : float
        ``cruse``: the half-cycle target acts on a leg only while its stance share (``duty``) is below
        this (1: at every stance share). A tetrapod keeps four feet down, which needs a stance share of
        at least 2/3; below that a pattern with two tripods is the one left, and its partners are half a
        cycle apart (chapter 12's preset ``scheduled`` sets 2/3: the target then leaves its slow end alone).
    hold_timeout_s : float
        Longest rule-1 hold, s.
    reset : bool
        Touch-down phase reset with hysteresis (see the module docstring).
    reset_up, reset_down : float
        Load thresholds (normalised load, low-passed ``0.2 new + 0.8 old``) of the reset and its re-arming.
    absent_after_cycles, absent_load : float
        ``cruse``: a leg whose normalised load has stayed at most ``absent_load`` for ``absent_after_cycles``
        CPG periods is lost to the rules until it carries load again (0: never).
    """

    rule: Literal["none", "tegotae", "cruse", "tegotae+cruse"] = "none"
    own_gain: float = 1.0  # the book's choice: a leg at its standing load holds at lift-off
    neighbour_gain: float = 1.0  # the book's choice: neighbours at their standing load release it
    weighting: Literal["owaki", "normalised", "back-to-front"] = "back-to-front"
    rule2_weight: float = 2.5  # FlyGym's proportions (second-hand), the book's choice
    rule2_contra: float = 1.0
    rule3_weight: float = 3.0
    rule3_contra: float = 2.0
    cruse_gain: float = 0.3  # the book's choice: all rules at once make late stance about 3.5 times faster
    excite_from: float = 0.5  # the book's choice: the second half of stance
    rule2_delay_s: float = 0.0  # Walknet's rule 2: the start of stance
    rule1_contralateral: bool = True  # the book's choice: neighbours on both sides never lift off together
    antiphase_weight: float = 0.0  # off: chapter 12's slow end tries it
    antiphase_window: float = 0.1  # the book's choice: the last tenth of a cycle before the half
    antiphase_max_duty: float = 1.0  # at every stance share
    hold_timeout_s: float = 0.3  # design choice: longer than the 0.2-s swing
    reset: bool = False
    reset_up: float = 0.25  # Sun et al. 2021 (second-hand): low-passed load crossing 0.25 upward
    reset_down: float = 0.1  # the book's choice: re-armed once the foot is nearly unloaded
    absent_after_cycles: float = 1.0  # the book's choice: a whole step cycle without load
    absent_load: float = 0.1  # the book's choice: a tenth of the leg's standing load

    def __post_init__(self) -> None:
        owner = "CoordinationParams"
        check_choice(owner, "rule", self.rule, RULES)
        check_choice(owner, "weighting", self.weighting, WEIGHTINGS)
        for name in ("own_gain", "neighbour_gain", "rule2_weight", "rule2_contra", "rule3_weight",
                     "rule3_contra", "cruse_gain", "antiphase_weight"):
            check_in_range(owner, name, getattr(self, name), 0.0, 20.0)  # O(1) by construction
        check_in_range(owner, "excite_from", self.excite_from, 0.0, 0.99)
        check_in_range(owner, "rule2_delay_s", self.rule2_delay_s, 0.0, 1.0)  # s; a stance lasts 0.2-0.5 s
        check_bool(owner, "rule1_contralateral", self.rule1_contralateral)
        check_in_range(owner, "antiphase_window", self.antiphase_window, 0.0, 0.5, low_open=True)
        check_in_range(owner, "antiphase_max_duty", self.antiphase_max_duty, 0.0, 1.0, low_open=True)
        check_in_range(owner, "hold_timeout_s", self.hold_timeout_s, 0.0, 10.0, low_open=True)
        check_bool(owner, "reset", self.reset)
        check_in_range(owner, "reset_up", self.reset_up, 0.0, 10.0, low_open=True)
        check_in_range(owner, "reset_down", self.reset_down, 0.0, 10.0)
        check_in_range(owner, "absent_after_cycles", self.absent_after_cycles, 0.0, 100.0)
        check_in_range(owner, "absent_load", self.absent_load, 0.0, 10.0)
        if self.reset_down >= self.reset_up:
            raise ValueError(f"CoordinationParams.reset_down = {self.reset_down!r} is invalid: must be below "
                             f"reset_up ({self.reset_up!r}), or the reset never re-arms")

    @property
    def active(self) -> bool:
        """Does anything act on the phase?"""
        return self.rule != "none" or self.reset

    def weights(self) -> np.ndarray:
        """The ``tegotae`` neighbour weights ``w_ij`` (6, 6): row i weighs the legs whose load pushes leg i on."""
        front, behind = (0.7, 0.1) if self.weighting != "back-to-front" else (0.1, 0.7)
        w = front * ANTERIOR + behind * POSTERIOR + 0.2 * CONTRALATERAL
        return w if self.weighting == "owaki" else w / w.sum(axis=1, keepdims=True)


@dataclass(frozen=True)
class Orbit:
    """CPG states on the free-running limit cycle by step phase, per leg: :meth:`at` puts a phase back
    on the cycle (linear between the cycle's samples, one per tick).

    Attributes
    ----------
    phases : array, shape (6, n + 2), cycles, rising (one sample repeated at each end, shifted a cycle)
    states : array, shape (6, n + 2, 2)
    """

    phases: np.ndarray
    states: np.ndarray

    @classmethod
    def of(cls, phase_of, mi: float) -> Orbit:
        """The orbit at MI ``mi`` with ``phase_of`` (a network's :meth:`phase`, states (..., 6, 2) -> (..., 6))."""
        orbit, per, _ = limit_cycle(mi)
        ring = np.array(orbit[: int(np.floor(per)) + 1])
        psi = phase_of(np.repeat(ring[:, None, :], 6, axis=1))  # (n, 6)
        phases, states = [], []
        for i in range(6):
            k = np.argsort(psi[:, i], kind="stable")
            p, s = psi[k, i], ring[k]
            phases.append(np.r_[p[-1] - 1.0, p, p[0] + 1.0])
            states.append(np.vstack([s[-1:], s, s[:1]]))
        return cls(phases=np.array(phases), states=np.array(states))

    def at(self, psi: np.ndarray) -> np.ndarray:
        """CPG states (6, 2) at step phases ``psi`` (6,), cycles."""
        psi = np.mod(psi, 1.0)
        out = np.empty((6, 2))
        for i in range(6):
            out[i, 0] = np.interp(psi[i], self.phases[i], self.states[i, :, 0])
            out[i, 1] = np.interp(psi[i], self.phases[i], self.states[i, :, 1])
        return out


def owaki_angle(psi: np.ndarray, duty: np.ndarray) -> np.ndarray:
    """Owaki's oscillator angle (rad) of step phases ``psi`` (6,): swing ``[D, 1)`` onto ``[0, pi)``,
    stance ``[0, D)`` onto ``[pi, 2 pi)``."""
    stance = psi < duty
    return np.where(stance, np.pi + np.pi * psi / duty, np.pi * (psi - duty) / (1.0 - duty))


def tegotae_shift(psi: np.ndarray, duty: np.ndarray, load: np.ndarray, period_s: float, dt_s: float,
                  params: CoordinationParams) -> np.ndarray:
    """The Tegotae phase change of one tick (6,), cycles: ``(-sigma_1 N_i + sigma_2 sum_j w_ij N_j) cos theta_i dt``
    in Owaki's angle, converted back to the step phase (``D / pi`` per rad in stance, ``(1 - D) / pi`` in swing).

    Parameters
    ----------
    psi, duty : array, shape (6,)
        Step phases (cycles) and stance shares.
    load : array, shape (6,)
        Normalised loads ``F_tilde`` (1: a leg's standing load).
    period_s, dt_s : float
        The CPG period and the tick, s.
    """
    omega = np.pi / (duty * period_s)  # rad/s of Owaki's angle in stance
    drive = omega * (-params.own_gain * load + params.neighbour_gain * (load @ params.weights().T))
    dtheta = drive * np.cos(owaki_angle(psi, duty)) * dt_s
    return dtheta * np.where(psi < duty, duty, 1.0 - duty) / np.pi


def neighbour_matrices(present: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(ANTERIOR, POSTERIOR, CONTRALATERAL)`` (6, 6) among the legs ``present`` (6,) bool (None: all):
    a leg's leg in front (behind) is the nearest present leg in front of (behind) it on its side, its
    partner counts only if both are present, and a leg not present has no neighbours. With every leg
    present they are :data:`medaextra.legs.ANTERIOR`, ``POSTERIOR`` and ``CONTRALATERAL`` themselves."""
    if present is None or np.all(present):
        return ANTERIOR, POSTERIOR, CONTRALATERAL
    present = np.asarray(present, bool)
    anterior = np.zeros((6, 6))
    for side in (np.flatnonzero(SIDE_SIGN < 0), np.flatnonzero(SIDE_SIGN > 0)):
        kept = [int(i) for i in side[np.argsort(SEGMENT_INDEX[side])] if present[i]]  # front to back
        for front, behind in zip(kept, kept[1:]):
            anterior[behind, front] = 1.0
    return anterior, anterior.T.copy(), CONTRALATERAL * np.outer(present, present)


def cruse_rates(psi: np.ndarray, duty: np.ndarray, period_s: float,
                params: CoordinationParams, present: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Cruse's rules on the phase for one tick: the rate of each leg's late stance (6,) and which legs
    may not lift off now (6,) bool.

    Rule 1: a leg may not lift off while the ipsilateral leg behind it swings (``rule1_contralateral``:
    or its partner). Rule 2: early stance of the leg behind (``rule2_weight``) or of the partner
    (``rule2_contra``; 30 % of stance from ``rule2_delay_s`` after touch-down) excites lift-off. Rule 3:
    the last 40 % of stance of the leg in front (``rule3_weight``, rising linearly to lift-off) or of the
    partner (``rule3_contra``) excites it. The half-cycle target (``antiphase_weight``): the partner in the
    last ``antiphase_window`` cycle before half a cycle past its lift-off excites it, a leg whose stance share
    is below ``antiphase_max_duty``. The excitation speeds up
    stance from ``excite_from`` of it on: ``rate = 1 + cruse_gain x excitation``. ``present`` (6,) bool:
    the legs the rules see (:func:`neighbour_matrices`; None: all).
    """
    anterior, posterior, contralateral = neighbour_matrices(present)
    stance_share = psi / duty
    swing = psi >= duty
    opens = params.rule2_delay_s / (duty * period_s)  # share of stance
    early = (~swing & (stance_share >= opens) & (stance_share < opens + 0.3)).astype(float)
    late = np.where(~swing, np.minimum(np.maximum((stance_share - 0.6) / 0.4, 0.0), 1.0), 0.0)  # np.clip's values
    excitation = (params.rule2_weight * (early @ posterior.T) + params.rule2_contra * (early @ contralateral.T)
                  + params.rule3_weight * (late @ anterior.T) + params.rule3_contra * (late @ contralateral.T))
    if params.antiphase_weight:  # off by default: the other cells' rates stay bit for bit as they were
        since_lift = np.mod(psi - duty, 1.0)
        near_half = ((since_lift >= 0.5 - params.antiphase_window) & (since_lift < 0.5)).astype(float)
        weight = np.where(duty < params.antiphase_max_duty, params.antiphase_weight, 0.0)
        excitation = excitation + weight * (near_half @ contralateral.T)
    rate = np.where(~swing & (stance_share >= params.excite_from), 1.0 + params.cruse_gain * excitation, 1.0)
    blockers = posterior + (contralateral if params.rule1_contralateral else 0.0)
    blocked = (swing.astype(float) @ blockers.T) > 0
    return rate, blocked


def coordinated(psi_prev: np.ndarray, psi_new: np.ndarray, duty: np.ndarray, load: np.ndarray, load_lp: np.ndarray,
                armed: np.ndarray, held_s: np.ndarray, period_s: float, dt_s: float, params: CoordinationParams,
                unloaded_s: np.ndarray | None = None):
    """One tick of the phase mechanism for every leg (of one robot, shape (6,), or of many, (..., 6)).

    Parameters
    ----------
    psi_prev, psi_new : array, shape (6,)
        Step phases before and after this tick's CPG step, cycles.
    duty, load : array, shape (6,)
        Stance shares; normalised loads.
    load_lp, armed, held_s : array, shape (6,)
        The reset's low-passed load and whether it is armed; how long rule 1 has held each leg, s.
    unloaded_s : array, shape (6,), optional
        How long each leg has carried no load, s (``cruse``: a lost leg is skipped); one robot only (the
        skip rewires the neighbour matrices of :func:`neighbour_matrices`, one set per call). None: no
        leg is ever lost (the reduced model of :mod:`medaextra.analysis.phase_model`, batched over
        starts, (..., 6)), and None is returned.

    Returns
    -------
    psi : array, shape (6,)
        The phases after the mechanism, cycles in [0, 1).
    changed : array, shape (6,), bool
        Legs whose phase the mechanism moved (their CPG state is to be put on the orbit at ``psi``).
    load_lp, armed, held_s, unloaded_s : array, shape (6,)
    """
    step = np.mod(psi_new - psi_prev + 0.5, 1.0) - 0.5
    rate, shift = np.ones(psi_prev.shape), np.zeros(psi_prev.shape)
    if "tegotae" in params.rule:
        shift = tegotae_shift(psi_prev, duty, load, period_s, dt_s, params)
    hold = np.zeros(psi_prev.shape, bool)
    present = None
    if unloaded_s is not None:
        unloaded_s = np.where(load > params.absent_load, 0.0, unloaded_s + dt_s)
        if params.absent_after_cycles:
            present = unloaded_s < params.absent_after_cycles * period_s
    if "cruse" in params.rule:
        rate, blocked = cruse_rates(psi_prev, duty, period_s, params, present)
        would_lift = (psi_prev < duty) & (psi_prev + rate * step + shift >= duty)
        hold = blocked & would_lift & (held_s < params.hold_timeout_s)
        rate = np.where(hold, 0.0, rate)
        shift = np.where(hold, 0.0, shift)
    held_s = np.where(hold, held_s + dt_s, 0.0)
    psi = np.mod(psi_prev + rate * step + shift, 1.0)
    changed = (rate != 1.0) | (shift != 0.0)
    if params.reset:
        load_lp = 0.2 * load + 0.8 * load_lp
        late_swing = psi_prev >= duty + 0.5 * (1.0 - duty)
        fire = armed & late_swing & (load_lp >= params.reset_up)
        armed = np.where(fire, False, armed | (load_lp < params.reset_down))
        psi = np.where(fire, 0.0, psi)
        changed = changed | fire
    if not changed.any():
        psi = psi_new
    return psi, changed, load_lp, armed, held_s, unloaded_s
