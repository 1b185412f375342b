import subprocess
import sys

import numpy as np
import pytest

from medaextra.body.kinematics import forward, start_pose
from medaextra.sim import render
from medaextra.sim.frames import rpy_from_quat
from medaextra.sim.physics import SimParams
from medaextra.sim.world import SimulationFailure, Simulator


def _rollout(ticks: int = 60) -> np.ndarray:
    """A short free-mode rollout with moving targets; returns all observations as one array."""
    with Simulator(SimParams(mode="free")) as sim:
        base = sim.pose.copy()
        rows = []
        for k in range(ticks):
            obs = sim.step(base + 0.2 * np.sin(2 * np.pi * k / 30.0))
            rows.append(np.concatenate([obs.q.ravel(), obs.qd.ravel(), obs.tau.ravel(), obs.foot_force,
                                        obs.base_pos, obs.base_quat, obs.base_vel]))
    return np.array(rows)


def test_same_inputs_give_bit_identical_rollouts():
    a, b = _rollout(), _rollout()
    assert a.tobytes() == b.tobytes()


def test_bit_identical_across_processes():
    code = ("import hashlib, sys; sys.path.insert(0, %r); from tests.test_world import _rollout; "
            "print(hashlib.sha256(_rollout().tobytes()).hexdigest())")
    import hashlib
    from pathlib import Path

    root = str(Path(__file__).resolve().parent.parent)
    out = subprocess.run([sys.executable, "-c", code % root], capture_output=True, text=True, check=True, cwd=root)
    assert out.stdout.strip() == hashlib.sha256(_rollout().tobytes()).hexdigest()


def test_held_mode_keeps_the_body_still_and_feet_off_the_floor():
    with Simulator(SimParams(mode="held")) as sim:
        for _ in range(50):
            obs = sim.step()
        assert obs.base_pos[2] == pytest.approx(SimParams().held_height_m)
        assert not obs.contact.any() and np.all(obs.foot_force == 0)
        np.testing.assert_allclose(obs.feet_in_body_frame(), forward(obs.q), atol=1e-6)
        np.testing.assert_allclose(obs.q, start_pose(), atol=2e-3)


def test_free_mode_stands_on_six_feet():
    with Simulator(SimParams(mode="free")) as sim:
        for _ in range(150):
            obs = sim.step()
        assert obs.contact.all()
        assert obs.foot_force.sum() == pytest.approx(sim.weight_n, rel=0.02)
        assert 0.12 < obs.base_pos[2] < 0.15
        assert np.abs(np.degrees(obs.rpy[:2])).max() < 1.0
        assert obs.t == pytest.approx(1.5)


def test_observation_shapes():
    with Simulator() as sim:
        obs = sim.step()
    assert obs.q.shape == obs.qd.shape == obs.tau.shape == obs.foot_pos.shape == (6, 3)
    assert obs.foot_force.shape == obs.contact.shape == (6,)
    assert obs.base_quat.shape == (4,) and obs.rpy.shape == (3,)


def test_flip_and_sinking_are_reported():
    with Simulator(SimParams(mode="free")) as sim:
        sim.set_base_pose([0, 0, 0.3], [1.0, 0.0, 0.0, 0.0])  # upside down
        with pytest.raises(SimulationFailure, match="flipped"):
            sim.step()
        with pytest.raises(SimulationFailure, match="stopped after a failure"):
            sim.step()
    with Simulator(SimParams(mode="free", on_failure="flag")) as sim:
        sim.set_base_pose([0, 0, -0.2])
        obs = sim.step()
        assert obs.failure is not None and "through the floor" in obs.failure


def test_bad_targets_and_params_are_clear_errors():
    with Simulator() as sim:
        with pytest.raises(ValueError, match="targets"):
            sim.step(np.full((6, 3), np.nan))
    with pytest.raises(ValueError, match=r"SimParams\.mode = 'flying' is invalid"):
        SimParams(mode="flying")
    with pytest.raises(ValueError, match=r"SimParams\.substeps"):
        SimParams(substeps=0)
    with pytest.raises(ValueError, match=r"SimParams\.masses = 'granite' is invalid"):
        SimParams(masses="granite")


