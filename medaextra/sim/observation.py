"""What the robot senses after one control tick (:class:`Observation`, made by
:meth:`Simulator.step <medaextra.sim.world.Simulator.step>`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medaextra.sim.frames import world_to_body


@dataclass(frozen=True)
class Observation:
    """What the robot senses after one control tick.

    Attributes
    ----------
    t : float, s (simulated time since reset)
    q, qd, tau : array, shape (6, 3)
        Joint angles (rad), velocities (rad/s) and motor torques (N m), TC/CTr/FTi per leg.
    foot_force : array, shape (6,), N
        Normal force of the floor on each foot, summed over its contact points and averaged over
        the tick's substeps.
    contact : array, shape (6,), bool
        ``foot_force`` above the contact threshold.
    foot_pos : array, shape (6, 3), m, world frame (foot-sphere centres)
    base_pos : array, shape (3,), m, world (the body frame's origin, the abdomen centre; pybullet's
        own base position is the body link's centre of mass, 0.167 m ahead of it for the thesis masses)
    base_quat : array, shape (4,) (x, y, z, w)
    base_vel, base_ang_vel : array, shape (3,), m/s and rad/s, world frame (of the body link's
        centre of mass)
    rpy : array, shape (3,), rad (roll, pitch, yaw)
    failure : str or None
    """
    t: float
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    foot_force: np.ndarray
    contact: np.ndarray
    foot_pos: np.ndarray
    base_pos: np.ndarray
    base_quat: np.ndarray
    base_vel: np.ndarray
    base_ang_vel: np.ndarray
    rpy: np.ndarray
    failure: str | None = None

    def feet_in_body_frame(self) -> np.ndarray:
        """Foot centres in the robot (body) frame, shape (6, 3), m."""
        return world_to_body(self.foot_pos, self.base_pos, self.base_quat)
