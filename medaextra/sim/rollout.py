"""The one loop around :meth:`Simulator.step <medaextra.sim.world.Simulator.step>`.

:func:`run` asks a *policy* for joint targets each tick, steps the simulator, and records what happened
in a :class:`~medaextra.sim.trace.Trace`. A policy is any object with

``act(k, t, obs) -> Command``
    the targets for tick ``k`` (1, 2, ...; it ends at ``t = k dt``) given the latest observation
    (for ``k = 1`` the one the rollout started from);
``signals() -> dict`` (optional)
    what it computed for that tick, recorded per tick in :attr:`Trace.signals`.

Hooks see every tick before the policy acts (``before(k, t, sim, policy)``: perturbations) and after
the simulator stepped (``after(k, t, sim, obs)``: pictures, :class:`medaextra.sim.render.Snapshots`;
progress, :class:`Progress`). The rollout stops early when the simulator
reports a failure (``SimParams(on_failure="flag")``).

Policies that need nothing but the body live here: :class:`Hold`, :class:`Playback` of precomputed
targets, :class:`OpenLoopGait` (a joint trajectory replayed with per-leg phase offsets). The
closed-loop controller and the MI experiment's open-loop CPG are policies of :mod:`medaextra.experiments.walk`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from tqdm import tqdm

from medaextra.body.trajectories import JointTrajectory
from medaextra.sim.trace import OBSERVED, Start, Trace
from medaextra.sim.world import Observation, Simulator
from medaextra.validation import check_int, invalid


@dataclass(frozen=True)
class Command:
    """What a policy sends for one tick: joint targets (6, 3), rad, feed-forward velocities (6, 3),
    rad/s, and the joint springs' stiffness, N m/rad on the 18-kg scene (compliant joints only).
    ``targets=None`` keeps the previous targets; ``velocities=None`` leaves them to the servo
    (:class:`medaextra.sim.physics.Actuation`); ``stiffness=None`` keeps the springs as they are."""

    targets: np.ndarray | None = None
    velocities: np.ndarray | None = None
    stiffness: float | None = None


class Policy(Protocol):
    def act(self, k: int, t: float, obs: Observation) -> Command: ...


class Hold:
    """Keep the joint targets the simulator has (the start pose after a reset)."""

    def act(self, k: int, t: float, obs: Observation) -> Command:
        return Command()


class Playback:
    """Send precomputed targets: row ``k - 1`` at tick ``k``.

    Parameters
    ----------
    targets : array, shape (n, 6, 3) or (6, 3), rad
        One row per tick, or one pose held for every tick.
    velocities : array, shape (n, 6, 3), rad/s, optional
    """

    def __init__(self, targets: np.ndarray, velocities: np.ndarray | None = None):
        self.targets = np.asarray(targets, float)
        self.velocities = None if velocities is None else np.asarray(velocities, float)

    def act(self, k: int, t: float, obs: Observation) -> Command:
        q = self.targets if self.targets.ndim == 2 else self.targets[k - 1]
        return Command(q, None if self.velocities is None else self.velocities[k - 1])


class OpenLoopGait:
    """Replay a joint trajectory, leg ``i`` at phase ``offsets[i] + t / period_s`` (cycles)."""

    def __init__(self, trajectory: JointTrajectory, period_s: float, offsets):
        self.trajectory = trajectory
        self.period_s = float(period_s)
        self.offsets = np.asarray(offsets, float)

    def act(self, k: int, t: float, obs: Observation) -> Command:
        return Command(self.trajectory.at_leg_phases(self.offsets + t / self.period_s))


def _observed(obs: Observation, name: str) -> np.ndarray:
    return obs.feet_in_body_frame() if name == "feet" else getattr(obs, name)


def run(sim: Simulator, policy: Policy, ticks: int, record: tuple[str, ...] = OBSERVED, hooks=(),
        start: Observation | None = None, label: str = "") -> Trace:
    """Step ``sim`` ``ticks`` times under ``policy``; return what happened.

    Parameters
    ----------
    sim : Simulator
    policy : object with ``act(k, t, obs) -> Command`` (and optionally ``signals() -> dict``)
    ticks : int
        Control ticks to run (fewer when the simulator reports a failure).
    record : tuple of str
        Observation quantities to keep (:data:`medaextra.sim.trace.OBSERVED`); the sent targets and
        the policy's signals are always kept.
    hooks : sequence of objects with ``before(k, t, sim, policy)`` and ``after(k, t, sim, obs)``
    start : Observation, optional
        The observation the policy sees first (default: the simulator's current state).
    label : str

    Returns
    -------
    Trace
        ``t = k dt`` for ``k = 1 .. ticks`` (time since the rollout's start).
    """
    check_int("run", "ticks", ticks, 0)
    unknown = [r for r in record if r not in OBSERVED]
    if unknown:
        raise invalid("run", "record", unknown, f"names from {OBSERVED}")
    dt = sim.params.control_dt_s
    obs = sim.observe() if start is None else start
    first = Start(base_pos=obs.base_pos.copy(), rpy=obs.rpy.copy())
    keep = {"targets": None, **{name: None for name in record}}
    signals: dict[str, np.ndarray] = {}
    has_signals = hasattr(policy, "signals")
    m = 0
    for k in range(1, ticks + 1):
        t = k * dt
        for hook in hooks:
            hook.before(k, t, sim, policy)
        cmd = policy.act(k, t, obs)
        obs = sim.step(cmd.targets, cmd.velocities, cmd.stiffness)
        row = {"targets": sim.targets, **{name: _observed(obs, name) for name in record}}
        _store(keep, row, k - 1, ticks)
        if has_signals:
            _store(signals, policy.signals(), k - 1, ticks)
        for hook in hooks:
            hook.after(k, t, sim, obs)
        m = k
        if obs.failure is not None:
            break
    images = {}
    for hook in hooks:
        images.update(getattr(hook, "images", {}))
    arrays = {name: (v[:m] if v is not None else np.empty(0)) for name, v in keep.items()}
    return Trace(t=np.arange(1, m + 1) * dt, dt=dt, start=first, signals={k: v[:m] for k, v in signals.items()},
                 failure=obs.failure if m else None, mass_kg=sim.masses.total_kg,
                 gravity_m_s2=sim.params.gravity_m_s2, contact_threshold_n=sim.contact_threshold_n, label=label,
                 snapshots=images, body_length_m=sim.geometry.reference_body_length_m, **arrays)


def _store(arrays: dict, row: dict, i: int, n: int) -> None:
    """Copy one tick's values into preallocated (n, ...) arrays (allocated at the first tick)."""
    for name, value in row.items():
        value = np.asarray(value)
        if arrays.get(name) is None:
            arrays[name] = np.empty((n, *value.shape), dtype=value.dtype)
        arrays[name][i] = value


class Progress:
    """A hook showing a tqdm progress bar over ``ticks``."""

    def __init__(self, ticks: int, label: str = "rollout"):
        self.bar = tqdm(total=ticks, desc=label, unit="tick", leave=False)

    def before(self, k, t, sim, policy) -> None:
        pass

    def after(self, k, t, sim, obs) -> None:
        self.bar.update(1)
        if k == self.bar.total or obs.failure is not None:
            self.bar.close()
