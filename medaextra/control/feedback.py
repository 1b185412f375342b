"""Force feedback into the CPGs: force pre-processing, the feedback rules, the touch-down gate.

Per tick and leg (thesis §3.2, Fig 3.6; the original's steps 1-2 of §4.3):

1. **force pre-processing** (:class:`ForceParams`): Gaussian noise on the raw foot force, a moving
   average ``F_bar`` over ``window`` samples (:func:`filtered_force`), a normalisation
   ``F_tilde = F_bar * scale`` (:meth:`ForceParams.scale`, or each leg's own standing load);
2. **a feedback rule** (:class:`FeedbackParams`) turns the legs' ``F_tilde`` and feedback strengths
   ``alpha`` into a *drive* per leg; :func:`cpg_input` turns the drive into the CPG's sensory inputs
   ``S1 = -drive cos(a1)``, ``S2 = -drive sin(a2)`` (the previous tick's pre-activations ``a``);
3. **the touch-down gate** (:class:`GateParams`, :func:`gate`) holds a CPG that would enter stance
   before its foot is down, and resets it to stance start at touch-down.

A new feedback rule is one function ``drive(alpha, f_tilde, params) -> array (6,)`` added to
:data:`RULES` under a new name; ``FeedbackParams(rule=name)`` selects it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np

from medaextra.body.kinematics import forward, inverse
from medaextra.body.masses import THESIS_SCENE_KG
from medaextra.body.robot import RobotGeometry
from medaextra.control.cpg import CPGParams, so2_step
from medaextra.legs import ANTERIOR, CONTRALATERAL, NEIGHBOURS, POSTERIOR
from medaextra.validation import (
    check_choice,
    check_finite_tuple,
    check_in_range,
    check_int,
    check_non_negative,
    check_positive,
)

THESIS_FORCE_DIVISOR_KG: float = 8.0 + 1.6121 + 6.0  # §4.3 step 2: "body weight + all leg parts + foot weight"
NORMALISATIONS: tuple[str, ...] = ("thesis", "tripod", "standing")


@dataclass(frozen=True, kw_only=True)
class ForceParams:
    """How a raw foot force becomes the CPG's load signal.

    Attributes
    ----------
    window : int
        Moving-average length (§4.3 step 1: 4).
    noise_n : float
        Standard deviation of the Gaussian noise added to each raw force, N (§4.1: 0.1).
    normalisation : ``"thesis"``, ``"tripod"`` or ``"standing"``
        ``thesis``: ``F_tilde = 0.5 F_bar / (15.6121 kg x mass ratio)`` (0.032026 per N for the scene's
        masses, bug 13); ``tripod``: ``F_tilde = F_bar / (m g / 3)``, so a leg carrying a third of the
        weight reads 1; ``standing``: each leg's force divided by its own mean load in
        ``stand_window_s`` (the tripod share until then; a design choice of this book, chapter 9).
    stand_window_s : (float, float)
        The standing window, s (before the joint targets start).
    """

    window: int = 4  # §4.3 step 1
    noise_n: float = 0.1  # §4.1
    normalisation: Literal["thesis", "tripod", "standing"] = "thesis"
    stand_window_s: tuple[float, float] = (0.5, 1.0)  # design choice: the last half second of standing

    def __post_init__(self) -> None:
        owner = "ForceParams"
        check_int(owner, "window", self.window, 1, 1000)
        check_in_range(owner, "noise_n", self.noise_n, 0.0, 100.0)  # N; the 18-kg robot weighs about 180 N
        check_choice(owner, "normalisation", self.normalisation, NORMALISATIONS)
        check_finite_tuple(owner, "stand_window_s", self.stand_window_s, 2)
        lo, hi = self.stand_window_s
        if not 0 <= lo < hi:
            raise ValueError(f"ForceParams.stand_window_s = {self.stand_window_s!r} is invalid: must be 0 <= start < end")

    def scale(self, mass_kg: float, g: float = 9.81) -> float:
        """Factor from ``F_bar`` (N) to ``F_tilde`` for a robot of ``mass_kg`` (for ``standing``: the
        tripod share, used until the standing window has been measured)."""
        if self.normalisation == "thesis":
            return 0.5 / (THESIS_FORCE_DIVISOR_KG * mass_kg / THESIS_SCENE_KG)
        return 3.0 / (mass_kg * g)


def filtered_force(buffer: np.ndarray, raw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Push this tick's raw (noisy) forces (6,) into the per-leg buffer (6, window), newest last;
    return the new buffer and its mean ``F_bar`` (6,), N."""
    buf = np.empty_like(buffer)
    buf[:, :-1] = buffer[:, 1:]
    buf[:, -1] = raw
    return buf, buf.mean(axis=1)


# ---- feedback rules: the load that drives each leg's CPG ----

