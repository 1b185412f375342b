"""The robot's geometry: the scene's lengths, five times the insect, joint limits, validation."""

import dataclasses

import numpy as np
import pytest

from medaextra.body import robot as m


def test_scene_geometry_matches_notes_section_2_4():
    g = m.RobotGeometry()
    assert g.body_length_m == pytest.approx(0.4265)
    feet = g.zero_pose_feet_m
    assert np.allclose(np.abs(feet[:3, 1]), [0.3978, 0.2981, 0.3725], atol=1e-3)
    assert np.allclose(feet[:3, [0, 2]], feet[3:, [0, 2]])
    assert np.allclose(feet[:3, 1], -feet[3:, 1])
    tc = g.tc_positions_m
    assert np.allclose(tc[:, 0], [0.2678, 0.1853, 0.1207] * 2)
    assert np.allclose(tc[:, 1], [-0.015] * 3 + [0.015] * 3)


def test_scene_lengths_are_five_times_the_insect_within_spread():
    cmp = m.compare_scene_to_insect()
    assert cmp.within_spread.all()
    # the fore tibia is the tibia alone; counting the tarsus there would break the match
    wrong = m.insect_scaled_lengths(5.0, tibia_includes_tarsus=(True, True, True))
    assert abs(wrong.loc[("fore", "tibia"), "length_m"] - 0.20025) > wrong.loc[("fore", "tibia"), "spread_m"]


def test_joint_limits_and_initial_pose():
    g = m.RobotGeometry()
    lim = np.degrees(g.joint_limits)
    assert lim.shape == (6, 3, 2)
    assert np.allclose(lim[:, 0], [-70, 70]) and np.allclose(lim[:, 1], [-70, 70])
    assert np.allclose(lim[0, 2], [-130, -20]) and np.allclose(lim[1, 2], [-140, 0])
    pose = np.degrees(g.initial_pose)
    assert np.allclose(pose[0], [30, 10, -60]) and np.allclose(pose[5], [-40, 10, -60])
    assert np.all((g.initial_pose >= g.joint_limits[..., 0]) & (g.initial_pose <= g.joint_limits[..., 1]))


@pytest.mark.parametrize("field, value, match", [
    ("scale", -1.0, r"RobotGeometry\.scale = -1\.0 is invalid: must be in \[1, 20\]"),
    ("femur_m", (0.1, 0.0, 0.1), r"RobotGeometry\.femur_m = \(0\.1, 0\.0, 0\.1\) is invalid: must be all finite and > 0"),
    ("tibia_m", (0.1, 0.1), r"RobotGeometry\.tibia_m = .* must be a tuple of 3 values"),
    ("tc_x_m", (0.1, 0.2, 0.3), r"RobotGeometry\.tc_x_m = .* strictly decreasing"),
    ("coxa_m", (0.02, 1e300, 0.02), r"RobotGeometry\.coxa_m = 1e\+300 is invalid: must be in \(0, 1\]"),
    ("tibia_m", (0.2, 0.2, 2.0), r"RobotGeometry\.tibia_m = 2\.0 is invalid"),
    ("tc_x_m", (1e300, 0.2, 0.1), r"RobotGeometry\.tc_x_m = 1e\+300 is invalid: must be in \[-1, 1\]"),
    ("tc_limits_rad", (1.0, -1.0), r"RobotGeometry\.tc_limits_rad = \(1\.0, -1\.0\) .* low < high"),
    ("initial_pose_rad", ((0.0, 0.0, 0.0),) * 3, r"RobotGeometry\.initial_pose_rad = .*\(fore FTi: 0\.0000 rad"),
])
def test_geometry_validation_names_field_and_value(field, value, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(m.RobotGeometry(), **{field: value})


def test_geometry_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.RobotGeometry().scale = 4.0


def test_the_scene_constants_follow_from_the_tables():
    from medaextra.body.masses import CONTACT_THRESHOLD_FRACTION, THESIS_SCENE_KG
    from medaextra.body.robot import BODY_LENGTH_M

    assert THESIS_SCENE_KG == pytest.approx(18.0242, abs=1e-12)  # §2.4
    assert CONTACT_THRESHOLD_FRACTION * THESIS_SCENE_KG * 9.81 == pytest.approx(5.0)  # §4.3 step 7
    assert BODY_LENGTH_M == pytest.approx(5 * 97.7e-3)  # 5 x Table 4.1


def test_scale_scales_the_robot_and_is_bounded():
    RobotGeometry = m.RobotGeometry
    import re
    from dataclasses import replace

    from medaextra.body.urdf import urdf_text
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import walk

    base = RobotGeometry()
    small = replace(base, scale=4.0)
    assert base.length_factor == 1.0 and base.body_cylinders is base.body
    np.testing.assert_allclose(small.leg_lengths_m, base.leg_lengths_m * 0.8)
    np.testing.assert_allclose(small.tc_positions_m, base.tc_positions_m * 0.8)
    assert small.body_length_m == pytest.approx(base.body_length_m * 0.8)
    assert small.reference_body_length_m == pytest.approx(0.8 * base.reference_body_length_m)
    lengths = [re.findall(r'length="([0-9.e-]+)"', urdf_text(g)) for g in (base, small)]
    assert len(lengths[0]) == len(lengths[1]) and lengths[0] != lengths[1]
    assert float(lengths[1][0]) == pytest.approx(0.8 * float(lengths[0][0]))
    walks = [walk(preset("corrected", alpha=0.1), seconds=1.5, seed=1, geometry=g) for g in (base, small)]
    assert walks[0].distance_m != walks[1].distance_m
    assert walks[1].body_length_m == small.reference_body_length_m
    for bad in (0.5, 21.0, 1e300, float("nan")):
        with pytest.raises(ValueError, match="RobotGeometry.scale"):
            replace(base, scale=bad)


def test_derived_arrays_are_computed_once_and_read_only():
    geo = m.RobotGeometry()
    for name in ("segment_lengths_m", "joint_limits_by_segment", "leg_lengths_m", "tc_positions_m", "joint_limits"):
        value = getattr(geo, name)
        assert getattr(geo, name) is value, name
        with pytest.raises(ValueError, match="read-only"):
            value[0] = 0.0
    bigger = dataclasses.replace(geo, scale=10.0)
    assert np.allclose(bigger.leg_lengths_m, 2 * geo.leg_lengths_m)
