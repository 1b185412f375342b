"""Checks that the simulated robot is what the book says it is (``medaextra robot check``).

* :func:`ik_against_pybullet` - the package's IK, applied in pybullet, puts pybullet's own foot
  links on the targets.
* :func:`standing` - the robot released on the floor in the start pose: height, foot loads and
  the static joint torques against the 30 N m actuator limit, per mass model (:func:`standing_table`).
* :func:`replay` - joint trajectories played open loop on the held robot; how far the feet stray
  (:func:`replay_table`).
* :func:`servo_step` - one joint's step response (:func:`step_remaining`).
* :func:`solver_study` - the open-loop walk and the standing robot at several solver settings.
* :func:`model_numbers` - the model's constants that chapter 3 quotes (masses, poses, servo, physics).
* :func:`robot_check` - all of them and the speed benchmark
  (:func:`medaextra.experiments.benchmarks.benchmark`), as ``medaextra robot check`` prints them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from medaextra.body import trajectories
from medaextra.body.kinematics import STANDING_DEPTH_M, forward, inverse, start_pose
from medaextra.body.masses import MASS_MODELS
from medaextra.body.robot import BODY_LENGTH_M, RobotGeometry
from medaextra.body.trajectories import JointTrajectory, metric_trajectories
from medaextra.body.urdf import body_inertia
from medaextra.control.cpg import period
from medaextra.data.footloops import analyse_recording
from medaextra.experiments.benchmarks import benchmark
from medaextra.experiments.walk import open_loop_walk
from medaextra.legs import LEGS
from medaextra.sim.frames import world_to_body
from medaextra.sim.physics import SimParams
from medaextra.sim.rollout import Hold, Playback, run
from medaextra.sim.trace import Trace
from medaextra.sim.world import Simulator
from medaextra.validation import check_int


def random_reachable_targets(n: int, rng: np.random.Generator, geometry: RobotGeometry | None = None,
                             margin_rad: float = 0.02) -> np.ndarray:
    """``n`` foot targets per leg, shape (n, 6, 3), m: FK of joint angles drawn uniformly inside the
    limits (``margin_rad`` inside each limit; FTi at most -``margin_rad``, away from full stretch),
    keeping only poses whose foot lies at least 2 cm outward of the TC joint (the IK's domain; a
    foot folded under the body has its TC angle undefined)."""
    geo = geometry or RobotGeometry()
    lim = geo.joint_limits
    lo = lim[..., 0] + margin_rad
    hi = np.minimum(lim[..., 1] - margin_rad, np.where(np.arange(3) == 2, -margin_rad, np.inf))
    lengths = geo.leg_lengths_m
    out = np.empty((n, 6, 3))
    for i in range(6):
        got = 0
        while got < n:
            q = rng.uniform(lo[i], hi[i], size=(2 * n, 3))
            r = lengths[i, 0] + lengths[i, 1] * np.cos(q[:, 1]) + lengths[i, 2] * np.cos(q[:, 1] + q[:, 2])
            q = q[r > 0.02][: n - got]
            full = np.zeros((len(q), 6, 3))
            full[:, i] = q
            out[got:got + len(q), i] = forward(full, geo)[:, i]
            got += len(q)
    return out


def ik_against_pybullet(n: int = 200, seed: int = 0, geometry: RobotGeometry | None = None) -> dict:
    """Max distance between targets and (a) the package FK of the IK solution, (b) pybullet's foot links.

    Returns
    -------
    dict with ``package_max_error_m`` and ``pybullet_max_error_m``.
    """
    geo = geometry or RobotGeometry()
    targets = random_reachable_targets(n, np.random.default_rng(seed), geo)
    sol = inverse(targets, geo)
    pkg = float(np.linalg.norm(forward(sol.angles, geo) - targets, axis=-1).max())
    worst = 0.0
    with Simulator(SimParams(mode="held"), geometry=geo) as sim:
        for k in range(n):
            sim.set_joint_angles(sol.angles[k])
            pos, quat = sim.base_pose()
            feet = world_to_body(sim.feet_world(), pos, quat)
            worst = max(worst, float(np.linalg.norm(feet - targets[k], axis=-1).max()))
    return {"package_max_error_m": pkg, "pybullet_max_error_m": worst, "n_targets": n}


@dataclass(frozen=True)
class Standing:
    """The robot standing in the start pose after ``seconds`` on the floor.

    Attributes
    ----------
    masses : str
    body_height_m : float (body axis above the floor, mean over the last 0.5 s)
    foot_force_n : array, shape (6,), N (mean over the last 0.5 s)
    load_share : float (sum of foot forces / weight)
    torque_nm : array, shape (6, 3), N m (mean |torque| over the last 0.5 s)
    max_torque_nm : float
    roll_pitch_deg : array, shape (2,)
    drift_m : float (horizontal body displacement)
    """
    masses: str
    body_height_m: float
    foot_force_n: np.ndarray
    load_share: float
    torque_nm: np.ndarray
    max_torque_nm: float
    roll_pitch_deg: np.ndarray
    drift_m: float


def standing(masses: str = "thesis", seconds: float = 3.0, params: SimParams | None = None) -> Standing:
    """Release the robot on the floor in the start pose and hold the pose for ``seconds``."""
    p = replace(params or SimParams(), mode="free", masses=masses)
    with Simulator(p) as sim:
        first = sim.step()
        tr = run(sim, Hold(), int(round(seconds / p.control_dt_s)), record=("tau", "foot_force", "base_pos", "rpy"),
                 start=first)
    last = slice(-max(1, int(round(0.5 / p.control_dt_s))), None)
    ff = np.mean(tr.foot_force[last], axis=0)
    t = np.mean(np.abs(tr.tau[last]), axis=0)
    return Standing(masses=masses, body_height_m=float(np.mean(tr.base_pos[last, 2])), foot_force_n=ff,
                    load_share=float(ff.sum() / tr.weight_n), torque_nm=t, max_torque_nm=float(t.max()),
                    roll_pitch_deg=np.mean(np.degrees(tr.rpy[last, :2]), axis=0),
                    drift_m=float(np.linalg.norm(tr.base_pos[-1, :2] - first.base_pos[:2])))


def standing_table(standings: list[Standing]) -> pd.DataFrame:
    """The standing robots side by side, one column per mass model: body height (m), the largest static
    joint torque (N m), the share of the weight the feet carry, roll and pitch (deg) and each foot's
    load (N)."""
    return pd.DataFrame({
        s.masses: {"body height [m]": s.body_height_m, "max |torque| [N m]": s.max_torque_nm,
                   "weight carried by the feet": s.load_share, "roll [deg]": s.roll_pitch_deg[0],
                   "pitch [deg]": s.roll_pitch_deg[1],
                   **{f"{leg} load [N]": f for leg, f in zip(LEGS, s.foot_force_n)}}
        for s in standings
    })


def standing_numbers(standings: list[Standing], torque_limit_nm: float) -> dict:
    """What chapter 3 says of the standing robots (``standings``: the thesis masses first, then the
    insect masses): ``tau_thesis`` and ``tau_insect`` (the largest static joint torque, N m),
    ``insect_torque_ratio`` (``torque_limit_nm`` over the insect masses' largest torque) and ``mid_share``
    (the share of the thesis robot's foot loads on its two mid legs)."""
    thesis, insect = standings
    force = thesis.foot_force_n
    return {"tau_thesis": thesis.max_torque_nm, "tau_insect": insect.max_torque_nm,
            "insect_torque_ratio": torque_limit_nm / insect.max_torque_nm,
            "mid_share": (force[1] + force[4]) / force.sum()}


@dataclass(frozen=True)
class Replay:
    """Open-loop replay of a joint trajectory on the held robot, over the measured cycles.

    Attributes
    ----------
    trace : Trace
        The measured cycles (``targets``: the commanded angles, ``feet``: the feet, body frame).
    period_s : float
    target_feet : array, shape (m, 6, 3), m, body frame
        Forward kinematics of the commanded angles.
    error_mm : array, shape (m, 6)
        Distance of each foot from where the commanded angles put it, mm.
    """

    trace: Trace
    period_s: float
    target_feet: np.ndarray
    error_mm: np.ndarray

    @property
    def rmse_mm(self) -> np.ndarray:
        """RMS foot error per leg, shape (6,), mm."""
        return np.sqrt((self.error_mm**2).mean(axis=0))

    @property
    def max_mm(self) -> np.ndarray:
        """Largest foot error per leg, shape (6,), mm."""
        return self.error_mm.max(axis=0)


def replay(traj: JointTrajectory, period_s: float, cycles: int = 3, settle_cycles: int = 1,
           params: SimParams | None = None, feed_forward: bool = False) -> Replay:
    """Play ``traj`` at ``period_s`` per cycle on the held robot; compare feet with the targets.

    Targets are sampled at every control tick by periodic interpolation of the trajectory. The
    error is measured over the ``cycles`` after ``settle_cycles`` and is the distance between the
    foot and the FK of the *commanded* angles at the same tick (so servo lag shows as error).
    """
    p = replace(params or SimParams(), mode="held")
    dt = p.control_dt_s
    n_settle = int(round(settle_cycles * period_s / dt))
    n = int(round(cycles * period_s / dt))
    full = traj.at_phase(np.arange(n_settle + n + 1) * dt / period_s)  # from t = 0: the gradient needs it
    targets = full[1:]
    vel = np.gradient(full, dt, axis=0)[1:] if feed_forward else None
    with Simulator(p, pose=traj.angles[0]) as sim:
        run(sim, Playback(targets[:n_settle], None if vel is None else vel[:n_settle]), n_settle, record=())
        tr = run(sim, Playback(targets[n_settle:], None if vel is None else vel[n_settle:]), n, record=("q", "feet"))
    tgt_feet = forward(tr.targets, sim.geometry)
    return Replay(trace=tr, period_s=period_s, target_feet=tgt_feet,
                  error_mm=np.linalg.norm(tr.feet - tgt_feet, axis=-1) * 1000.0)


def replay_table(replays: dict[str, dict[float, Replay]]) -> pd.DataFrame:
    """RMS foot error of the right legs (mm) per replay, one row per (preset, cycle duration) of
    ``replays`` (preset -> {period_s: Replay}), in their order."""
    rows = {(name, f"{per:.3f} s"): dict(zip([f"{leg} RMSE [mm]" for leg in LEGS[:3]], r.rmse_mm[:3]))
            for name, by_period in replays.items() for per, r in by_period.items()}
    return pd.DataFrame(rows).T


def servo_step(step_rad: float = 0.6, seconds: float = 0.3, joint: tuple[int, int] = (1, 0),
               params: SimParams | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Step response of one joint of the held robot (default RM TC) to a target jump of ``step_rad``.

    Returns
    -------
    t : array, shape (m,), s
    q : array, shape (m,), rad (relative to the start angle)
    qd : array, shape (m,), rad/s
    """
    p = replace(params or SimParams(), mode="held")
    leg, j = joint
    with Simulator(p) as sim:
        q0 = sim.pose[leg, j]
        target = sim.pose.copy()
        target[leg, j] += step_rad
        tr = run(sim, Playback(target), int(round(seconds / p.control_dt_s)), record=("q", "qd"))
    return tr.t, tr.q[:, leg, j] - q0, tr.qd[:, leg, j]


def step_remaining(t: np.ndarray, q: np.ndarray, step_rad: float, at_s: float) -> float:
    """The share of a step (``q`` of :func:`servo_step` against its times ``t``) still to go at ``at_s``
    seconds: 1 at the start, 0 once the joint is there."""
    return float(1 - q[t >= at_s - 1e-9][0] / step_rad)


def solver_study(traj: JointTrajectory, settings: list[tuple[int, float]], period_s: float = 0.8,
                 seconds: float = 6.0, masses: str = "thesis") -> pd.DataFrame:
    """The open-loop tripod walk and the standing robot at several (solver iterations, physics dt).

    Each setting keeps a 10 ms control tick (``substeps = 0.01 / dt``). Returns one row per setting, in
    the order given: ``solver_iterations``, ``physics_dt_ms``, forward distance (``forward_m``), final
    yaw (``yaw_deg``), mean contact fraction, standing height, the largest static torque, the closed
    loop's real-time factor (:func:`~medaextra.experiments.benchmarks.benchmark`) and whether the walk
    fell.
    """
    rows = []
    for iterations, dt in settings:
        sub = int(round(0.01 / dt))
        p = SimParams(solver_iterations=iterations, physics_dt_s=dt, substeps=sub, masses=masses)
        w = open_loop_walk(traj, period_s, seconds, params=p)
        st = standing(masses, seconds=1.5, params=p)
        bench = benchmark(ticks=300, repeats=2, params=p)
        rows.append({"solver_iterations": iterations, "physics_dt_ms": dt * 1000, "forward_m": w.forward_m,
                     "yaw_deg": float(np.degrees(w.rpy[-1, 2])), "contact_fraction": float(w.contact.mean()),
                     "standing_height_m": st.body_height_m, "max_static_torque_nm": st.max_torque_nm,
                     "real_time_factor": bench["real_time_factor_closed_loop"], "fell": w.failure is not None})
    return pd.DataFrame(rows)


def solver_setting(study: pd.DataFrame, params: SimParams) -> pd.Series:
    """The row of a :func:`solver_study` at the solver iterations and physics step of ``params``.

    Raises
    ------
    ValueError
        The study has no such row; the message names the setting.
    """
    row = study[(study.solver_iterations == params.solver_iterations)
                & (study.physics_dt_ms == params.physics_dt_s * 1000)]
    if row.empty:
        raise ValueError(f"solver_setting: the study has no row at {params.solver_iterations} iterations and "
                         f"{params.physics_dt_s * 1000:g} ms")
    return row.iloc[0]


def model_numbers(geometry: RobotGeometry | None = None, params: SimParams | None = None) -> dict:
    """The robot model's constants, as chapter 3 quotes them, one record (floats, and arrays per segment).

    Keys: ``com_ahead_mm`` (the body's centre of mass ahead of the abdomen centre, thesis masses),
    ``thesis_kg`` / ``insect_kg`` (total masses), ``feet_share`` (the thesis masses' share in the feet),
    ``torque_limit`` (N m); the scene's initial pose per segment (fore, mid, hind): ``init_tc``,
    ``init_ctr``, ``init_fti`` (deg) and ``init_depths`` (foot depth below the body axis, m); the start
    pose's ``start_ctr`` (deg), ``start_depth`` (m) and ``clearance_mm`` (release height above the floor);
    the servo: ``servo_rate`` (s⁻¹), ``servo_vmax`` (rad/s), ``servo_vmax_deg`` (deg/s), ``position_gain``
    (pybullet's positionGain), ``servo_tau_ms`` (its time constant); physics: ``physics_dt_ms``,
    ``substeps``, ``tick_ms``, ``solver_default`` (iterations); the thesis recording (§2.2, §2.5):
    ``path_speed`` (m/s), ``n_control``, ``record_ms``, ``n_target``; ``body_length_mm``.
    """
    geo, p = geometry or RobotGeometry(), params or SimParams()
    act, init = p.actuation, np.degrees(geo.initial_pose[:3])
    thesis, insect = MASS_MODELS["thesis"], MASS_MODELS["insect"]
    return {
        "com_ahead_mm": body_inertia(geo, thesis).com_m[0] * 1e3, "thesis_kg": thesis.total_kg,
        "insect_kg": insect.total_kg, "feet_share": thesis.feet_fraction, "torque_limit": act.max_torque_nm,
        "init_tc": init[:, 0], "init_ctr": init[:, 1], "init_fti": init[:, 2],
        "init_depths": -forward(geo.initial_pose, geo)[:3, 2], "start_ctr": np.degrees(start_pose(geo)[:3, 1]),
        "start_depth": STANDING_DEPTH_M, "clearance_mm": p.release_clearance_m * 1e3,
        "servo_rate": act.position_rate_per_s, "servo_vmax": act.max_velocity_rad_s,
        "servo_vmax_deg": np.degrees(act.max_velocity_rad_s), "position_gain": act.position_rate_per_s * p.physics_dt_s,
        "servo_tau_ms": 1e3 / act.position_rate_per_s, "physics_dt_ms": p.physics_dt_s * 1e3, "substeps": p.substeps,
        "tick_ms": p.control_dt_s * 1e3, "solver_default": p.solver_iterations,
        "path_speed": trajectories.PATH_SPEED_M_S, "n_control": trajectories.N_CONTROL,
        "record_ms": trajectories.RECORD_DT_S * 1e3, "n_target": trajectories.N_TARGET,
        "body_length_mm": BODY_LENGTH_M * 1e3,
    }


def solver_numbers(study: pd.DataFrame, params: SimParams) -> dict:
    """The setting of ``params`` in a :func:`solver_study` against the study's first row, the reference:
    ``solver_default_rtf`` (its closed loop's real-time factor), ``solver_walk_dev`` (|its walk distance /
    the reference's - 1|) and ``solver_ref`` (the reference setting, as text)."""
    ref, here = study.iloc[0], solver_setting(study, params)
    return {"solver_default_rtf": here.real_time_factor, "solver_walk_dev": abs(here.forward_m / ref.forward_m - 1),
            "solver_ref": f"{int(ref.solver_iterations)} iterations at {ref.physics_dt_ms:g} ms"}


def leg_dict(values: np.ndarray, digits: int = 3) -> dict[str, float]:
    """Per-leg values as a {leg: value} dict in LEGS order."""
    return {leg: round(float(v), digits) for leg, v in zip(LEGS, values)}


def robot_check(n_targets: int = 200, seed: int = 0, replay_cycles: int = 3, bench_ticks: int = 1000,
                kiel_dir=None) -> dict:
    """Everything ``medaextra robot check`` prints, as one dict (JSON-ready).

    The replay uses the corrected joint trajectories of the Kiel recording (``kiel_dir``, default
    the configured one) at the CPG's period at MI 0.1 (44.68 ticks of 10 ms).
    """
    check_int("robot_check", "n_targets", n_targets, 1, 100_000)
    check_int("robot_check", "bench_ticks", bench_ticks, 10, 1_000_000)
    check_int("robot_check", "replay_cycles", replay_cycles, 1, 100)
    ik = ik_against_pybullet(n_targets, seed)
    stands = {name: standing(name) for name in MASS_MODELS}
    default = SimParams().masses
    rec = analyse_recording(kiel_dir)
    traj = metric_trajectories(rec.loops)
    period_s = period(0.1) * SimParams().control_dt_s
    rp = replay(traj, period_s, cycles=replay_cycles)
    bench = benchmark(ticks=bench_ticks)
    return {
        "ik_fk_max_error_m": ik["pybullet_max_error_m"],
        "ik_fk_package_max_error_m": ik["package_max_error_m"],
        "standing_height_m": round(stands[default].body_height_m, 5),
        "mass_model": default,
        "static_torque_nm": {name: round(s.max_torque_nm, 4) for name, s in stands.items()},
        "torque_limit_nm": SimParams().actuation.max_torque_nm,
        "replay_period_s": round(period_s, 4),
        "replay_foot_error_mm": leg_dict(rp.rmse_mm, 2),
        "replay_foot_max_error_mm": leg_dict(rp.max_mm, 2),
        "steps_per_s_closed_loop": round(bench["steps_per_s_closed_loop"], 1),
        "steps_per_s_bare": round(bench["steps_per_s_bare"], 1),
        "ratio": round(bench["ratio"], 3),
        "real_time_factor_closed_loop": round(bench["real_time_factor_closed_loop"], 2),
        "source": rec.source,
    }
