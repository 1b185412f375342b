"""Analytic forward and inverse kinematics of MedaExtra's three-joint legs.

The chain matches the generated URDF (:mod:`medaextra.body.urdf`) and §2.4. In the
robot frame (x forward, y left, z up, origin at the abdomen centre) leg ``i`` with side sign
``s`` (-1 right, +1 left, :data:`medaextra.legs.SIDE_SIGN`) has its TC joint at ``p_tc``. With all
joints at 0 the leg points straight out sideways, horizontally.

* TC (angle ``q1``) rotates about the vertical; positive is protraction on both sides. The leg's
  outward horizontal direction becomes ``u = (sin q1, s cos q1, 0)``.
* CTr (``q2``) and FTi (``q3``) rotate about an axis along the body's long axis (rotated by TC),
  so the femur and tibia stay in the vertical plane through ``u``. Positive is up (levation).

Forward kinematics of the foot-sphere centre::

    r = coxa + femur cos(q2) + tibia cos(q2 + q3)
    h = femur sin(q2) + tibia sin(q2 + q3)
    p = p_tc + r u + h z

The inverse picks the "knee up" branch (``q3 < 0``, the working range of FTi), which is the only
one inside the FTi limits. The scene's 0.0038 rad tilt of the hind CTr/FTi axes (§2.4) is ignored
here and in the URDF.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medaextra.body.robot import JOINTS, RobotGeometry
from medaextra.legs import LEGS, SEGMENT_INDEX, SIDE_SIGN


class KinematicsError(ValueError):
    """A foot target has no joint solution (out of reach, or outside the joint limits)."""


def _geometry_arrays(geometry: RobotGeometry | None):
    geo = geometry or RobotGeometry()
    return geo, geo.tc_positions_m, geo.leg_lengths_m


def forward(angles: np.ndarray, geometry: RobotGeometry | None = None) -> np.ndarray:
    """Foot-sphere centres from joint angles.

    Parameters
    ----------
    angles : array, shape (..., 6, 3), rad
        TC, CTr, FTi per leg in :data:`medaextra.legs.LEGS` order.
    geometry : RobotGeometry, optional

    Returns
    -------
    array, shape (..., 6, 3), m, robot frame
    """
    _, tc, lengths = _geometry_arrays(geometry)
    q = np.asarray(angles, dtype=float)
    if q.shape[-2:] != (6, 3):
        raise ValueError(f"forward: angles must have shape (..., 6, 3), got {q.shape}")
    q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2]
    coxa, femur, tibia = lengths[:, 0], lengths[:, 1], lengths[:, 2]
    r = coxa + femur * np.cos(q2) + tibia * np.cos(q2 + q3)
    h = femur * np.sin(q2) + tibia * np.sin(q2 + q3)
    out = np.empty(q.shape, dtype=float)
    out[..., 0] = tc[:, 0] + r * np.sin(q1)
    out[..., 1] = tc[:, 1] + SIDE_SIGN * r * np.cos(q1)
    out[..., 2] = tc[:, 2] + h
    return out


def joint_positions(angles: np.ndarray, geometry: RobotGeometry | None = None) -> np.ndarray:
    """Positions of TC, CTr, FTi joints and the foot centre, for drawing a leg.

    Parameters
    ----------
    angles : array, shape (6, 3), rad

    Returns
    -------
    array, shape (6, 4, 3), m, robot frame: TC, CTr, FTi, foot per leg.
    """
    _, tc, lengths = _geometry_arrays(geometry)
    q = np.asarray(angles, dtype=float)
    if q.shape != (6, 3):
        raise ValueError(f"joint_positions: angles must have shape (6, 3), got {q.shape}")
    u = np.stack([np.sin(q[:, 0]), SIDE_SIGN * np.cos(q[:, 0]), np.zeros(6)], axis=1)
    z = np.array([0.0, 0.0, 1.0])
    a2 = q[:, 1]
    a3 = q[:, 1] + q[:, 2]
    p0 = tc
    p1 = p0 + lengths[:, :1] * u
    p2 = p1 + lengths[:, 1:2] * (np.cos(a2)[:, None] * u + np.sin(a2)[:, None] * z)
    p3 = p2 + lengths[:, 2:3] * (np.cos(a3)[:, None] * u + np.sin(a3)[:, None] * z)
    return np.stack([p0, p1, p2, p3], axis=1)


@dataclass(frozen=True)
class IKSolution:
    """Joint angles for foot targets, with what had to be clipped to the joint limits.

    Attributes
    ----------
    angles : array, shape (..., 6, 3), rad
        Inside the joint limits (clipped where ``clipped`` is set).
    clipped : array, shape (..., 6, 3), bool
        Where the exact solution lay outside the limits and was clipped.
    exact : array, shape (..., 6, 3), rad
        The unclipped analytic solution.
    unreachable : array, shape (..., 6), bool
        Targets beyond reach that were clamped (``on_unreachable="clamp"``).
    """
    angles: np.ndarray
    clipped: np.ndarray
    exact: np.ndarray
    unreachable: np.ndarray

    @property
    def any_clipped(self) -> bool:
        return bool(self.clipped.any())

    def clip_report(self) -> dict[str, dict[str, int]]:
        """Number of clipped samples per leg and joint (only non-zero entries)."""
        c = self.clipped.reshape(-1, 6, 3).sum(axis=0)
        u = self.unreachable.reshape(-1, 6).sum(axis=0)
        out = {}
        for i, leg in enumerate(LEGS):
            row = {JOINTS[j]: int(c[i, j]) for j in range(3) if c[i, j]}
            if u[i]:
                row["unreachable"] = int(u[i])
            if row:
                out[leg] = row
        return out


def _first_bad(mask: np.ndarray) -> tuple[int, ...]:
    return tuple(int(v) for v in np.argwhere(mask)[0])


def inverse(points: np.ndarray, geometry: RobotGeometry | None = None, on_limit: str = "raise",
            on_unreachable: str = "raise", tolerance_rad: float = 1e-9) -> IKSolution:
    """Joint angles that put each foot centre at a target.

    Parameters
    ----------
    points : array, shape (..., 6, 3), m, robot frame
        Foot-centre targets in :data:`medaextra.legs.LEGS` order.
    geometry : RobotGeometry, optional
    on_limit : ``"raise"`` or ``"clip"``
        What to do when the exact solution is outside the joint limits: raise
        :class:`KinematicsError`, or clip and report it in :attr:`IKSolution.clipped`.
    on_unreachable : ``"raise"`` or ``"clamp"``
        What to do with a target beyond the leg's reach: raise, or aim the stretched (or fully
        folded) leg at it, in the leg's vertical plane, and report it in
        :attr:`IKSolution.unreachable` (what a best-effort numerical IK such as CoppeliaSim's does
        silently). A target on the medial side of the TC joint always raises.
    tolerance_rad : float
        Slack on the limits before a solution counts as outside.

    Raises
    ------
    KinematicsError
        A target is out of reach with ``on_unreachable="raise"``, or outside the limits with
        ``on_limit="raise"``. The message names the leg, the sample index, the target and the reason.
    """
    if on_limit not in ("raise", "clip"):
        raise ValueError(f"inverse: on_limit = {on_limit!r} is invalid: must be 'raise' or 'clip'")
    if on_unreachable not in ("raise", "clamp"):
        raise ValueError(f"inverse: on_unreachable = {on_unreachable!r} is invalid: must be 'raise' or 'clamp'")
    geo, tc, lengths = _geometry_arrays(geometry)
    p = np.asarray(points, dtype=float)
    if p.shape[-2:] != (6, 3):
        raise ValueError(f"inverse: points must have shape (..., 6, 3), got {p.shape}")
    if not np.all(np.isfinite(p)):
        idx = _first_bad(~np.isfinite(p).all(axis=-1))
        raise KinematicsError(f"inverse: target {idx} ({LEGS[idx[-1]]}) is not finite")
    d = p - tc
    lateral = SIDE_SIGN * d[..., 1]  # outward component
    q1 = np.arctan2(d[..., 0], lateral)
    r = np.hypot(d[..., 0], d[..., 1])
    coxa, femur, tibia = lengths[:, 0], lengths[:, 1], lengths[:, 2]
    rho = r - coxa
    h = d[..., 2]
    c3 = (rho**2 + h**2 - femur**2 - tibia**2) / (2.0 * femur * tibia)
    far = (c3 > 1.0 + 1e-12) | (c3 < -1.0 - 1e-12)
    bad = (lateral <= 0.0) | (far if on_unreachable == "raise" else False)
    if bad.any():
        idx = _first_bad(bad)
        leg = LEGS[idx[-1]]
        why = ("on the medial side of its TC joint" if lateral[idx] <= 0 else
               f"out of reach (distance from the CTr joint {np.hypot(rho[idx], h[idx]):.4f} m, "
               f"reach {femur[idx[-1]] - tibia[idx[-1]]:+.4f} .. {femur[idx[-1]] + tibia[idx[-1]]:.4f} m)")
        raise KinematicsError(f"inverse: {leg} target at sample {idx[:-1] or '()'} "
                              f"{np.round(p[idx], 5).tolist()} m is {why}")
    q3 = -np.arccos(np.clip(c3, -1.0, 1.0))
    q2 = np.arctan2(h, rho) - np.arctan2(tibia * np.sin(q3), femur + tibia * np.cos(q3))
    exact = np.stack([q1, q2, q3], axis=-1)
    limits = geo.joint_limits
    lo, hi = limits[..., 0], limits[..., 1]
    outside = (exact < lo - tolerance_rad) | (exact > hi + tolerance_rad)
    if outside.any() and on_limit == "raise":
        idx = _first_bad(outside)
        leg, j = LEGS[idx[-2]], idx[-1]
        raise KinematicsError(
            f"inverse: {leg} {JOINTS[j]} = {np.degrees(exact[idx]):.2f} deg at sample {idx[:-2] or '()'} "
            f"is outside its limits [{np.degrees(lo[idx[-2], j]):.1f}, {np.degrees(hi[idx[-2], j]):.1f}] deg "
            f"(target {np.round(p[idx[:-1]], 5).tolist()} m); pass on_limit='clip' to clip and report")
    angles = np.clip(exact, lo, hi)
    return IKSolution(angles=angles, clipped=outside, exact=exact,
                      unreachable=np.broadcast_to(far, far.shape).copy())


def foot_depth_pose(depth_m: float, tc=(30.0, 0.0, -40.0), ctr=(20.0, 10.0, 20.0),
                    geometry: RobotGeometry | None = None, degrees: bool = True) -> np.ndarray:
    """A standing pose with every foot centre ``depth_m`` below the body axis.

    ``tc`` and ``ctr`` are given per segment (fore, mid, hind), in degrees unless ``degrees`` is
    False; FTi is solved per leg. The default TC is the scene's initial pose (§2.4: +30 / 0 / -40
    deg). The default CTr is raised from the scene's 10 / 0 / 10 deg to 20 / 10 / 20 deg: with the
    scene's values the 5x insect loops of the hind leg reach past full stretch at lift-off
    (chapter 3 shows the scan). The scene's own pose puts the feet at different depths
    (0.1246 / 0.1325 / 0.1378 m), so on a floor the mid legs would hang (chapter 3).

    Returns
    -------
    array, shape (6, 3), rad
    """
    geo, _, lengths = _geometry_arrays(geometry)
    conv = np.radians if degrees else np.asarray
    q1 = np.asarray(conv(np.asarray(tc, float)))[SEGMENT_INDEX]
    q2 = np.asarray(conv(np.asarray(ctr, float)))[SEGMENT_INDEX]
    femur, tibia = lengths[:, 1], lengths[:, 2]
    s = (-depth_m - femur * np.sin(q2)) / tibia
    if np.any(np.abs(s) > 1):
        raise KinematicsError(f"foot_depth_pose: depth {depth_m} m is out of reach for some legs")
    q3 = np.arcsin(s) - q2  # sin(q2 + q3) = s with q2 + q3 in [-pi/2, 0]: tibia pointing down
    pose = np.stack([q1, q2, q3], axis=1)
    lim = geo.joint_limits
    if np.any(pose < lim[..., 0]) or np.any(pose > lim[..., 1]):
        raise KinematicsError(f"foot_depth_pose: depth {depth_m} m needs angles outside the joint limits")
    return pose


STANDING_DEPTH_M: float = 0.13
"""Foot-centre depth below the body axis of the default start pose, m (chapter 3: every foot on the floor)."""


def start_pose(geometry: RobotGeometry | None = None, depth_m: float | None = None) -> np.ndarray:
    """The documented start and neutral pose, shape (6, 3), rad.

    TC +30 / 0 / -40 deg (scene pose, §2.4), CTr +20 / +10 / +20 deg, FTi solved so that every foot
    centre is ``depth_m`` below the body axis (see :func:`medaextra.body.kinematics.foot_depth_pose`;
    default :data:`STANDING_DEPTH_M` x the geometry's ``length_factor``, so a scaled robot stands in
    the same pose).
    """
    if depth_m is None:
        factor = (geometry or RobotGeometry()).length_factor
        depth_m = STANDING_DEPTH_M if factor == 1.0 else STANDING_DEPTH_M * factor
    return foot_depth_pose(depth_m, geometry=geometry)
