"""Terrains: the ground is where ``height_at`` says, the robot is released just above it, forces are measured on it."""

import math

import numpy as np
import pytest

from medaextra.body.kinematics import forward
from medaextra.sim.physics import Actuation, SimParams
from medaextra.sim.terrain import Plane, Rough, Slope
from medaextra.sim.world import Simulator

POINTS = np.array([[0.0, 0.0], [0.3, -0.2], [-0.4, 0.25], [1.5, 1.0]])


def ray_heights(sim: Simulator, points: np.ndarray) -> np.ndarray:
    """Where a ray cast down from 2 m (below the robot, held at 3 m) meets the ground."""
    pb = sim.pybullet
    hits = sim.call(pb.rayTestBatch, [[x, y, 2.0] for x, y in points], [[x, y, -5.0] for x, y in points])
    assert all(h[0] in sim.ground_ids for h in hits)
    return np.array([h[3][2] for h in hits])


@pytest.mark.parametrize("terrain", [Plane(), Slope(angle_deg=8.0), Slope(angle_deg=-5.0), Rough(), Rough(seed=3)])
def test_the_ground_is_where_height_at_says(terrain):
    with Simulator(SimParams(mode="held", terrain=terrain, held_height_m=3.0)) as sim:
        np.testing.assert_allclose(ray_heights(sim, POINTS), terrain.height_at(POINTS[:, 0], POINTS[:, 1]),
                                   atol=1e-6)


def test_a_slope_rises_along_x():
    s = Slope(angle_deg=10.0)
    assert s.height_at(1.0, 0.0) == pytest.approx(math.tan(math.radians(10.0)))
    assert s.height_at(np.zeros(3), np.arange(3.0)).tolist() == [0.0, 0.0, 0.0]
    assert Plane().height_at(np.ones((2, 3)), 0.0).shape == (2, 3)


def test_on_a_slope_the_robot_is_released_above_the_ground_and_stands_on_it():
    terrain = Slope(angle_deg=6.0)
    with Simulator(SimParams(mode="free", terrain=terrain)) as sim:
        feet = forward(sim.pose, sim.geometry)
        z = sim.base_height_for(sim.pose)
        gaps = z + feet[:, 2] - sim.geometry.foot_diameter_m / 2 - terrain.height_at(feet[:, 0], feet[:, 1])
        assert gaps.min() == pytest.approx(sim.params.release_clearance_m, abs=1e-12)  # the lowest foot
        for _ in range(100):
            obs = sim.step()
        assert obs.failure is None
        assert obs.foot_force.sum() == pytest.approx(sim.weight_n * math.cos(math.radians(6.0)), rel=0.1)


def test_rough_ground_has_its_blocks_where_it_says_and_the_robot_stands_on_it():
    r = Rough(max_height_m=0.01, seed=5)
    h = r.heights()
    assert h.shape == (80, 80) and h.min() == 0.0 and h.max() == pytest.approx(0.01)
    assert len(np.unique(h)) == 11 and np.array_equal(h, Rough(seed=5).heights())
    assert not np.array_equal(h, Rough(seed=6).heights())
    rng = np.random.default_rng(0)
    i, j = rng.integers(0, r.cells, (2, 30))
    centres = np.c_[(i + 0.5) * r.block_m - r.extent_m / 2, (j + 0.5) * r.block_m - r.extent_m / 2]
    np.testing.assert_array_equal(r.height_at(centres[:, 0], centres[:, 1]), h[i, j])
    assert r.height_at(5.0, 0.0) == 0.0  # level floor outside the square
    with Simulator(SimParams(mode="held", terrain=r, held_height_m=3.0)) as sim:
        np.testing.assert_allclose(ray_heights(sim, centres), h[i, j], atol=1e-6)
    with Simulator(SimParams(mode="free", terrain=r, actuation=Actuation(mode="spring"))) as sim:
        for _ in range(150):
            obs = sim.step()
        assert obs.failure is None and obs.foot_force.sum() == pytest.approx(sim.weight_n, rel=0.03)
        assert obs.contact.all()  # compliant joints put every foot down on the uneven blocks
    with pytest.raises(ValueError, match=r"Rough\.block_m"):
        Rough(block_m=0.105)
    with pytest.raises(ValueError, match=r"Rough\.max_height_m"):
        Rough(max_height_m=0.0)


@pytest.mark.parametrize("terrain", [Plane(), Slope(angle_deg=8.0), Rough(seed=3)])
def test_the_height_under_one_point_is_height_at_as_a_float(terrain):
    for x, y in POINTS:
        h = terrain.height_under(float(x), float(y))
        assert type(h) is float and h == float(terrain.height_at(x, y))
