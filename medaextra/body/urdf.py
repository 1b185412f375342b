"""URDF of MedaExtra, generated from :mod:`medaextra.body.robot`, with inertias from the geometry.

The model (§2.4): one rigid body link carrying the four body cylinders
(Ø 0.0275 m along x; the scene's inter-segment joints were held at 0, so they are omitted), and per
leg TC -> coxa -> CTr -> femur -> FTi -> tibia -> fixed joint -> foot sphere. Leg links are
cylinders of Ø 0.015 m; each link frame sits at its proximal joint and, at zero angles, the link
points straight out sideways (-y right, +y left). Joint axes: TC +z (right) / -z (left); CTr and
FTi -x (right) / +x (left), so positive angles mean protraction and levation on both sides, as in
:mod:`medaextra.body.kinematics`.

Inertias are those of solid cylinders and spheres of the link masses (the scene's stored values
were defaults, §2.4), and the body's about its centre of mass by the parallel-axis theorem. Load
the file with ``URDF_USE_INERTIA_FROM_FILE``, or pybullet recomputes them from the collision
shapes.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.sax.saxutils import escape

import numpy as np
import pandas as pd

from medaextra.body.masses import MASS_MODELS, MassModel, mass_model
from medaextra.body.robot import JOINTS, MAX_JOINT_TORQUE_NM, MAX_JOINT_VELOCITY_RAD_S, RobotGeometry
from medaextra.legs import LEGS, SEGMENT_INDEX, SIDE_SIGN

LINKS: tuple[str, ...] = ("coxa", "femur", "tibia", "foot")
"""Links of one leg, proximal to distal."""


def cylinder_inertia(mass: float, radius: float, length: float) -> tuple[float, float]:
    """Solid cylinder about its centre: (about its own axis, about a perpendicular axis), kg m^2."""
    return 0.5 * mass * radius**2, mass * (3.0 * radius**2 + length**2) / 12.0


def sphere_inertia(mass: float, radius: float) -> float:
    """Solid sphere about its centre, kg m^2."""
    return 0.4 * mass * radius**2


@dataclass(frozen=True)
class BodyInertia:
    """Mass properties of the rigid body link.

    Attributes
    ----------
    mass_kg : float
    com_m : array, shape (3,), m, robot frame
    inertia : array, shape (3,), kg m^2, principal moments (xx, yy, zz) about ``com_m``
    """

    mass_kg: float
    com_m: np.ndarray
    inertia: np.ndarray


def body_inertia(geometry: RobotGeometry, masses: MassModel) -> BodyInertia:
    """Mass, centre of mass and inertia of the four body cylinders as one rigid link."""
    if len(masses.body_kg) != len(geometry.body):
        raise ValueError(f"MassModel.body_kg has {len(masses.body_kg)} entries; the geometry has "
                         f"{len(geometry.body)} body segments")
    m = np.asarray(masses.body_kg, float)
    x = np.array([s.centre_x_m for s in geometry.body_cylinders])
    com_x = float((m * x).sum() / m.sum())
    r = geometry.body_radius_m
    ixx = iyy = izz = 0.0
    for mi, seg in zip(m, geometry.body_cylinders):
        axial, perp = cylinder_inertia(mi, r, seg.length_m)
        dx2 = (seg.centre_x_m - com_x) ** 2
        ixx += axial
        iyy += perp + mi * dx2
        izz += perp + mi * dx2
    return BodyInertia(mass_kg=float(m.sum()), com_m=np.array([com_x, 0.0, 0.0]),
                       inertia=np.array([ixx, iyy, izz]))


def inertia_table(geometry: RobotGeometry | None = None, models: dict[str, MassModel] | None = None) -> pd.DataFrame:
    """The body link's mass properties under each mass model, one row per model (default
    :data:`medaextra.body.masses.MASS_MODELS`): total mass and body link mass (kg), the body's centre of
    mass ahead of the abdomen centre (mm) and its principal moments (kg m²)."""
    rows, geometry = {}, geometry or RobotGeometry()
    for name, masses in (models or MASS_MODELS).items():
        b = body_inertia(geometry, masses)
        rows[name] = {"total mass [kg]": masses.total_kg, "body link [kg]": b.mass_kg,
                      "body COM ahead of abdomen centre [mm]": b.com_m[0] * 1e3,
                      "Ixx [kg m²]": b.inertia[0], "Iyy = Izz [kg m²]": b.inertia[1]}
    return pd.DataFrame(rows).T


def _f(v: float) -> str:
    return repr(float(v))


def _inertial(mass: float, xyz, ixx: float, iyy: float, izz: float) -> str:
    return (f'<inertial><origin xyz="{" ".join(_f(v) for v in xyz)}" rpy="0 0 0"/>'
            f'<mass value="{_f(mass)}"/>'
            f'<inertia ixx="{_f(ixx)}" ixy="0" ixz="0" iyy="{_f(iyy)}" iyz="0" izz="{_f(izz)}"/></inertial>')


def _shape(kind: str, geom: str, xyz, rpy, material: str = "") -> str:
    mat = f'<material name="{material}"/>' if material else ""
    return (f'<{kind}><origin xyz="{" ".join(_f(v) for v in xyz)}" rpy="{" ".join(_f(v) for v in rpy)}"/>'
            f"<geometry>{geom}</geometry>{mat}</{kind}>")


_COLOURS = {"body": "0.55 0.42 0.25 1", "leg": "0.35 0.55 0.30 1", "foot": "0.15 0.15 0.15 1"}


def urdf_text(geometry: RobotGeometry | None = None, masses: MassModel | str = "thesis",
              max_torque_nm: float = MAX_JOINT_TORQUE_NM, max_velocity_rad_s: float = MAX_JOINT_VELOCITY_RAD_S) -> str:
    """The robot's URDF as a string.

    Parameters
    ----------
    geometry : RobotGeometry, optional
    masses : MassModel or its name (``"thesis"``, ``"insect"``)
    max_torque_nm, max_velocity_rad_s : float
        Written into each joint's ``<limit>`` (the simulator also passes them to every motor command).
    """
    geo = geometry or RobotGeometry()
    mm = mass_model(masses) if isinstance(masses, str) else masses
    out = ['<?xml version="1.0"?>', f'<robot name="medaextra_{escape(mm.name)}">']
    out += [f'<material name="{k}"><color rgba="{v}"/></material>' for k, v in _COLOURS.items()]
    b = body_inertia(geo, mm)
    rb = geo.body_radius_m
    body = ['<link name="body">', _inertial(b.mass_kg, b.com_m, *b.inertia)]
    for seg in geo.body_cylinders:
        g = f'<cylinder radius="{_f(rb)}" length="{_f(seg.length_m)}"/>'
        for kind in ("visual", "collision"):
            body.append(_shape(kind, g, (seg.centre_x_m, 0, 0), (0, np.pi / 2, 0),
                               "body" if kind == "visual" else ""))
    body.append("</link>")
    out += body
    rl = geo.leg_radius_m
    rf = geo.foot_radius_m
    tc = geo.tc_positions_m
    lengths = geo.leg_lengths_m
    limits = geo.joint_limits
    leg_kg = mm.leg_kg[SEGMENT_INDEX]
    for i, leg in enumerate(LEGS):
        s = SIDE_SIGN[i]
        parent = "body"
        origin = tc[i]
        for j, link in enumerate(LINKS[:3]):
            length, mass = lengths[i, j], leg_kg[i, j]
            axial, perp = cylinder_inertia(mass, rl, length)
            g = f'<cylinder radius="{_f(rl)}" length="{_f(length)}"/>'
            name = f"{leg}_{link}"
            out += [f'<link name="{name}">',
                    _inertial(mass, (0, s * length / 2, 0), perp, axial, perp),
                    _shape("visual", g, (0, s * length / 2, 0), (np.pi / 2, 0, 0), "leg"),
                    _shape("collision", g, (0, s * length / 2, 0), (np.pi / 2, 0, 0)),
                    "</link>"]
            axis = (0.0, 0.0, -s) if j == 0 else (s, 0.0, 0.0)
            lo, hi = limits[i, j]
            out.append(
                f'<joint name="{leg}_{JOINTS[j]}" type="revolute"><parent link="{parent}"/><child link="{name}"/>'
                f'<origin xyz="{" ".join(_f(v) for v in origin)}" rpy="0 0 0"/>'
                f'<axis xyz="{" ".join(_f(v) for v in axis)}"/>'
                f'<limit lower="{_f(lo)}" upper="{_f(hi)}" effort="{_f(max_torque_nm)}" '
                f'velocity="{_f(max_velocity_rad_s)}"/></joint>')
            parent, origin = name, (0.0, s * length, 0.0)
        mass = leg_kg[i, 3]
        ii = sphere_inertia(mass, rf)
        g = f'<sphere radius="{_f(rf)}"/>'
        out += [f'<link name="{leg}_foot">', _inertial(mass, (0, 0, 0), ii, ii, ii),
                _shape("visual", g, (0, 0, 0), (0, 0, 0), "foot"),
                _shape("collision", g, (0, 0, 0), (0, 0, 0)), "</link>",
                f'<joint name="{leg}_foot_fixed" type="fixed"><parent link="{parent}"/><child link="{leg}_foot"/>'
                f'<origin xyz="{" ".join(_f(v) for v in origin)}" rpy="0 0 0"/></joint>']
    out.append("</robot>")
    return "\n".join(out) + "\n"