def test_servo_respects_the_velocity_limit():
    with Simulator() as sim:
        target = sim.pose.copy()
        target[:, 0] += 0.6
        speeds = []
        for _ in range(10):
            speeds.append(np.abs(sim.step(target).qd[:, 0]).max())
        assert max(speeds) <= SimParams().actuation.max_velocity_rad_s * 1.01
        assert max(speeds) > 0.5 * SimParams().actuation.max_velocity_rad_s


def test_rpy_of_a_known_rotation():
    half = np.radians(30) / 2
    np.testing.assert_allclose(rpy_from_quat([0, 0, np.sin(half), np.cos(half)]), [0, 0, np.radians(30)], atol=1e-12)


def test_snapshot_is_an_rgb_picture():
    with Simulator(SimParams(mode="free")) as sim:
        img = render.snapshot(sim, width=64, height=48)
    assert img.shape == (48, 64, 3) and img.dtype == np.uint8
    assert img.std() > 5  # not a blank frame


def test_compliant_joints_stand_with_symmetric_loads():
    from medaextra.sim.physics import Actuation

    with Simulator(SimParams(mode="free", actuation=Actuation(mode="spring"))) as sim:
        for _ in range(200):
            obs = sim.step()
    f = obs.foot_force
    assert f.sum() == pytest.approx(sim.weight_n, rel=0.03)
    np.testing.assert_allclose(f[:3], f[3:], rtol=0.1)  # left and right share alike (stiff servo: up to 2x)
    assert 0.12 < obs.base_pos[2] < 0.15
    with pytest.raises(ValueError, match=r"Actuation\.mode"):
        Actuation(mode="hydraulic")


def _swing_lag(reference):
    """Held robot, compliant joints, one joint driven by a ramp: RMS tracking error, rad."""
    from medaextra.sim.physics import Actuation

    p = SimParams(mode="held", actuation=Actuation(mode="spring", damper_reference=reference))
    with Simulator(p) as sim:
        target = sim.pose.copy()
        err = []
        for _ in range(30):
            target[1, 0] += 0.02  # 2 rad/s on RM TC
            obs = sim.step(target)
            err.append(target[1, 0] - obs.q[1, 0])
        return float(np.sqrt(np.mean(np.square(err))))


def test_spring_damper_tracks_the_feed_forward_velocity():
    """Damping towards rest brakes a moving joint; tracking the targets' own velocity does not."""
    lag_ff, lag_zero = _swing_lag("feedforward"), _swing_lag("zero")
    assert 0 < lag_ff < 0.8 * lag_zero
    from medaextra.sim.physics import Actuation

    with pytest.raises(ValueError, match=r"Actuation\.damper_reference"):
        Actuation(damper_reference="ahead")


def test_compliant_feet_sink_by_their_load_over_the_stiffness():
    with Simulator(SimParams(mode="free")) as sim:
        for _ in range(150):
            rigid = sim.step()
    k = 2e4
    with Simulator(SimParams(mode="free", foot_stiffness_n_m=k, foot_damping_n_s_m=600.0)) as sim:
        for _ in range(150):
            soft = sim.step()
    assert soft.foot_force.sum() == pytest.approx(sim.weight_n, rel=0.02)
    sink = rigid.foot_pos[:, 2] - soft.foot_pos[:, 2]  # the rigid contact holds a foot at its radius
    np.testing.assert_allclose(sink, soft.foot_force / k, atol=2e-4)  # F = k x, per foot
    assert np.ptp(soft.foot_force) < np.ptp(rigid.foot_force)  # the load spreads over the legs
    with pytest.raises(ValueError, match=r"SimParams\.foot_damping_n_s_m"):
        SimParams(foot_stiffness_n_m=k)
    with pytest.raises(ValueError, match=r"SimParams\.foot_stiffness_n_m"):
        SimParams(foot_stiffness_n_m=float("nan"), foot_damping_n_s_m=1.0)


class _FreshAngles(Simulator):
    """The spring reads the joint angles from pybullet before every substep (what the simulator did
    before it kept the angles the last observation read)."""

    def _apply_spring(self) -> None:
        self._q_read = None
        super()._apply_spring()


