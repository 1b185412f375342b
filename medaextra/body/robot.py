"""The robot MedaExtra: its geometry (5x the insect, §2.4) and its joint axes and limits (Table 3.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from medaextra.body.insect import BODY_LENGTH_MM, LEG_LENGTH_MM
from medaextra.legs import LEGS, SEGMENT_INDEX, SEGMENTS, SIDE_SIGN
from medaextra.validation import (
    check_all_positive,
    check_finite,
    check_in_range,
    check_positive,
    check_text,
    check_tuple,
    invalid,
)

INSECT_SCALE: float = 5.0  # §2.4: the robot is 5x the insect
"""Length ratio of the robot to the insect."""
SCALE_RANGE: tuple[float, float] = (1.0, 20.0)  # design choice: from insect size to a 2-m robot
"""Allowed :attr:`RobotGeometry.scale`."""
MAX_JOINT_TORQUE_NM: float = 30.0  # §2.4: at most 30 N m on all 18 joints
MAX_JOINT_VELOCITY_RAD_S: float = 8.727  # §2.4: 500 deg/s (the left mid FTi at 100 deg/s, bug 17, is not copied)

JOINTS: tuple[str, ...] = ("TC", "CTr", "FTi")
"""Joint order inside a leg: thoraco-coxal, coxo-trochanteral, femoro-tibial (thesis Table 3.1)."""


JOINT_TABLE: tuple[dict[str, str], ...] = (  # thesis Table 3.1; axes and signs: §2.4 (bug 22)
    {"joint": "TC", "name": "thoraco-coxal", "axis": "vertical (+z right, -z left)",
     "positive": "protraction (foot forward)"},
    {"joint": "CTr", "name": "coxo-trochanteral", "axis": "body long axis (-x right, +x left)",
     "positive": "levation (femur up)"},
    {"joint": "FTi", "name": "femoro-tibial", "axis": "parallel to CTr",
     "positive": "tibia up (works in its negative range)"},
)
"""Thesis Table 3.1 (the three joints of every leg) with the axis and sign each has in the robot."""


def joint_table(geometry: "RobotGeometry | None" = None) -> pd.DataFrame:
    """Thesis Table 3.1 with each joint's axis, positive direction and limits per segment (degrees)."""
    geo = geometry or RobotGeometry()
    lim = np.degrees(geo.joint_limits_by_segment)  # (segment, joint, low/high)
    rows = []
    for j, row in enumerate(JOINT_TABLE):
        limits = {f"{seg} limits [deg]": f"{lim[k, j, 0]:.0f} .. {lim[k, j, 1]:.0f}" for k, seg in enumerate(SEGMENTS)}
        rows.append({**row, **limits})
    return pd.DataFrame(rows).set_index("joint")


def _deg(*values: float) -> tuple[float, ...]:
    return tuple(math.radians(v) for v in values)


def _frozen(a: np.ndarray) -> np.ndarray:
    """``a`` made read-only: a derived array a geometry computes once and hands to every caller."""
    a.setflags(write=False)
    return a


@dataclass(frozen=True, kw_only=True)
class BodySegment:
    """One rigid body cylinder: ``length_m`` along x, centred at ``centre_x_m`` (robot frame)."""

    name: str
    length_m: float
    centre_x_m: float

    def __post_init__(self) -> None:
        check_text("BodySegment", "name", self.name)
        check_positive("BodySegment", "length_m", self.length_m)
        check_finite("BodySegment", "centre_x_m", self.centre_x_m)


_SCENE_BODY = (  # §2.4, body
    BodySegment(name="abdomen", length_m=0.2415, centre_x_m=0.0),
    BodySegment(name="thorax_hind", length_m=0.0645, centre_x_m=0.153),
    BodySegment(name="thorax_front", length_m=0.085, centre_x_m=0.2277),
    BodySegment(name="caput", length_m=0.0355, centre_x_m=0.288),
)


