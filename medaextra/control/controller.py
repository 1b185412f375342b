"""The decentralized per-leg controller (thesis §3.2, Fig 3.6; §4.3 of the original).

Every leg runs the same module, with no neural links between legs; :func:`controller_step` runs all
six at once, in the original's order:

1. force pre-processing (:mod:`medaextra.control.feedback`): noise, moving average ``F_bar``,
   normalisation ``F_tilde``;
2. the feedback rule's drive into the CPG, from the previous tick's pre-activations;
3. one SO(2) CPG step (:mod:`medaextra.control.cpg`), and the touch-down gate if it is on;
4. the premotor network (:mod:`medaextra.control.premotor`): TC, CTr, FTi targets and the FP output;
5. the forward model (:mod:`medaextra.control.forward_model`): P1 low-pass, P2 predicted contact ``G``;
6. after ``learning_start_s``: measured contact ``c = F_bar > threshold``, error ``e = |G - c|``,
   and the dual-rate learner or the error-budget gain (:mod:`medaextra.control.learning`) sets alpha
   for the next tick; with a fixed alpha, alpha switches from 0 to that value at ``learning_start_s``.

:func:`controller_step` is a pure function of a frozen :class:`ControllerState`, this tick's
:class:`Sensing`, a prebuilt :class:`ControllerModel` (network, duty factors, start state, contact
threshold, force scale, tick: :func:`build_model`) and the :class:`ControllerParams`.
:class:`Controller` is the thin stateful wrapper a rollout steps.

:func:`medaextra.control.presets.preset` builds the named parameter sets; every difference is a
named field, so a chapter can switch one fix at a time (:func:`medaextra.control.presets.with_overrides`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from medaextra.body.masses import CONTACT_THRESHOLD_FRACTION, mass_model
from medaextra.body.robot import RobotGeometry
from medaextra.body.trajectories import STRAIGHT_DUTY
from medaextra.control.coordination import CoordinationParams, Orbit, coordinated
from medaextra.control.cpg import MIN_OSCILLATING_MI, CPGParams, limit_cycle, period, so2_step
from medaextra.control.feedback import (FeedbackParams, ForceParams, GateParams, cpg_input, filtered_force, gate,
                                        lowered)
from medaextra.control.forward_model import ForwardModelParams, contact_error, forward_model_step
from medaextra.control.impedance import ImpedanceParams
from medaextra.control.learning import BudgetParams, DualRateParams, budget_step, dual_rate_step
from medaextra.control.networks import NETWORKS, ONLINE_KERNELS, network_for, online_denominators
from medaextra.control.premotor import PremotorNetwork
from medaextra.settings import perturbed
from medaextra.validation import check_choice, check_in_range, check_instance, invalid

CONTROL_TICK_S: float = 0.01  # §2.1: one CPG step per 10-ms simulation step (ControllerParams.period_s)

ADAPTIVE: str = "adaptive"
"""The value of ``alpha`` that asks for adaptation (the parameters' ``adaptation`` rule sets alpha each tick)."""


@dataclass(frozen=True, kw_only=True)
class ControllerParams:
    """Everything the per-leg modules need; :func:`medaextra.control.presets.preset` gives the named sets.

    Attributes
    ----------
    mi : float
        CPG modulatory input (§4.1: the original sets 0.1).
    network : ``"thesis"``, ``"corrected"`` or ``"aligned"``
        The shipped networks (:data:`medaextra.control.networks.DERIVED`), or one trained for these
        parameters (:func:`medaextra.control.networks.aligned_network`, see ``hold_angle_deg``).
    online_kernel : ``"sigma"`` or ``"trained"``
        Evaluate the network as the original's C++ did, ``exp(-d^2 / sigma_leg)`` (bug 2), or with the
        kernel it was trained with (:func:`medaextra.control.networks.online_denominators`).
    forward_model : ForwardModelParams; learner : DualRateParams
    alpha : float or :data:`ADAPTIVE`
        ``ADAPTIVE`` (``"adaptive"``, the default, as the thesis): set each tick by the ``adaptation`` rule;
        a number: a fixed feedback strength.
    adaptation : ``"dual-rate"`` or ``"budget"``
        The adaptive rule: the thesis's dual-rate learner (``learner``) or the error-budget gain (``budget``).
    budget : BudgetParams
    learning_start_s : float
        Feedback and learning start here (§4.2: t > 3 s); alpha is 0 before.
    targets_start_s : float
        Joint targets are sent only after this time (§4.2: t > 1 s); the start pose holds before.
    force : ForceParams
        Noise, moving average and normalisation of the foot forces.
    feedback : FeedbackParams
        The feedback rule (``local``: the thesis's; ``neighbour``: an Owaki-style term).
    gate : GateParams
        The touch-down gate and the held foot's descent.
    coordination : CoordinationParams
        A mechanism on the step phase (:mod:`medaextra.control.coordination`), after the gate.
    impedance : ImpedanceParams
        The joint springs' stiffness learner (:mod:`medaextra.control.impedance`; run by the walk's policy).
    initial_phases : ``"identical"`` or ``"random"``
        ``identical``: every CPG starts at (0, 0) (bug 5); ``random``: on its limit cycle at a phase
        drawn from the seed.
    hold_angle_deg, hold_lead : float
        ``network="aligned"``: each leg's centres are shifted so that the CPG angle
        ``hold_angle_deg`` (where a loaded unit stops, :func:`medaextra.control.feedback.hold_point`)
        falls ``hold_lead`` cycles before lift-off.
    trajectory : ``"insect"`` or ``"straight"``
        ``network="aligned"`` only: train on the metric insect loops or on straight-line stance strokes
        (:func:`medaextra.body.trajectories.straight_line_trajectories`, stride 0.12 m).
    swing_s : float or None
        ``trajectory="straight"`` only. None: every MI steps with the stance share
        :data:`~medaextra.body.trajectories.STRAIGHT_DUTY`; a number: the swing lasts this long at any MI
        and stance takes the rest of the CPG period (:attr:`stance_duty`): the stance share falls as MI
        (speed) rises, as in insects, which speed up by shortening stance, not swing (Wilson 1966).
    """

    mi: float = 0.1  # §4.1
    network: Literal["thesis", "corrected", "aligned"] = "thesis"
    online_kernel: Literal["sigma", "trained"] = "sigma"  # bug 2
    forward_model: ForwardModelParams = field(default_factory=ForwardModelParams)
    learner: DualRateParams = field(default_factory=DualRateParams)
    alpha: float | str = ADAPTIVE  # the thesis adapts it (§4.3)
    adaptation: Literal["dual-rate", "budget"] = "dual-rate"  # the thesis's
    budget: BudgetParams = field(default_factory=BudgetParams)
    learning_start_s: float = 3.0  # §4.2
    targets_start_s: float = 1.0  # §4.2
    force: ForceParams = field(default_factory=ForceParams)
    feedback: FeedbackParams = field(default_factory=FeedbackParams)
    gate: GateParams = field(default_factory=GateParams)
    coordination: CoordinationParams = field(default_factory=CoordinationParams)
    impedance: ImpedanceParams = field(default_factory=ImpedanceParams)
    initial_phases: Literal["identical", "random"] = "identical"  # bug 5
    hold_angle_deg: float = 130.0  # feedback.hold_point: a loaded unit stops at 124-134 deg (alpha F 0.12-0.3)
    hold_lead: float = 0.06  # design choice: the hold point just before lift-off (chapter 9 moves it)
    trajectory: Literal["insect", "straight"] = "insect"
    swing_s: float | None = None

    def __post_init__(self) -> None:
        owner = "ControllerParams"
        check_in_range(owner, "mi", self.mi, MIN_OSCILLATING_MI, 1.0, low_open=True)
        check_choice(owner, "network", self.network, NETWORKS)
        check_choice(owner, "online_kernel", self.online_kernel, ONLINE_KERNELS)
        check_instance(owner, "forward_model", self.forward_model, ForwardModelParams)
        check_instance(owner, "learner", self.learner, DualRateParams)
        if self.alpha is None or (isinstance(self.alpha, str) and self.alpha != ADAPTIVE):
            raise invalid(owner, "alpha", self.alpha, f"a number in [0, 10] or ADAPTIVE ({ADAPTIVE!r}: set by the "
                          "adaptation rule); None does not mean adaptive")
        if self.alpha != ADAPTIVE:
            check_in_range(owner, "alpha", self.alpha, 0.0, 10.0)
        check_choice(owner, "adaptation", self.adaptation, ("dual-rate", "budget"))
        check_instance(owner, "budget", self.budget, BudgetParams)
        check_in_range(owner, "learning_start_s", self.learning_start_s, 0.0, 3600.0)
        check_in_range(owner, "targets_start_s", self.targets_start_s, 0.0, 3600.0)
        check_instance(owner, "force", self.force, ForceParams)
        check_instance(owner, "feedback", self.feedback, FeedbackParams)
        check_instance(owner, "gate", self.gate, GateParams)
        check_instance(owner, "coordination", self.coordination, CoordinationParams)
        check_instance(owner, "impedance", self.impedance, ImpedanceParams)
        if self.force.stand_window_s[1] > self.targets_start_s:
            raise invalid(owner, "force", self.force.stand_window_s,
                          f"a standing window that ends by targets_start_s ({self.targets_start_s})")
        check_choice(owner, "initial_phases", self.initial_phases, ("identical", "random"))
        check_in_range(owner, "hold_angle_deg", self.hold_angle_deg, -360.0, 360.0)
        check_in_range(owner, "hold_lead", self.hold_lead, -1.0, 1.0)
        check_choice(owner, "trajectory", self.trajectory, ("insect", "straight"))
        if self.swing_s is not None:
            check_in_range(owner, "swing_s", self.swing_s, 0.0, 10.0, low_open=True)
            if self.trajectory != "straight" or self.network != "aligned":
                raise invalid(owner, "swing_s", self.swing_s, "None unless network='aligned' and trajectory='straight'")
            duty = self.stance_duty  # one CPG-period computation
            if not 0.05 < duty < 0.95:
                raise invalid(owner, "swing_s", self.swing_s, f"shorter than the CPG period at MI {self.mi}, leaving "
                              f"a stance share in (0.05, 0.95) (it gives {duty:.2f})")

    @property
    def period_s(self) -> float:  # the free-running CPG period at this MI, s
        return period(self.mi) * CONTROL_TICK_S

    @property
    def stance_duty(self) -> float:
        """Stance share of the straight-line strokes: :data:`~medaextra.body.trajectories.STRAIGHT_DUTY`,
        or ``1 - swing_s / period_s`` with a fixed swing time."""
        return STRAIGHT_DUTY if self.swing_s is None else 1.0 - self.swing_s / self.period_s

    @property
    def adaptive(self) -> bool:
        """alpha is set each tick by the ``adaptation`` rule (``alpha == ADAPTIVE``)."""
        return self.alpha == ADAPTIVE


@dataclass(frozen=True)
class ControllerModel:
    """What the controller needs besides its parameters, built once (:func:`build_model`).

    Attributes
    ----------
    network : PremotorNetwork; cpg : CPGParams
    duty : array, shape (6,)
        Stance fraction of each leg's network (its contact label above 0.5 at the centres).
    start_state : array, shape (6, 2)
        CPG state of stance start: the centre of phase 0 (touch-down in the corrected trajectories).
    denominators : array, shape (6,), or None
        Per-leg kernel denominators of the online evaluation (None: the trained kernel).
    threshold_n : float
        Measured contact: ``F_bar`` above this, N.
    scale : array, shape (6,)
        ``F_bar`` (N) to ``F_tilde`` before any standing window has been measured.
    dt_s : float
        Control tick, s.
    geometry : RobotGeometry
        For the held foot's descent (forward and inverse kinematics).
    orbit : Orbit or None; period_s : float
        The limit cycle by step phase for a phase mechanism (None without one); the CPG's period, s.
    """

    network: PremotorNetwork
    cpg: CPGParams
    duty: np.ndarray
    start_state: np.ndarray
    denominators: np.ndarray | None
    threshold_n: float
    scale: np.ndarray
    dt_s: float
    geometry: RobotGeometry
    orbit: Orbit | None = None
    period_s: float = 0.0


def build_model(params: ControllerParams, network: PremotorNetwork | None = None, masses: str = "thesis",
                dt_s: float = 0.01, contact_threshold_fraction: float = CONTACT_THRESHOLD_FRACTION,
                gravity_m_s2: float = 9.81, geometry: RobotGeometry | None = None) -> ControllerModel:
    """The controller's model for a robot: its network (default :func:`medaextra.control.networks.network_for`,
    which may load or train one), mass model (force scale, contact threshold) and control tick; pass
    the simulator's values (``SimParams.masses``, ``control_dt_s``, ``contact_threshold_fraction``,
    ``gravity_m_s2``) so that both measure contact alike."""
    net = network or network_for(params)
    kg = mass_model(masses).total_kg
    return ControllerModel(network=net, cpg=CPGParams(mi=params.mi), duty=net.duty_factor,
                           start_state=net.centers[:, 0].copy(), denominators=online_denominators(params.online_kernel),
                           threshold_n=contact_threshold_fraction * kg * gravity_m_s2,
                           scale=np.full(6, params.force.scale(kg, gravity_m_s2)), dt_s=float(dt_s),
                           geometry=geometry or RobotGeometry(), period_s=period(params.mi) * float(dt_s),
                           orbit=Orbit.of(net.phase, params.mi) if params.coordination.active else None)


@dataclass(frozen=True)
class ControllerState:
    """Per-leg state (arrays over the six legs, LEGS order)."""

    o: np.ndarray  # (6, 2) CPG outputs
    a: np.ndarray  # (6, 2) CPG pre-activations of the last step
    lp: np.ndarray  # (6,) P1 low-pass
    k_fast: np.ndarray  # (6,)
    k_slow: np.ndarray  # (6,)
    error_mean: np.ndarray  # (6,) the error-budget gain's running mean error
    alpha: np.ndarray  # (6,)
    force_buffer: np.ndarray  # (6, window) raw (noisy) forces, newest last
    hold_time: np.ndarray  # (6,) s the gate has held the CPG
    stand_sum: np.ndarray  # (6,) summed F_bar in the standing window
    scale: np.ndarray  # (6,) F_bar -> F_tilde (per leg once the standing window has been measured)
    stand_n: int = 0
    load_lp: np.ndarray | None = None  # (6,) the phase mechanism's: low-passed load, reset armed (bool), s held
    armed: np.ndarray | None = None
    rule_held_s: np.ndarray | None = None
    unloaded_s: np.ndarray | None = None  # (6,) s each leg has carried no load (the rules skip a lost leg)


@dataclass(frozen=True)
class Sensing:
    """One tick's inputs: raw foot forces (6,), N; force noise samples (6,), N; time t (end of the tick), s."""

    force_n: np.ndarray
    noise_n: np.ndarray
    t: float


@dataclass(frozen=True)
class StepOutput:
    """What one controller tick produced (all shape (6,) or (6, 3))."""

    targets: np.ndarray
    fp: np.ndarray
    predicted: np.ndarray
    contact: np.ndarray
    error: np.ndarray
    force_bar: np.ndarray
    force_tilde: np.ndarray
    feedback: np.ndarray  # (6, 2)


def initial_state(params: ControllerParams, model: ControllerModel, rng: np.random.Generator) -> ControllerState:
    """CPGs at (0, 0) or at random phases of their limit cycle (drawn from ``rng``); alpha 0. With
    ``MEDAEXTRA_PERTURB`` set the CPG outputs move by that amount (O(1) outputs: scale 1), drawn apart
    from ``rng`` so that everything else the seed draws stays the same."""
    if params.initial_phases == "identical":
        o = np.zeros((6, 2))
    else:
        orbit, per, _ = limit_cycle(params.mi)
        o = orbit[1 + (rng.uniform(0.0, 1.0, 6) * per).astype(int)].copy()
    o = perturbed(o, "initial CPG state", scale=1.0)
    z = np.zeros(6)
    return ControllerState(o=o, a=np.zeros((6, 2)), lp=z.copy(), k_fast=z.copy(), k_slow=z.copy(), error_mean=z.copy(), alpha=z.copy(),
                           force_buffer=np.zeros((6, params.force.window)), hold_time=z.copy(), stand_sum=z.copy(),
                           scale=model.scale.copy(), load_lp=z.copy(), armed=np.ones(6, bool), rule_held_s=z.copy(),
                           unloaded_s=z.copy())


def controller_step(state: ControllerState, inputs: Sensing, model: ControllerModel,
                    params: ControllerParams) -> tuple[ControllerState, StepOutput]:
    """The per-leg step of the original (§4.3) for all six legs; returns the next state and the outputs."""
    t = inputs.t
    raw = np.asarray(inputs.force_n, float) + inputs.noise_n
    buf, f_bar = filtered_force(state.force_buffer, raw)
    stand_sum, stand_n, scale = state.stand_sum, state.stand_n, state.scale
    if params.force.normalisation == "standing":
        lo, hi = params.force.stand_window_s
        if lo <= t < hi:
            stand_sum, stand_n = stand_sum + f_bar, stand_n + 1
        elif t >= hi and stand_n:  # the window just closed: each leg's own standing load reads 1
            scale = 1.0 / np.maximum(stand_sum / stand_n, 1e-3 / model.scale)
            stand_n = 0
    f_tilde = f_bar * scale
    drive = params.feedback.drive(state.alpha, f_tilde) if t > params.learning_start_s else state.alpha * f_tilde
    feedback = cpg_input(drive, state.a)
    o, a = so2_step(state.o, model.cpg, feedback)
    hold_time = state.hold_time
    load_lp, armed, rule_held, unloaded = state.load_lp, state.armed, state.rule_held_s, state.unloaded_s
    gated = params.gate.mode != "none" and t > params.targets_start_s
    coordinating = params.coordination.active and t > params.learning_start_s
    if gated or coordinating:
        phase_prev, phase_new = model.network.phase(state.o), model.network.phase(o)
    if gated:
        o, a, hold_time = gate(state.o, state.a, state.hold_time, o, a, phase_prev, phase_new, raw > model.threshold_n,
                               model.duty, model.start_state, params.gate, model.dt_s)
    if coordinating:
        psi, moved, load_lp, armed, rule_held, unloaded = coordinated(
            phase_prev, model.network.phase(o) if gated else phase_new, model.duty, f_tilde, load_lp, armed,
            rule_held, model.period_s, model.dt_s, params.coordination, unloaded)
        if moved.any():
            placed = model.orbit.at(psi)
            o = np.where(moved[:, None], placed, o)
            a = np.where(moved[:, None], np.arctanh(np.clip(placed, -0.999999, 0.999999)), a)
    out = model.network.predict(o, model.denominators)  # (6, 4)
    targets = out[:, :3]
    if params.gate.descent_m_s > 0 and np.any(hold_time > 0):
        targets = lowered(targets, hold_time, params.gate, model.geometry)
    lp, g = forward_model_step(state.lp, out[:, 3], params.forward_model)
    contact = (f_bar > model.threshold_n).astype(float)
    err = contact_error(g, contact)
    kf, ks, e_mean, alpha = state.k_fast, state.k_slow, state.error_mean, state.alpha
    if t > params.learning_start_s:
        if params.adaptive and params.adaptation == "budget":
            e_mean, alpha = budget_step(e_mean, alpha, err, params.budget, model.dt_s)
        elif params.adaptive:
            kf, ks, alpha = dual_rate_step(kf, ks, err, params.learner)
        else:
            alpha = np.full(6, float(params.alpha))
    new = ControllerState(o=o, a=a, lp=lp, k_fast=kf, k_slow=ks, error_mean=e_mean, alpha=alpha, force_buffer=buf,
                          hold_time=hold_time, stand_sum=stand_sum, scale=scale, stand_n=stand_n, load_lp=load_lp,
                          armed=armed, rule_held_s=rule_held, unloaded_s=unloaded)
    return new, StepOutput(targets=targets, fp=out[:, 3], predicted=g, contact=contact, error=err,
                           force_bar=f_bar, force_tilde=f_tilde, feedback=feedback)


def knocked(state: ControllerState, params: ControllerParams, leg: int, cycles: float = 0.5) -> ControllerState:
    """``state`` with one leg's CPG moved ``cycles`` of a period along its free-running limit cycle (a
    perturbation: half a cycle puts it in antiphase to where it was)."""
    orbit, per, _ = limit_cycle(params.mi)
    n = int(np.floor(per))
    ring = orbit[:n]
    here = np.angle(complex(*state.o[leg]))
    j = int(np.argmin(np.abs(np.angle(np.exp(1j * (np.arctan2(ring[:, 1], ring[:, 0]) - here))))))
    new = ring[(j + int(round(cycles * per))) % n]
    o, a = state.o.copy(), state.a.copy()
    o[leg] = new
    a[leg] = np.arctanh(np.clip(new, -0.999999, 0.999999))
    return replace(state, o=o, a=a)


class Controller:
    """The six per-leg modules: a model, parameters and the current state; ``step`` is one tick.

    Parameters
    ----------
    params : ControllerParams
    model : ControllerModel
        From :func:`build_model`.
    """

    def __init__(self, params: ControllerParams, model: ControllerModel):
        self.params = params
        self.model = model
        self.state: ControllerState | None = None

    @property
    def network(self) -> PremotorNetwork:
        return self.model.network

    def reset(self, rng: np.random.Generator) -> ControllerState:
        """Start again from :func:`initial_state`."""
        self.state = initial_state(self.params, self.model, rng)
        return self.state

    def knock(self, leg: int, cycles: float = 0.5) -> None:
        """Move one leg's CPG along its limit cycle (:func:`knocked`)."""
        self.state = knocked(self.state, self.params, leg, cycles)

    def step(self, force_raw: np.ndarray, t: float, noise: np.ndarray) -> StepOutput:
        """Advance every leg one tick with this tick's raw foot forces (N) and noise samples (N)."""
        self.state, out = controller_step(self.state, Sensing(force_n=force_raw, noise_n=noise, t=t), self.model,
                                          self.params)
        return out
