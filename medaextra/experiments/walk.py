"""Walking on the floor: the thesis's closed-loop protocol (:func:`walk`, thesis §4.4, §5.2-5.3) and
an imposed open-loop gait (:func:`open_loop_walk`).

Both are rollouts (:func:`medaextra.sim.rollout.run`): :class:`ControllerPolicy` turns the decentralized
controller into a policy, :class:`Perturbations` knocks or disables legs as a hook.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from medaextra.body.robot import RobotGeometry
from medaextra.body.trajectories import JointTrajectory
from medaextra.control.controller import Controller, ControllerParams, build_model
from medaextra.control.impedance import impedance_step
from medaextra.control.premotor import PremotorNetwork
from medaextra.control.presets import PRESETS, SOFT_FEET, sim_changes  # noqa: F401 (SOFT_FEET: re-exported)
from medaextra.legs import LEGS
from medaextra.sim.physics import SimParams
from medaextra.sim.render import Snapshots
from medaextra.sim.rollout import Command, Hold, OpenLoopGait, Progress, run
from medaextra.sim.trace import Trace
from medaextra.sim.world import Simulator
from medaextra.workers import run_parallel
from medaextra.validation import (MAX_SECONDS, check_choice, check_finite, check_in_range, check_instance, check_int,
                                  invalid, replaced)

def sim_for(preset: str, mi: float | None = None, **changes) -> SimParams:
    """The simulator the preset ``preset`` is meant for (its dotted SimParams changes in
    :data:`medaextra.control.presets.REGISTRY`, compliant joints for ``selforg`` and ``emergent``, compliant
    feet for ``emergent``; a scheduled field, as the ``scheduled`` preset's joint spring, at the controller's
    MI ``mi``, None: the preset's), with ``changes`` (SimParams fields) on top."""
    check_choice("sim_for", "preset", preset, PRESETS)
    return replaced(SimParams(), sim_changes(preset, mi) + tuple(changes.items()), "sim_for")


PERTURBATIONS: tuple[str, ...] = ("knock", "disable", "pulse")
PULSE_S: float = 0.05  # a load pulse lasts five ticks (longer than the 4-sample force average)
DISABLED_CTR_RAD: float = np.radians(60.0)  # a disabled leg: femur raised 60 deg, tibia folded to its limit


@dataclass(frozen=True)
class Perturbation:
    """Something done to one leg during a walk (for recovery tests).

    Attributes
    ----------
    kind : ``"knock"``, ``"disable"`` or ``"pulse"``
        ``knock``: the leg's CPG is moved ``cycles`` of a period along its limit cycle once;
        ``disable``: from then on the leg is folded up off the floor (TC held, CTr at
        :data:`DISABLED_CTR_RAD`, FTi at its flexion limit), as after an amputation; its CPG keeps
        running but its foot carries nothing; ``pulse``: the controller reads ``newtons`` more on the
        leg's foot for :data:`PULSE_S` (a load pulse the body does not feel, for phase responses).
    leg : str
        A leg name (:data:`medaextra.legs.LEGS`).
    at_s : float
        When, s.
    cycles : float
        ``knock`` only: how far the CPG is moved (0.5: half a cycle).
    newtons : float
        ``pulse`` only: the extra force read, N (default 30 N, about one leg's share of the 18-kg robot).
    """
    kind: str
    leg: str
    at_s: float
    cycles: float = 0.5
    newtons: float = 30.0

    def __post_init__(self) -> None:
        check_choice("Perturbation", "kind", self.kind, PERTURBATIONS)
        check_choice("Perturbation", "leg", self.leg, LEGS)
        check_in_range("Perturbation", "at_s", self.at_s, 1e-9, MAX_SECONDS)
        check_finite("Perturbation", "cycles", self.cycles)
        check_in_range("Perturbation", "newtons", self.newtons, -1000.0, 1000.0)  # N; the robot weighs ~180 N

    @property
    def index(self) -> int:
        return LEGS.index(self.leg)


class ControllerPolicy:
    """The decentralized controller (:class:`medaextra.control.controller.Controller`) as a rollout policy.

    Each tick: the controller steps with the measured foot forces and fresh force noise; its joint
    targets, clipped to the joint limits, are sent once ``t > params.targets_start_s`` (the start
    pose before); a disabled leg is held folded up. With ``params.impedance`` active the joint springs'
    stiffness is sent too, from its start value, learnt after ``params.learning_start_s`` from the last
    tick's measured contact and commanded stance (:func:`medaextra.control.impedance.impedance_step`).

    Parameters
    ----------
    controller : Controller
        Already reset.
    rng : numpy.random.Generator
        Draws the force noise (N, ``params.force.noise_n``).
    pose : array, shape (6, 3), rad
        The start pose (sent until the targets start).
    geometry : RobotGeometry
        Joint limits, and the limit a disabled leg's tibia folds to.
    """

    def __init__(self, controller: Controller, rng: np.random.Generator, pose: np.ndarray,
                 geometry: RobotGeometry | None = None):
        self.controller = controller
        self.params = controller.params
        self.rng = rng
        self.pose = pose
        limits = (geometry or RobotGeometry()).joint_limits
        self.lo, self.hi = limits[..., 0], limits[..., 1]
        self.disabled = np.zeros(6, bool)
        self.folded = pose.copy()
        self.folded[:, 1] = DISABLED_CTR_RAD
        self.folded[:, 2] = self.lo[:, 2]
        self._signals: dict = {}
        self.extra_n, self.extra_until = np.zeros(6), -1.0
        imp = self.params.impedance
        self.stiffness = imp.start_nm_per_rad if imp.active else None

    def act(self, k: int, t: float, obs) -> Command:
        if self.stiffness is not None and t > self.params.learning_start_s:  # last tick's contact and stance
            stance = self.controller.network.in_stance(self.controller.state.o)
            self.stiffness = float(impedance_step(self.stiffness, obs.contact, stance, self.controller.model.dt_s,
                                                  self.params.impedance))
        force = obs.foot_force + self.extra_n if t <= self.extra_until else obs.foot_force
        out = self.controller.step(force, t, self.rng.normal(0.0, self.params.force.noise_n, 6))
        target = (np.minimum(np.maximum(out.targets, self.lo), self.hi)  # np.clip's values, without its overhead
                  if t > self.params.targets_start_s else self.pose.copy())
        if self.disabled.any():
            target = np.where(self.disabled[:, None], self.folded, target)
        st = self.controller.state
        self._signals = {"cpg": st.o, "network_targets": out.targets, "force_bar": out.force_bar,
                         "contact": out.contact, "predicted": out.predicted, "error": out.error,
                         "k_fast": st.k_fast, "k_slow": st.k_slow, "alpha": st.alpha, "fp": out.fp}
        if self.stiffness is not None:
            self._signals["stiffness"] = self.stiffness
        return Command(target, stiffness=self.stiffness)

    def signals(self) -> dict:
        return self._signals

    def knock(self, leg: int, cycles: float) -> None:
        self.controller.knock(leg, cycles)

    def disable(self, leg: int) -> None:
        self.disabled[leg] = True

    def pulse(self, leg: int, newtons: float, until_t: float) -> None:
        """Add ``newtons`` to the force the controller reads on ``leg`` until ``until_t``, s."""
        self.extra_n = np.zeros(6)
        self.extra_n[leg] = newtons
        self.extra_until = until_t


class Perturbations:
    """A rollout hook applying :class:`Perturbation` s at the first tick at or after their time."""

    def __init__(self, perturbations=()):
        self.pending = sorted(perturbations, key=lambda p: p.at_s)

    def before(self, k: int, t: float, sim, policy: ControllerPolicy) -> None:
        while self.pending and self.pending[0].at_s <= t + 1e-9:
            pert = self.pending.pop(0)
            if pert.kind == "knock":
                policy.knock(pert.index, pert.cycles)
            elif pert.kind == "pulse":
                policy.pulse(pert.index, pert.newtons, t + PULSE_S - 1e-9)
            else:
                policy.disable(pert.index)

    def after(self, k, t, sim, obs) -> None:
        pass


def walk(params: ControllerParams, seconds: float = 60.0, seed: int = 0, sim: SimParams | None = None,
         network: PremotorNetwork | None = None, geometry: RobotGeometry | None = None, progress: bool = False,
         label: str = "", snapshots_at: tuple[float, ...] = (), snapshot_view: str = "perspective",
         perturbations: tuple[Perturbation, ...] = (), hooks: tuple = ()) -> Trace:
    """The thesis's walking protocol: released on the floor at t = 0, joint targets from
    ``params.targets_start_s`` (1 s), feedback and learning from ``params.learning_start_s`` (3 s).

    The first tick after the release runs without the controller (the robot settles onto its feet);
    the rollout's clock starts after it.

    Parameters
    ----------
    params : ControllerParams
    seconds : float
        Simulated duration (the thesis: 60 s).
    seed : int
        Seeds the force noise and, with ``initial_phases="random"``, the CPG phases.
    sim : SimParams, optional (mode forced to ``free``; failures are flagged, not raised)
    network : PremotorNetwork, optional (default: the one ``params.network`` names)
    geometry : RobotGeometry, optional (default: the thesis's robot)
    progress : bool
        Show a tqdm progress bar.
    snapshots_at : tuple of float
        Times (s) at which to take a picture (into ``trace.snapshots``).
    perturbations : tuple of Perturbation
        Knocks and disabled legs (applied at the first tick at or after their time).
    hooks : tuple
        Further rollout hooks (for instance :class:`medaextra.sim.render.Frames` for a video).

    Returns
    -------
    Trace
        Signals ``cpg`` (m, 6, 2), ``network_targets`` (m, 6, 3) rad, ``force_bar`` (m, 6) N,
        ``contact`` and ``predicted`` (m, 6) 0/1 (the controller's measured and predicted contact),
        ``error``, ``k_fast``, ``k_slow``, ``alpha``, ``fp`` (m, 6); with ``params.impedance`` active
        ``stiffness`` (m,), N m/rad on the 18-kg scene.
    """
    check_in_range("walk", "seconds", seconds, 0.02, MAX_SECONDS)
    check_int("walk", "seed", seed, 0)
    sp = replace(sim or SimParams(), mode="free", on_failure="flag")
    rng = np.random.default_rng(seed)
    model = build_model(params, network, masses=sp.masses, dt_s=sp.control_dt_s,
                        contact_threshold_fraction=sp.contact_threshold_fraction, gravity_m_s2=sp.gravity_m_s2,
                        geometry=geometry)
    ctl = Controller(params, model)
    ctl.reset(rng)
    n = int(round(seconds / sp.control_dt_s))
    with Simulator(sp, geometry=geometry) as simulator:
        first = simulator.step()
        policy = ControllerPolicy(ctl, rng, simulator.pose, simulator.geometry)
        every = [Perturbations(perturbations), Snapshots(snapshots_at, sp.control_dt_s, snapshot_view), *hooks]
        if progress:
            every.append(Progress(n, label or "walk"))
        return run(simulator, policy, n, hooks=every, start=first, label=label)


def walks(params: dict, jobs: int | None = None, **walk_kwargs) -> dict:
    """:func:`walk` of each controller of ``params`` (key -> ControllerParams) with the same ``walk_kwargs``
    (``seconds``, ``seed``, ``sim``, ``snapshots_at``, ...), on ``jobs`` worker processes (default: the
    cores; the same traces as one by one). Each walk's label is its key (a tuple's parts joined by ", ").
    Returns key -> Trace."""
    for key, p in params.items():
        check_instance("walks", f"params[{key!r}]", p, ControllerParams)
    if "label" in walk_kwargs:
        raise invalid("walks", "label", walk_kwargs["label"], "left out (each walk is labelled by its key)")
    items = [(p, {**walk_kwargs, "label": walk_label(key)}) for key, p in params.items()]
    return dict(zip(params, run_parallel(_walk_item, items, jobs=jobs)))


def walk_label(key) -> str:
    """The label :func:`walks` gives the walk of ``key``: a tuple's parts joined by ", ", else ``str(key)``."""
    return ", ".join(map(str, key)) if isinstance(key, tuple) else str(key)


def _walk_item(item: tuple) -> Trace:
    params, kwargs = item
    return walk(params, **kwargs)


def summary(trace: Trace) -> dict:
    """What ``medaextra walk --json`` prints: the trace's metrics, the final alpha and joint stiffness
    (None without the stiffness learner), and the contact
    fraction and touch-downs of the controller's measured contact (``F_bar`` above 5 N, as the original
    counted them)."""
    contact = trace["contact"]
    stiffness = float(trace["stiffness"][-1]) if "stiffness" in trace.signals else None
    return {**trace.metrics(), "alpha_final": [round(float(v), 6) for v in trace["alpha"][-1]],
            "contact_fraction": [round(float(v), 4) for v in trace.contact_fraction(contact)],
            "touchdowns": [int(v) for v in trace.touchdowns(contact)], "stiffness_final": stiffness}


TRIPOD_OFFSETS: tuple[float, ...] = (0.0, 0.5, 0.0, 0.5, 0.0, 0.5)
"""Phase offsets of a tripod (RF, RH, LM together; RM, LF, LH half a cycle later), LEGS order."""


def open_loop_walk(traj: JointTrajectory, period_s: float, seconds: float, offsets=TRIPOD_OFFSETS,
                   params: SimParams | None = None, settle_s: float = 0.5, snapshots_at: tuple[float, ...] = (),
                   snapshot_view: str = "perspective", geometry: RobotGeometry | None = None,
                   hooks: tuple = ()) -> Trace:
    """Release the robot on the floor and replay ``traj`` open loop with per-leg phase ``offsets``.

    The robot first stands ``settle_s`` in the pose of phase 0 (each leg at its offset); the walk
    (the returned trace, its clock and its start) begins after that, the phase advancing by
    ``dt / period_s`` per tick. Failures are flagged, not raised. Pictures are taken at the walking
    times ``snapshots_at`` (s); further rollout ``hooks`` (a video's :class:`medaextra.sim.render.Frames`)
    run during the walk.
    """
    p = replace(params or SimParams(), mode="free", on_failure="flag")
    off = np.asarray(offsets, float)
    dt = p.control_dt_s
    with Simulator(p, geometry=geometry, pose=traj.at_leg_phases(off)) as sim:
        run(sim, Hold(), int(round(settle_s / dt)), record=())
        return run(sim, OpenLoopGait(traj, period_s, off), int(round(seconds / dt)),
                   hooks=[Snapshots(snapshots_at, dt, snapshot_view), *hooks])