@dataclass(frozen=True, kw_only=True)
class RobotGeometry:
    """The MedaExtra robot's geometry, per segment (fore, mid, hind); the left side mirrors the right.

    Defaults are the original walking scene (§2.4), which the thesis built
    at 5x the insect's lengths. :func:`insect_scaled_lengths` derives the same lengths from
    Table 4.2 so the two can be compared.

    Every length field is given at the scene's scale (:data:`INSECT_SCALE`, 5x); the robot is built
    at ``scale``: each length (links, TC positions, diameters, body cylinders, and what the
    kinematics and the URDF derive from them) is the field times :attr:`length_factor`
    (``scale / 5``). Angles do not change; masses are the mass model's
    (``SimParams(masses=insect_proportional_masses(scale))`` for the insect's at constant density).
    The derived properties (``leg_lengths_m``, ``tc_positions_m``, ``body_cylinders``, the radii)
    are the built robot's.

    Attributes
    ----------
    scale : float
        Robot length / insect length (§2.4: 5), in [1, 20].
    coxa_m, femur_m, tibia_m : tuple of 3 float
        Segment lengths at 5x, m, (fore, mid, hind). The scene's mid/hind "tibia" includes the tarsus.
    tc_x_m : tuple of 3 float
        x of each TC joint, m, robot frame (origin at the abdomen centre).
    tc_half_width_m : float
        |y| of every TC joint, m.
    leg_diameter_m, foot_diameter_m, body_diameter_m : float
        Cylinder and sphere diameters, m.
    body : tuple of BodySegment
        The four body cylinders (rigid; the scene's body joints are held at 0).
    tc_limits_rad, ctr_limits_rad : tuple of 2 float
        Joint limits for all legs, rad.
    fti_limits_rad : tuple of 3 (low, high) pairs
        FTi limits per segment, rad (fore [-130, -20] deg, mid/hind [-140, 0] deg).
    initial_pose_rad : tuple of 3 (TC, CTr, FTi) triples
        The scene's initial joint targets per segment, rad.
    """

    scale: float = INSECT_SCALE
    coxa_m: tuple[float, float, float] = (0.01695, 0.0223, 0.01535)  # §2.4 leg table
    femur_m: tuple[float, float, float] = (0.1656, 0.10785, 0.1323)  # §2.4 leg table
    tibia_m: tuple[float, float, float] = (0.20025, 0.15295, 0.2099)  # §2.4 leg table
    tc_x_m: tuple[float, float, float] = (0.2678, 0.1853, 0.1207)  # §2.4 TC positions
    tc_half_width_m: float = 0.015  # §2.4 TC positions (x, -+0.015, 0)
    leg_diameter_m: float = 0.015  # §2.4: leg cylinders 15 mm in diameter
    foot_diameter_m: float = 0.015  # §2.4: feet 15 mm in diameter
    body_diameter_m: float = 0.0275  # §2.4: body cylinders 27.5 mm in diameter
    body: tuple[BodySegment, ...] = _SCENE_BODY  # §2.4, body
    tc_limits_rad: tuple[float, float] = _deg(-70.0, 70.0)  # §2.4 limits
    ctr_limits_rad: tuple[float, float] = _deg(-70.0, 70.0)  # §2.4 limits
    fti_limits_rad: tuple[tuple[float, float], ...] = (
        _deg(-130.0, -20.0),  # §2.4 FTi front
        _deg(-140.0, 0.0),  # §2.4 FTi mid/hind
        _deg(-140.0, 0.0),
    )
    initial_pose_rad: tuple[tuple[float, float, float], ...] = (
        _deg(30.0, 10.0, -60.0),  # §2.4 initial angles, front
        _deg(0.0, 0.0, -60.0),  # mid
        _deg(-40.0, 10.0, -60.0),  # hind
    )

    def __post_init__(self) -> None:
        owner = "RobotGeometry"
        check_in_range(owner, "scale", self.scale, SCALE_RANGE[0], SCALE_RANGE[1])
        for name in ("coxa_m", "femur_m", "tibia_m"):
            check_tuple(owner, name, getattr(self, name), 3)
            check_all_positive(owner, name, getattr(self, name))
            for v in getattr(self, name):
                # scene-scale segments of 1.5-21 cm; a metre is already five times the longest
                check_in_range(owner, name, v, 0.0, 1.0, low_open=True)
        check_tuple(owner, "tc_x_m", self.tc_x_m, 3)
        for v in self.tc_x_m:
            check_in_range(owner, "tc_x_m", v, -1.0, 1.0)  # TC joints 12-27 cm ahead of the body origin
        if not self.tc_x_m[0] > self.tc_x_m[1] > self.tc_x_m[2]:
            raise invalid(owner, "tc_x_m", self.tc_x_m, "strictly decreasing from fore to hind")
        for name in ("tc_half_width_m", "leg_diameter_m", "foot_diameter_m", "body_diameter_m"):
            # insect-scale widths of millimetres; half a metre is already wider than the whole robot
            check_in_range(owner, name, getattr(self, name), 0.0, 0.5, low_open=True)
        if (not isinstance(self.body, tuple) or not self.body
                or not all(isinstance(b, BodySegment) for b in self.body)):
            raise invalid(owner, "body", self.body, "a tuple of at least one BodySegment")
        for name in ("tc_limits_rad", "ctr_limits_rad"):
            self._check_limits(name, getattr(self, name))
        check_tuple(owner, "fti_limits_rad", self.fti_limits_rad, 3)
        for lim in self.fti_limits_rad:
            self._check_limits("fti_limits_rad", lim)
        check_tuple(owner, "initial_pose_rad", self.initial_pose_rad, 3)
        limits = self.joint_limits_by_segment
        for seg, pose in zip(SEGMENTS, self.initial_pose_rad):
            check_tuple(owner, "initial_pose_rad", pose, 3)
            for j, q in enumerate(pose):
                lo, hi = limits[SEGMENTS.index(seg)][j]
                if not lo <= q <= hi:
                    limit_field = ("tc_limits_rad", "ctr_limits_rad", "fti_limits_rad")[j]
                    raise invalid(
                        owner, "initial_pose_rad", self.initial_pose_rad,
                        f"inside the joint limits ({seg} {JOINTS[j]}: {q:.4f} rad not in {limit_field} "
                        f"[{lo:.4f}, {hi:.4f}])",
                    )

    @staticmethod
    def _check_limits(name: str, lim: tuple[float, float]) -> None:
        check_tuple("RobotGeometry", name, lim, 2)
        lo, hi = lim
        check_finite("RobotGeometry", name, lo)
        check_finite("RobotGeometry", name, hi)
        if not lo < hi:
            raise invalid("RobotGeometry", name, lim, "(low, high) with low < high")

    # ---- the built robot's lengths (the fields x length_factor) ----
    @property
    def length_factor(self) -> float:
        """``scale / INSECT_SCALE``: the built robot's lengths over the fields' (1.0 at the default 5x)."""
        return self.scale / INSECT_SCALE

    def _scaled(self, value):
        f = self.length_factor
        return value if f == 1.0 else value * f  # exactly the fields at the default scale

    @property
    def body_cylinders(self) -> tuple[BodySegment, ...]:
        """The body cylinders as built (lengths and centres x :attr:`length_factor`)."""
        if self.length_factor == 1.0:
            return self.body
        return tuple(BodySegment(name=b.name, length_m=self._scaled(b.length_m), centre_x_m=self._scaled(b.centre_x_m))
                     for b in self.body)

    @property
    def body_radius_m(self) -> float:
        return self._scaled(self.body_diameter_m) / 2

    @property
    def leg_radius_m(self) -> float:
        return self._scaled(self.leg_diameter_m) / 2

    @property
    def foot_radius_m(self) -> float:
        return self._scaled(self.foot_diameter_m) / 2

    @property
    def reference_body_length_m(self) -> float:
        """``scale`` x the insect's body length (Table 4.1), m: the body length of speeds in BL/s
        (:data:`BODY_LENGTH_M` at 5x)."""
        return self.scale * BODY_LENGTH_MM["body"].mean * 1e-3

    # ---- derived values (per segment) ----
    @cached_property
    def segment_lengths_m(self) -> np.ndarray:
        """Coxa, femur, tibia lengths per segment as built, shape (3, 3) [segment, joint link], m."""
        return _frozen(self._scaled(np.array([self.coxa_m, self.femur_m, self.tibia_m]).T))

    @cached_property
    def joint_limits_by_segment(self) -> np.ndarray:
        """Joint limits, shape (3 segments, 3 joints, 2 [low, high]), rad."""
        return _frozen(np.array([[self.tc_limits_rad, self.ctr_limits_rad, fti] for fti in self.fti_limits_rad]))

    @property
    def body_length_m(self) -> float:
        """Tip-to-tip length of the body cylinders, m (§2.4: 0.4265)."""
        lo = min(s.centre_x_m - s.length_m / 2 for s in self.body_cylinders)
        hi = max(s.centre_x_m + s.length_m / 2 for s in self.body_cylinders)
        return hi - lo

    # ---- derived values (per leg, LEGS order) ----
    @cached_property
    def leg_lengths_m(self) -> np.ndarray:
        """Coxa, femur, tibia lengths per leg, shape (6, 3), m."""
        return _frozen(self.segment_lengths_m[SEGMENT_INDEX])

    @cached_property
    def tc_positions_m(self) -> np.ndarray:
        """TC joint positions, shape (6, 3), m, robot frame."""
        x = self._scaled(np.asarray(self.tc_x_m))[SEGMENT_INDEX]
        return _frozen(np.stack([x, SIDE_SIGN * self._scaled(self.tc_half_width_m), np.zeros(6)], axis=1))

    @cached_property
    def joint_limits(self) -> np.ndarray:
        """Joint limits per leg, shape (6, 3, 2), rad."""
        return _frozen(self.joint_limits_by_segment[SEGMENT_INDEX])

    @property
    def initial_pose(self) -> np.ndarray:
        """Initial joint angles per leg, shape (6, 3), rad (TC, CTr, FTi)."""
        return np.asarray(self.initial_pose_rad)[SEGMENT_INDEX]

    @property
    def zero_pose_feet_m(self) -> np.ndarray:
        """Foot centres with all joints at 0 (legs straight out sideways), shape (6, 3), m.

        §2.4: y = -+0.3978 (fore), -+0.2981 (mid), -+0.3725 (hind).
        """
        tc = self.tc_positions_m
        reach = self.leg_lengths_m.sum(axis=1)
        feet = tc.copy()
        feet[:, 1] += SIDE_SIGN * reach
        return feet

    def table(self) -> pd.DataFrame:
        """Per-leg geometry table (lengths in m, limits in degrees), indexed by leg."""
        lim = np.degrees(self.joint_limits)
        tc = self.tc_positions_m
        ln = self.leg_lengths_m
        return pd.DataFrame(
            {
                "tc_x_m": tc[:, 0],
                "tc_y_m": tc[:, 1],
                "coxa_m": ln[:, 0],
                "femur_m": ln[:, 1],
                "tibia_m": ln[:, 2],
                "reach_m": ln.sum(axis=1),
                "fti_low_deg": lim[:, 2, 0],
                "fti_high_deg": lim[:, 2, 1],
            },
            index=pd.Index(LEGS, name="leg"),
        )


