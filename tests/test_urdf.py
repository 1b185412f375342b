import xml.etree.ElementTree as ET

import numpy as np
import pytest

from medaextra.body import urdf
from medaextra.body.masses import MASS_MODELS
from medaextra.body.robot import RobotGeometry


def test_cylinder_and_sphere_inertia_formulas():
    axial, perp = urdf.cylinder_inertia(2.0, 0.1, 0.6)
    assert axial == pytest.approx(0.5 * 2 * 0.01)
    assert perp == pytest.approx(2 * (3 * 0.01 + 0.36) / 12)
    assert urdf.sphere_inertia(1.0, 0.5) == pytest.approx(0.1)


def test_body_inertia_parallel_axis():
    geo = RobotGeometry()
    b = urdf.body_inertia(geo, MASS_MODELS["thesis"])
    assert b.mass_kg == pytest.approx(8.0)
    x = np.array([s.centre_x_m for s in geo.body])
    assert b.com_m[0] == pytest.approx(x.mean())  # equal masses
    # each yy term >= its own centroidal term; sum of parallel-axis parts is m * sum(dx^2)
    perp = sum(urdf.cylinder_inertia(2.0, geo.body_diameter_m / 2, s.length_m)[1] for s in geo.body)
    assert b.inertia[1] == pytest.approx(perp + 2.0 * ((x - x.mean()) ** 2).sum())


@pytest.mark.parametrize("name", sorted(MASS_MODELS))
def test_urdf_masses_sum_to_the_mass_model(name):
    root = ET.fromstring(urdf.urdf_text(masses=name))
    total = sum(float(m.get("value")) for m in root.iter("mass"))
    assert total == pytest.approx(MASS_MODELS[name].total_kg, rel=1e-12)


def test_urdf_joints_axes_and_limits():
    geo = RobotGeometry()
    root = ET.fromstring(urdf.urdf_text(geo))
    joints = {j.get("name"): j for j in root.iter("joint")}
    assert len([j for j in joints.values() if j.get("type") == "revolute"]) == 18
    assert joints["RF_TC"].find("axis").get("xyz") == "0.0 0.0 1.0"
    assert joints["LF_TC"].find("axis").get("xyz") == "0.0 0.0 -1.0"
    assert joints["RM_CTr"].find("axis").get("xyz") == "-1.0 0.0 0.0"
    assert joints["LH_FTi"].find("axis").get("xyz") == "1.0 0.0 0.0"
    lim = joints["RF_FTi"].find("limit")
    assert float(lim.get("lower")) == pytest.approx(np.radians(-130))
    assert float(lim.get("upper")) == pytest.approx(np.radians(-20))
    assert float(lim.get("effort")) == 30.0


def test_inertia_table_has_one_row_per_mass_model():
    table = urdf.inertia_table()
    assert list(table.index) == list(MASS_MODELS)
    thesis = urdf.body_inertia(RobotGeometry(), MASS_MODELS["thesis"])
    assert table.loc["thesis", "body link [kg]"] == thesis.mass_kg
    assert table.loc["thesis", "body COM ahead of abdomen centre [mm]"] == thesis.com_m[0] * 1e3
    assert table.loc["insect", "total mass [kg]"] == MASS_MODELS["insect"].total_kg