def _spring_walk(cls, teleport: bool) -> list[np.ndarray]:
    from medaextra.sim.physics import Actuation

    rows = []
    with cls(SimParams(mode="free", actuation=Actuation(mode="spring"))) as sim:
        pb = sim.pybullet
        for k in range(60):
            if teleport and k == 30:  # a joint moved from outside, through call(): the kept angles go
                sim.call(pb.resetJointState, sim.robot, int(sim.joint_ids[0, 1]), 0.4, 0.0)
            obs = sim.step(sim.pose + 0.1 * np.sin(0.2 * k))
            rows.append(np.concatenate([obs.q.ravel(), obs.foot_force, obs.base_pos]))
    return rows


@pytest.mark.parametrize("teleport", [False, True])
def test_kept_joint_angles_give_the_same_bits_as_reading_them_again(teleport):
    kept, fresh = _spring_walk(Simulator, teleport), _spring_walk(_FreshAngles, teleport)
    assert all(np.array_equal(a, b) for a, b in zip(kept, fresh))


def test_engine_time_is_part_of_the_step_time():
    with Simulator(SimParams(mode="free")) as sim:
        assert sim.engine_s == 0.0 and sim.step_s == 0.0
        for _ in range(20):
            sim.step()
        assert 0.0 < sim.engine_s < sim.step_s
        before = sim.engine_s
        sim.step_bare(10)
        assert sim.engine_s > before and sim.tick == 30


def test_the_springs_stiffness_can_change_between_ticks():
    """A softer body sags further under its own weight; the stiffness is given on the 18-kg scene."""
    from medaextra.sim.physics import Actuation

    heights = {}
    for k in (60.0, 300.0):
        with Simulator(SimParams(mode="free", actuation=Actuation(mode="spring"))) as sim:
            obs = sim.step(stiffness=k)
            assert sim.spring_nm_per_rad == pytest.approx(k)
            for _ in range(150):
                obs = sim.step()
            heights[k] = obs.base_pos[2]
            assert sim.spring_nm_per_rad == pytest.approx(k)  # kept while no new one comes
    assert heights[60.0] < heights[300.0] - 0.001
    with Simulator(SimParams(mode="free", actuation=Actuation(mode="spring", spring_nm_per_rad=60.0))) as sim:
        for _ in range(151):
            obs = sim.step()
        assert obs.base_pos[2] == heights[60.0]  # the same bits as a body built with that spring
        sim.step(stiffness=300.0)
        sim.reset()
        assert sim.spring_nm_per_rad == pytest.approx(60.0)  # a reset forgets the stiffness sent
    with Simulator(SimParams(mode="free", actuation=Actuation(mode="spring"))) as sim:
        with pytest.raises(ValueError, match=r"Simulator\.stiffness"):
            sim.step(stiffness=-5.0)
    with Simulator(SimParams(mode="free")) as sim:
        with pytest.raises(ValueError, match=r"Simulator\.stiffness = 100.0 is invalid: must be None"):
            sim.step(stiffness=100.0)


def test_spring_torques_are_numpys_clip_of_the_spring_law():
    from medaextra.sim.physics import Actuation

    sent = []
    with Simulator(SimParams(mode="free", actuation=Actuation(mode="spring"))) as sim:
        pb = sim.pybullet

        class _Recorder:  # what the simulator hands to pybullet, passed on unchanged
            def __getattr__(self, name):
                return getattr(pb, name)

            def setJointMotorControlArray(self, *args, **kwargs):
                if kwargs.get("forces") is not None and args[2] == pb.TORQUE_CONTROL:
                    sent.append(list(kwargs["forces"]))
                return pb.setJointMotorControlArray(*args, **kwargs)

        sim._pb = _Recorder()
        q = [s[0] for s in pb.getJointStates(sim.robot, sim._joint_list, physicsClientId=sim.client)]
        far = sim.pose.ravel().copy()
        far[:6] += np.array([2.0, -2.0, 1e-3, -1e-3, 0.0, np.nan])  # saturated both ways, small, none, NaN
        sim.targets = far.reshape(6, 3)
        sim._q_read = q
        sim._apply_spring()
    k, m = sim._spring, sim._tau_max
    expected = np.clip(k * (far - np.array(q)), -m, m)
    got = np.array(sent[-1])
    assert got[0] == m and got[1] == -m and np.isnan(got[5])  # the bound both ways; a NaN stays NaN
    np.testing.assert_array_equal(got, expected)