TIBIA_INCLUDES_TARSUS: tuple[bool, bool, bool] = (False, True, True)
"""§2.4: the scene's fore tibia is the tibia alone; mid and hind tibiae include the tarsus."""


def insect_scaled_lengths(scale: float = INSECT_SCALE,
                          tibia_includes_tarsus: tuple[bool, bool, bool] = TIBIA_INCLUDES_TARSUS) -> pd.DataFrame:
    """Robot leg-link lengths derived from Table 4.2 at ``scale``, with the allowed spread.

    Returns
    -------
    DataFrame
        Index (segment, link) with link in coxa/femur/tibia; columns ``length_m`` and
        ``spread_m`` (scale x the table's sd; the tarsus sd adds when it is included).
    """
    check_positive("insect_scaled_lengths", "scale", scale)
    rows = []
    for seg, with_tarsus in zip(SEGMENTS, tibia_includes_tarsus):
        t = LEG_LENGTH_MM[seg]
        links = {
            "coxa": (t["coxa+trochanter"].mean, t["coxa+trochanter"].sd),
            "femur": (t["femur"].mean, t["femur"].sd),
            "tibia": (
                t["tibia"].mean + (t["tarsus"].mean if with_tarsus else 0.0),
                t["tibia"].sd + (t["tarsus"].sd if with_tarsus else 0.0),
            ),
        }
        for link, (mean_mm, sd_mm) in links.items():
            rows.append({"segment": seg, "link": link,
                         "length_m": scale * mean_mm / 1000.0, "spread_m": scale * sd_mm / 1000.0})
    return pd.DataFrame(rows).set_index(["segment", "link"])


def compare_scene_to_insect(geometry: RobotGeometry | None = None) -> pd.DataFrame:
    """Scene link lengths beside ``scale`` x the insect's, with ``within_spread`` per link."""
    geometry = geometry or RobotGeometry()
    ref = insect_scaled_lengths(geometry.scale)
    scene = geometry.segment_lengths_m
    out = ref.copy()
    out["scene_m"] = [scene[SEGMENTS.index(s), ("coxa", "femur", "tibia").index(l)] for s, l in ref.index]
    out["difference_m"] = out["scene_m"] - out["length_m"]
    out["within_spread"] = out["difference_m"].abs() <= out["spread_m"] + 1e-12
    return out


BODY_LENGTH_M: float = INSECT_SCALE * BODY_LENGTH_MM["body"].mean * 1e-3  # 5 x Table 4.1's 97.7 mm