def local_drive(alpha: np.ndarray, f_tilde: np.ndarray, params: FeedbackParams) -> np.ndarray:
    """The thesis's rule: each leg's own load, ``alpha_i F_tilde_i`` (the legs stay decoupled)."""
    return alpha * f_tilde


def neighbour_drive(alpha: np.ndarray, f_tilde: np.ndarray, params: FeedbackParams) -> np.ndarray:
    """An Owaki-style neighbour term (:cite:`owaki2017`), the one non-local rule:
    ``alpha_i F_tilde_i - g sum_j F_tilde_j`` over the ipsilateral neighbours and the contralateral
    partner (:data:`medaextra.legs.NEIGHBOURS`), so a leg is pushed out of its hold once its
    neighbours carry the load."""
    return alpha * f_tilde - params.neighbour_gain * (NEIGHBOURS @ f_tilde)


def tegotae_drive(alpha: np.ndarray, f_tilde: np.ndarray, params: FeedbackParams) -> np.ndarray:
    """A Tegotae rule with weighted neighbours in the spirit of :cite:`owaki2017` (whose figure gives which
    neighbours feed each leg), written for the SO(2) CPG:
    ``alpha_i F_tilde_i - g sum_j w_ij F_tilde_j``, with ``w_ij`` the ipsilateral anterior, ipsilateral
    posterior or contralateral weight of :class:`FeedbackParams` (:meth:`FeedbackParams.weights`).
    Own load holds a leg in stance; its neighbours' load pushes it on (with gain ``g``)."""
    return alpha * f_tilde - params.neighbour_gain * (params.weights() @ f_tilde)


RULES: dict[str, Callable[..., np.ndarray]] = {"local": local_drive, "neighbour": neighbour_drive,
                                               "tegotae": tegotae_drive}
"""Feedback rules by name: ``drive(alpha (6,), f_tilde (6,), FeedbackParams) -> drive (6,)``."""


@dataclass(frozen=True, kw_only=True)
class FeedbackParams:
    """Which feedback rule drives the CPGs.

    Attributes
    ----------
    rule : ``"local"``, ``"neighbour"`` or ``"tegotae"``
        A name in :data:`RULES` (``local``: the thesis's decoupled legs; ``neighbour``: every neighbour
        weighted 1; ``tegotae``: the weights below).
    neighbour_gain : float
        g of the ``neighbour`` and ``tegotae`` rules (the neighbour load's gain; the own load's is alpha).
    anterior_weight, posterior_weight, contralateral_weight : float
        ``tegotae``: weight of the ipsilateral leg in front, the one behind, and the contralateral
        partner. The defaults 0.7, 0.1 and 0.2 are the book's choice: secondary descriptions of
        :cite:`owaki2017` give these values for its hexapod, but we could not verify them in the paper's
        text, so they are not presented as the paper's.
    """

    rule: Literal["local", "neighbour", "tegotae"] = "local"
    neighbour_gain: float = 0.0
    anterior_weight: float = 0.7  # the book's choice (second-hand for Owaki et al. 2017, not verified)
    posterior_weight: float = 0.1  # the book's choice (second-hand for Owaki et al. 2017, not verified)
    contralateral_weight: float = 0.2  # the book's choice (second-hand for Owaki et al. 2017, not verified)

    def __post_init__(self) -> None:
        check_choice("FeedbackParams", "rule", self.rule, tuple(RULES))
        for name in ("neighbour_gain", "anterior_weight", "posterior_weight", "contralateral_weight"):
            # gains on normalised loads (O(1)); 10 times the load already swamps every other term
            check_in_range("FeedbackParams", name, getattr(self, name), 0.0, 10.0)

    def weights(self) -> np.ndarray:
        """The ``tegotae`` rule's neighbour weights ``w_ij`` (6, 6): row i weighs the legs that drive leg i."""
        return (self.anterior_weight * ANTERIOR + self.posterior_weight * POSTERIOR
                + self.contralateral_weight * CONTRALATERAL)

    def drive(self, alpha: np.ndarray, f_tilde: np.ndarray) -> np.ndarray:
        return RULES[self.rule](alpha, f_tilde, self)


def cpg_input(drive: np.ndarray, a: np.ndarray) -> np.ndarray:
    """The sensory inputs ``S`` (..., 2) of the SO(2) neurons for a drive (...,) and the previous
    pre-activations ``a`` (..., 2): ``S1 = -drive cos(a1)``, ``S2 = -drive sin(a2)``."""
    return np.stack([-drive * np.cos(a[..., 0]), -drive * np.sin(a[..., 1])], axis=-1)


