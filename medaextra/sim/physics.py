"""Settings of the simulated robot: physics steps, start-up, contact, ground and actuation."""

from __future__ import annotations

from dataclasses import dataclass, field

from medaextra.body.masses import CONTACT_THRESHOLD_FRACTION, MASS_MODELS, MassModel
from medaextra.body.robot import MAX_JOINT_TORQUE_NM, MAX_JOINT_VELOCITY_RAD_S
from medaextra.sim.terrain import Plane, Terrain
from medaextra.validation import check_choice, check_in_range, check_instance, check_int, check_positive, invalid


@dataclass(frozen=True, kw_only=True)
class Actuation:
    """Joint position servo, as CoppeliaSim's built-in P controller of the scene (§2.4).

    ``mode="position"`` (default): the servo commands a joint velocity ``position_rate_per_s * (q* - q)``
    (plus the target's feed-forward velocity when given), clipped to ``max_velocity_rad_s``, with at
    most ``max_torque_nm``. In pybullet's motor this is ``positionGain = position_rate_per_s *
    physics_dt`` with ``velocityGain = 1``.

    ``mode="spring"``: a compliant joint ("spring + implicit damper", chapter 9): an
    explicit spring torque ``spring_nm_per_rad * (q* - q)``, clipped to ``max_torque_nm``, applied at
    every physics substep, plus pybullet's implicit velocity motor tracking the feed-forward velocity
    with at most ``damper_nm`` (an unconditionally stable damper). Both gains are given for the 18 kg
    scene and scale with the robot's mass. The damper's reference velocity is the one passed to
    :meth:`Simulator.step`, or, when none is passed and ``damper_reference="feedforward"``, the change
    of the targets since the previous tick divided by the tick; ``"zero"`` damps towards rest.
    """

    max_torque_nm: float = MAX_JOINT_TORQUE_NM
    max_velocity_rad_s: float = MAX_JOINT_VELOCITY_RAD_S
    position_rate_per_s: float = 50.0  # §2.4: P = 0.1 per 2 ms engine step -> 50 s^-1 x error
    mode: str = "position"
    spring_nm_per_rad: float = 200.0  # design choice for the 18 kg scene (chapter 9 compares the stiff servo)
    damper_nm: float = 2.0  # design choice: velocity-motor force cap on the 18 kg scene
    damper_reference: str = "feedforward"  # tracks the targets' own velocity (chapter 9 compares "zero")

    def __post_init__(self) -> None:
        for name, high in (("max_torque_nm", 1000.0),  # N m; the servos give 30
                           ("max_velocity_rad_s", 100.0),  # rad/s; the servos give 8.7 (500 deg/s)
                           ("position_rate_per_s", 1e4),  # 1/s; above 1/dt the servo overshoots every step
                           ("spring_nm_per_rad", 1e5),  # N m/rad; 200 by default, 1e5 is a rigid joint
                           ("damper_nm", 1000.0)):  # N m; 2 by default
            check_in_range("Actuation", name, getattr(self, name), 0.0, high, low_open=True)
        check_choice("Actuation", "mode", self.mode, ("position", "spring"))
        check_choice("Actuation", "damper_reference", self.damper_reference, ("feedforward", "zero"))


