"""The thesis's MI experiment.

:func:`mi_sweep` - the thesis's MI experiment (thesis §4.3.1, §5.1.1): the robot held in the air, each leg
driven open loop by its CPG through its premotor network, at several MI values.

Phase matching. The tracking error compares the foot with the target loop *at the phase the network
associates with the CPG's current state*: the CPG angle is located between the angles of the
network's centres, and centre ``k`` stands for target sample ``k`` (phase ``k / N``). A time-based
comparison would instead charge every network for the period change itself (a network that plays
its loop perfectly but faster would look wrong); the angle-based phase asks whether the foot is
where the network means it to be.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from medaextra.body.kinematics import forward
from medaextra.body.robot import RobotGeometry
from medaextra.body.trajectories import JointTrajectory, metric_trajectories, thesis_trajectories
from medaextra.control.cpg import MIN_OSCILLATING_MI, CPGParams, limit_cycle, so2_step
from medaextra.control.networks import ONLINE_KERNELS, online_denominators
from medaextra.control.premotor import (
    PremotorNetwork,
    Training,
    centre_phase,
    train,
)
from medaextra.control.rbf import THESIS_WINDOW
from medaextra.data.footloops import analyse_recording
from medaextra.legs import LEGS
from medaextra.paths import atomic_target
from medaextra.sim.physics import SimParams
from medaextra.sim.rollout import Command, run
from medaextra.sim.trace import Trace
from medaextra.sim.world import Simulator
from medaextra.validation import (
    MAX_SECONDS,
    check_bool,
    check_choice,
    check_in_range,
    check_instance,
    check_int,
    check_non_negative,
    invalid,
    is_real,
)

THESIS_MI_VALUES: tuple[float, ...] = (0.05, 0.10, 0.15, 0.20, 0.25, 0.30)  # thesis §4.3.1: 0.05 .. 0.3 by 0.05


PRESETS: tuple[str, ...] = ("thesis", "corrected")


@dataclass(frozen=True, kw_only=True)
class SweepParams:
    """The MI experiment.

    Attributes
    ----------
    preset : ``"thesis"`` or ``"corrected"``
        ``thesis``: thesis trajectories, centres on window 8 of the training MI's run, delta-rule
        weights, kept for every MI, CPGs started at (0, 0) as online (bug 5). ``corrected``: metric
        trajectories, centres re-placed uniformly over one period of each MI and the closed form
        retrained there, CPGs started on their limit cycle at a phase drawn from the seed.
    mi_values : tuple of float
    seconds : float
        Simulated time per MI (thesis §4.3.1: 10 s).
    settle_s : float
        Initial time left out of the error statistics (start-up from the initial CPG state).
    training_mi : float
        MI the networks were trained at (§3.1: 0.1).
    replace_centers : bool or None
        Re-place (and retrain) the centres at each MI; default by preset (thesis False, corrected True).
    online_kernel : ``"trained"`` or ``"sigma"``
        Evaluate the networks with the kernel they were trained with (default, as the thesis
        describes), or with the original's online widths ``exp(-d^2 / sigma_leg)`` (bug 2), as its MI
        sweep ran.
    sim : SimParams
        Physics; the mode is forced to ``held``.
    """
    preset: str = "thesis"
    mi_values: tuple[float, ...] = THESIS_MI_VALUES
    seconds: float = 10.0  # thesis §4.3.1
    settle_s: float = 2.0
    training_mi: float = 0.1  # §3.1
    replace_centers: bool | None = None
    online_kernel: str = "trained"
    sim: SimParams = field(default_factory=SimParams)

    def __post_init__(self) -> None:
        owner = "SweepParams"
        check_choice(owner, "preset", self.preset, PRESETS)
        if not isinstance(self.mi_values, tuple) or not self.mi_values or len(self.mi_values) > 100:
            raise invalid(owner, "mi_values", self.mi_values, "a tuple of 1 to 100 MI values")
        allowed = f"MI in ({MIN_OSCILLATING_MI}, 1] (the CPG does not oscillate at or below {MIN_OSCILLATING_MI})"
        for name, values in (("mi_values", self.mi_values), ("training_mi", (self.training_mi,))):
            for mi in values:
                if not is_real(mi) or not np.isfinite(mi) or not MIN_OSCILLATING_MI < mi <= 1.0:
                    raise invalid(owner, name, mi, allowed)
        check_in_range(owner, "seconds", self.seconds, 0.01, MAX_SECONDS)
        check_non_negative(owner, "settle_s", self.settle_s)
        if not self.seconds > self.settle_s:
            raise invalid(owner, "seconds", self.seconds, f"> settle_s ({self.settle_s})")
        if self.replace_centers is not None:
            check_bool(owner, "replace_centers", self.replace_centers)
        check_choice(owner, "online_kernel", self.online_kernel, ONLINE_KERNELS)
        check_instance(owner, "sim", self.sim, SimParams)

    @property
    def replaces_centers(self) -> bool:
        return self.preset == "corrected" if self.replace_centers is None else bool(self.replace_centers)


@dataclass(frozen=True)
class SweepRun:
    """One MI of the sweep: its trace and the foot error against the target loop (legs in LEGS order).

    Attributes
    ----------
    mi : float
    trace : Trace
        The held robot's rollout: signals ``cpg`` (m, 6, 2) and ``network_targets`` (m, 6, 3) rad
        (before clipping to the joint limits; ``trace.targets`` after), the joint angles ``q`` and the
        feet (body frame).
    phase : array, shape (m, 6)
        Target phase the network associates with the CPG state (cycles).
    target_feet : array, shape (m, 6, 3), m, body frame
        The target loop at that phase.
    error_mm : array, shape (m, 6)
        Distance of the foot from the target loop at the network's phase, mm.
    command_error_mm : array, shape (m, 6)
        The same for the foot the commanded angles would give (forward kinematics of the network's
        output): the network's own share of the error, without the servo's lag.
    period_s : float (free CPG period at this MI)
    settle_ticks : int
    """

    mi: float
    trace: Trace
    phase: np.ndarray
    target_feet: np.ndarray
    error_mm: np.ndarray
    command_error_mm: np.ndarray
    period_s: float
    settle_ticks: int

    @property
    def rmse_mm(self) -> np.ndarray:
        """Per-leg RMS tracking error after the settling time, shape (6,)."""
        e = self.error_mm[self.settle_ticks:]
        return np.sqrt((e**2).mean(axis=0))

    @property
    def command_rmse_mm(self) -> np.ndarray:
        """Per-leg RMS error of the commanded foot after the settling time, shape (6,)."""
        e = self.command_error_mm[self.settle_ticks:]
        return np.sqrt((e**2).mean(axis=0))


@dataclass(frozen=True)
class Sweep:
    """All MI values of one sweep."""
    params: SweepParams
    runs: list[SweepRun]
    wall_s: float

    def summary(self) -> list[dict]:
        """``{mi, leg, rmse_mm, period_s}`` per MI and leg (what ``medaextra mi-sweep --json`` prints)."""
        return [{"mi": r.mi, "leg": leg, "rmse_mm": round(float(r.rmse_mm[i]), 3), "period_s": round(r.period_s, 4),
                 "command_rmse_mm": round(float(r.command_rmse_mm[i]), 3)}
                for r in self.runs for i, leg in enumerate(LEGS)]

    def median_mm(self, k: int) -> float:
        """Median foot error of the right legs after the settling time at the ``k``-th MI of the sweep, mm."""
        r = self.runs[k]
        return float(np.median(r.error_mm[r.settle_ticks:, :3]))

    def rms_mm(self, k: int, kind: str = "foot") -> float:
        """RMS error at the ``k``-th MI of the sweep, mean of the right legs, mm: of the foot
        (``kind="foot"``, :attr:`SweepRun.rmse_mm`) or of the foot the commanded angles would give
        (``"command"``, :attr:`SweepRun.command_rmse_mm`)."""
        check_choice("Sweep.rms_mm", "kind", kind, ("foot", "command"))
        r = self.runs[k]
        return float((r.command_rmse_mm if kind == "command" else r.rmse_mm)[:3].mean())

    def index_of(self, mi: float) -> int:
        """The position of MI ``mi`` among the sweep's runs.

        Raises
        ------
        ValueError
            The sweep did not run that MI; the message lists the MI values it ran.
        """
        mis = [r.mi for r in self.runs]
        if mi not in mis:
            raise invalid("Sweep.index_of", "mi", mi, f"one of {mis}")
        return mis.index(mi)

    def to_frame(self) -> pd.DataFrame:
        """Tidy records: one row per MI, tick and leg."""
        frames = []
        for r in self.runs:
            tr = r.trace
            m = len(tr.t)
            d = {"mi": np.repeat(r.mi, m * 6), "tick": np.repeat(np.arange(m), 6), "t": np.repeat(tr.t, 6),
                 "leg": np.tile(LEGS, m), "phase": r.phase.ravel(), "o1": tr["cpg"][..., 0].ravel(),
                 "o2": tr["cpg"][..., 1].ravel(), "error_mm": r.error_mm.ravel(),
                 "command_error_mm": r.command_error_mm.ravel(),
                 "settled": np.repeat(np.arange(m) >= r.settle_ticks, 6)}
            for k, ax in enumerate("xyz"):
                d[f"target_{ax}"] = r.target_feet[..., k].ravel()
                d[f"foot_{ax}"] = tr.feet[..., k].ravel()
            for j, joint in enumerate(("tc", "ctr", "fti")):
                d[f"{joint}_target"] = tr["network_targets"][..., j].ravel()
                d[f"{joint}"] = tr.q[..., j].ravel()
            frames.append(pd.DataFrame(d))
        return pd.concat(frames, ignore_index=True)

    def to_csv(self, path, overwrite: bool = True) -> None:
        """Write :meth:`to_frame` to ``path`` atomically (an existing file only with ``overwrite``)."""
        with atomic_target(path, overwrite) as tmp:
            self.to_frame().to_csv(tmp, index=False)


def network_phase(o: np.ndarray, centers: np.ndarray) -> np.ndarray:
    """Target phase (cycles) of CPG states ``o`` (..., 6, 2) for ``centers`` (6, N, 2); see
    :func:`medaextra.control.premotor.centre_phase`."""
    return centre_phase(o, centers)


def _network_for(params: SweepParams, mi: float, traj: JointTrajectory, base: Training) -> PremotorNetwork:
    if not params.replaces_centers or mi == params.training_mi and params.preset == "corrected":
        return base.delta if params.preset == "thesis" else base.closed
    tr = train(traj, centers="uniform", mi=mi, preset=params.preset)
    return tr.closed


class OpenLoopCPG:
    """The MI experiment's policy: each leg's CPG steps without feedback and drives its premotor network.

    Parameters
    ----------
    o : array, shape (6, 2)
        Initial CPG outputs.
    cpg : CPGParams
    network : PremotorNetwork
    denominators : array, shape (6,), optional
        The original's online kernel widths (``online_kernel="sigma"``).
    limits : array, shape (6, 3, 2), rad
        Joint limits the targets are clipped to (the joints cannot pass them anyway).
    """

    def __init__(self, o: np.ndarray, cpg: CPGParams, network: PremotorNetwork, denominators, limits: np.ndarray):
        self.o = np.asarray(o, float)
        self.cpg = cpg
        self.network = network
        self.denominators = denominators
        self.lo, self.hi = limits[..., 0], limits[..., 1]
        self._signals: dict = {}

    def act(self, k: int, t: float, obs) -> Command:
        self.o, _ = so2_step(self.o, self.cpg)
        target = self.network.predict(self.o, self.denominators)[:, :3]
        self._signals = {"cpg": self.o, "network_targets": target}
        return Command(np.clip(target, self.lo, self.hi))

    def signals(self) -> dict:
        return self._signals


def mi_sweep(params: SweepParams | None = None, seed: int = 0, recording=None,
             geometry: RobotGeometry | None = None) -> Sweep:
    """Run the held robot under open-loop CPG -> premotor network control at each MI.

    Per tick and leg: one CPG step (no feedback), the network's joint outputs sent as position
    targets, the robot stepped one 10 ms tick, the foot compared with the target loop at the
    network's phase (module docstring). ``geometry`` (default: the thesis's robot) shapes the
    trajectories the networks learn, the joint limits and the simulated robot.
    """
    p = params or SweepParams()
    check_int("mi_sweep", "seed", seed, 0)
    geo = geometry or RobotGeometry()
    rng = np.random.default_rng(seed)
    rec = recording or analyse_recording()
    if p.preset == "thesis":
        traj, _ = thesis_trajectories(rec.thesis_loops, geo)
        base = train(traj, centers="thesis", window=THESIS_WINDOW, mi=p.training_mi, preset="thesis")
    else:
        traj = metric_trajectories(rec.loops, geo)
        base = train(traj, centers="uniform", mi=p.training_mi, preset="corrected")
    sim_params = replace(p.sim, mode="held")
    dt = sim_params.control_dt_s
    n = int(round(p.seconds / dt))
    settle = int(round(p.settle_s / dt))
    start_phase = rng.uniform(0.0, 1.0, size=6)
    denominators = online_denominators(p.online_kernel)
    limits = geo.joint_limits
    t0 = time.perf_counter()
    runs = []
    for mi in p.mi_values:
        net = _network_for(p, mi, traj, base)
        orbit, per, _ = limit_cycle(mi)
        if p.preset == "thesis":
            o = np.zeros((6, 2))  # §6 bug 5: all online CPGs start at (0, 0)
        else:
            o = orbit[(start_phase * per).astype(int) + 1]
        first = net.predict(o, denominators)[:, :3]
        with Simulator(sim_params, geometry=geo, pose=np.clip(first, limits[..., 0], limits[..., 1])) as sim:
            tr = run(sim, OpenLoopCPG(o, CPGParams(mi=mi), net, denominators, limits), n, record=("q", "feet"),
                     label=f"MI {mi:g}")
        phase = network_phase(tr["cpg"], net.centers)
        tgt_feet = traj.feet_at_leg_phases(phase)
        runs.append(SweepRun(mi=mi, trace=tr, phase=phase, target_feet=tgt_feet,
                             error_mm=np.linalg.norm(tr.feet - tgt_feet, axis=-1) * 1000.0,
                             command_error_mm=np.linalg.norm(forward(tr.targets, geo) - tgt_feet, axis=-1) * 1000.0,
                             period_s=per * dt, settle_ticks=settle))
    return Sweep(params=p, runs=runs, wall_s=time.perf_counter() - t0)


def sweep_table(sweeps: dict[str, Sweep]) -> pd.DataFrame:
    """The sweeps' errors side by side, one row per (variant, MI): the free CPG period (s), each right leg's
    RMS foot error and the mean RMS error of the commanded foot (mm) (``sweeps``: variant name -> sweep)."""
    rows = []
    for name, sw in sweeps.items():
        for r in sw.runs:
            rows.append({"variant": name, "MI": r.mi, "period [s]": r.period_s,
                         **{f"{leg} RMSE [mm]": v for leg, v in zip(LEGS[:3], r.rmse_mm[:3])},
                         "commanded RMSE [mm]": r.command_rmse_mm[:3].mean()})
    return pd.DataFrame(rows).set_index(["variant", "MI"])