def hold_point(load: float, params: CPGParams | None = None, steps: int = 4000) -> float | None:
    """Angle (deg, ``atan2(o2, o1)``) at which a unit under a constant drive ``load`` (``alpha F_tilde``)
    stops, or None if it keeps cycling (the same :func:`cpg_input` as the controller)."""
    params = params or CPGParams()
    o, a = np.array([0.0, 0.2]), np.zeros(2)
    history = []
    for _ in range(steps + 50):
        o, a = so2_step(o, params, cpg_input(np.float64(load), a))
        history.append(o)
    if np.linalg.norm(history[-1] - history[steps - 1]) > 1e-6:  # still moving after the transient
        return None
    return float(np.degrees(np.arctan2(history[-1][1], history[-1][0])))


# ---- the touch-down gate ----

GATES: tuple[str, ...] = ("none", "hold", "reset", "hold+reset")


@dataclass(frozen=True, kw_only=True)
class GateParams:
    """The decentralized touch-down gate (chapter 9; a hold and a phase reset, cf. :cite:`ambe2018`),
    each leg using only its own raw force.

    Attributes
    ----------
    mode : ``"none"``, ``"hold"``, ``"reset"`` or ``"hold+reset"``
        ``hold`` freezes a CPG that would pass from late swing into stance before its foot touches
        down (at most ``timeout_s``); ``reset`` sets it to the stance-start state (centre 0, phase 0 =
        touch-down) when the foot touches down in the second half of swing. Needs a network whose
        phase 0 is touch-down (the corrected trajectories).
    timeout_s : float
        Longest hold, s.
    descent_m_s, descent_max_m : float
        While the gate holds a leg, its foot target is lowered at this speed (body frame, m/s) up to
        this depth (m) below where the network puts it, so that a foot that ends its swing above the
        floor still finds it. 0 disables it.
    """

    mode: Literal["none", "hold", "reset", "hold+reset"] = "none"
    timeout_s: float = 0.3  # design choice: about half a cycle at MI 0.05 (0.68 s)
    descent_m_s: float = 0.0
    descent_max_m: float = 0.03  # design choice: a quarter of the 0.12-m stride

    def __post_init__(self) -> None:
        owner = "GateParams"
        check_choice(owner, "mode", self.mode, GATES)
        check_in_range(owner, "timeout_s", self.timeout_s, 0.0, 10.0, low_open=True)  # s; a step cycle is < 2 s
        check_in_range(owner, "descent_m_s", self.descent_m_s, 0.0, 1.0)  # m/s; a foot falls 2 cm in a swing
        check_in_range(owner, "descent_max_m", self.descent_max_m, 0.0, 0.2)


def gate(o_prev: np.ndarray, a_prev: np.ndarray, held_s: np.ndarray, o: np.ndarray, a: np.ndarray,
         phase_prev: np.ndarray, phase_new: np.ndarray, touch: np.ndarray, duty: np.ndarray,
         start_state: np.ndarray, params: GateParams, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One tick of the gate for every leg.

    Parameters
    ----------
    o_prev, a_prev : array, shape (6, 2)
        CPG outputs and pre-activations before this tick's step; ``o, a`` after it.
    held_s : array, shape (6,)
        How long each leg has been held, s.
    phase_prev, phase_new : array, shape (6,)
        The network's phase (cycles) of ``o_prev`` and ``o``.
    touch : array, shape (6,), bool
        The raw foot force is above the contact threshold.
    duty : array, shape (6,)
        The network's stance fraction per leg.
    start_state : array, shape (6, 2)
        The CPG state of stance start (touch-down).

    Returns
    -------
    o, a : array, shape (6, 2); held_s : array, shape (6,)
    """
    late_swing = phase_prev >= duty + 0.5 * (1.0 - duty)
    hold_time = np.zeros(6)
    if "hold" in params.mode:
        entering = late_swing & (phase_new < duty) & (phase_new < phase_prev)
        hold = entering & ~touch & (held_s < params.timeout_s)
        if hold.any():  # (the selections below are the identity for no leg)
            o = np.where(hold[:, None], o_prev, o)
            a = np.where(hold[:, None], a_prev, a)
            hold_time = np.where(hold, held_s + dt_s, 0.0)
    if "reset" in params.mode:
        reset = late_swing & touch
        if reset.any():
            o = np.where(reset[:, None], start_state, o)
            a = np.where(reset[:, None], np.arctanh(np.clip(start_state, -0.999999, 0.999999)), a)
            hold_time = np.where(reset, 0.0, hold_time)
    return o, a, hold_time


def lowered(targets: np.ndarray, held_s: np.ndarray, params: GateParams,
            geometry: RobotGeometry | None = None) -> np.ndarray:
    """Joint targets (6, 3), rad, with each held leg's foot lowered by ``min(v t_hold, max)`` (body frame)."""
    feet = forward(targets, geometry)
    feet[:, 2] -= np.minimum(params.descent_m_s * held_s, params.descent_max_m)
    down = inverse(feet, geometry, on_limit="clip", on_unreachable="clamp").angles
    return np.where((held_s > 0)[:, None], down, targets)