@dataclass(frozen=True, kw_only=True)
class SimParams:
    """Physics, contact and start-up settings.

    Attributes
    ----------
    physics_dt_s : float
        Fixed physics step, s (§2.1: 2 ms).
    substeps : int
        Physics steps per control tick (§2.1: 5, so a tick is 10 ms).
    solver_iterations : int
        Bullet constraint-solver iterations per physics step.
    mode : ``"held"`` or ``"free"``
    held_height_m : float
        Height of the body axis above the floor in ``held`` mode, m.
    release_clearance_m : float
        Gap between the lowest foot and the floor at release in ``free`` mode, m.
    masses : str or MassModel
        A mass model name (:data:`medaextra.body.masses.MASS_MODELS`) or a model of one's own (for
        instance ``dataclasses.replace(THESIS_SCENE_MASSES, foot_kg=(0.2, 0.2, 0.2))``).
    foot_friction : float
        Lateral friction coefficient of the feet (and every other link); Bullet multiplies it with the
        terrain's (§2.4: 0.5 x 1.0 gives the scene's 0.5).
    foot_stiffness_n_m, foot_damping_n_s_m : float
        Compliant foot contacts: the feet's contact stiffness (N/m) and damping (N s/m) in Bullet's soft
        contact model (``changeDynamics(contactStiffness=..., contactDamping=...)``). Both 0 (the
        default): Bullet's rigid contact, as in the thesis's scene; both positive: a foot sinks in
        slightly and its load rises and falls smoothly.
    terrain : Terrain
        The ground (:mod:`medaextra.sim.terrain`; default the thesis's level floor).
    contact_threshold_fraction : float
        A foot counts as in contact when its normal force exceeds this fraction of the robot's
        weight (the original's 5 N on 18.02 kg: 0.0283).
    on_failure : ``"raise"`` or ``"flag"``
    """

    physics_dt_s: float = 0.002  # §2.1: 2 ms engine step
    substeps: int = 5  # §2.1: one 10 ms simulation step = 5 Bullet substeps
    solver_iterations: int = 30  # chosen in chapter 3: walk within ~2 % of 50-100 iterations, >= 10x real time
    gravity_m_s2: float = 9.81
    mode: str = "held"
    held_height_m: float = 0.6
    release_clearance_m: float = 0.002
    masses: str | MassModel = "thesis"
    foot_friction: float = 0.5  # §2.4: feet and tibiae 0.5
    foot_stiffness_n_m: float = 0.0  # rigid contact, as in the thesis's scene
    foot_damping_n_s_m: float = 0.0
    terrain: Terrain = field(default_factory=Plane)
    contact_threshold_fraction: float = CONTACT_THRESHOLD_FRACTION
    on_failure: str = "raise"
    actuation: Actuation = field(default_factory=Actuation)

    def __post_init__(self) -> None:
        owner = "SimParams"
        check_in_range(owner, "physics_dt_s", self.physics_dt_s, 1e-5, 0.05)
        check_int(owner, "substeps", self.substeps, 1, 1000)
        check_int(owner, "solver_iterations", self.solver_iterations, 1, 10_000)
        check_in_range(owner, "gravity_m_s2", self.gravity_m_s2, 0.1, 100.0)  # down, as on Earth (9.81)
        check_choice(owner, "mode", self.mode, ("held", "free"))
        check_choice(owner, "on_failure", self.on_failure, ("raise", "flag"))
        if not isinstance(self.masses, MassModel):
            check_choice(owner, "masses", self.masses, tuple(MASS_MODELS))
        check_in_range(owner, "held_height_m", self.held_height_m, 0.05, 10.0)
        check_in_range(owner, "foot_friction", self.foot_friction, 0.0, 10.0, low_open=True)  # rubber on concrete ~1
        # of the robot's weight; a threshold above the whole weight never sees a contact
        check_in_range(owner, "contact_threshold_fraction", self.contact_threshold_fraction, 0.0, 1.0, low_open=True)
        check_in_range(owner, "foot_stiffness_n_m", self.foot_stiffness_n_m, 0.0, 1e9)
        check_in_range(owner, "foot_damping_n_s_m", self.foot_damping_n_s_m, 0.0, 1e7)
        if (self.foot_stiffness_n_m > 0) != (self.foot_damping_n_s_m > 0):
            raise invalid(owner, "foot_damping_n_s_m", self.foot_damping_n_s_m,
                          f"positive together with foot_stiffness_n_m ({self.foot_stiffness_n_m}), or both 0")
        check_instance(owner, "terrain", self.terrain, Terrain)
        check_in_range(owner, "release_clearance_m", self.release_clearance_m, 0.0, 1.0)
        check_instance(owner, "actuation", self.actuation, Actuation)

    @property
    def control_dt_s(self) -> float:
        """Duration of one control tick, s."""
        return self.physics_dt_s * self.substeps
