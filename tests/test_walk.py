"""Walks on the floor: the imposed open-loop tripod and the closed-loop protocol."""

import numpy as np
import pytest

from medaextra.body import trajectories as T
from medaextra.data.footloops import analyse_recording
from medaextra.experiments import walk


@pytest.fixture(scope="module")
def traj():
    return T.metric_trajectories(analyse_recording().loops)


def test_open_loop_tripod_walks_forward(traj):
    w = walk.open_loop_walk(traj, period_s=0.8, seconds=2.0)
    assert w.failure is None
    assert w.forward_m > 0.2
    assert w.contact.shape == (200, 6)


def test_a_closed_loop_walk_and_its_summary():
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import Perturbation, summary, walk

    tr = walk(preset("corrected", alpha=0.1), seconds=4.0, seed=1, snapshots_at=(2.0,),
              perturbations=(Perturbation("knock", "LF", 3.5),))
    assert len(tr) == 400 and tr.t[-1] == 4.0 and list(tr.snapshots) == [2.0]
    s = summary(tr)
    assert s["alpha_final"] == [0.1] * 6 and len(s["touchdowns"]) == 6 and not s["fell"]
    np.testing.assert_array_equal(tr.targets[:99], np.broadcast_to(tr.targets[0], (99, 6, 3)))  # the start pose holds
    assert np.abs(np.diff(tr["cpg"][345:355, 3], axis=0)).max() > 5 * np.abs(np.diff(tr["cpg"][300:340, 3], axis=0)).max()
    assert s["stiffness_final"] is None and "stiffness" not in tr.signals  # no stiffness learner


def test_the_adapted_preset_learns_its_springs_from_the_feedback_onset_on():
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import sim_for, summary, walk

    p = preset("adapted")
    tr = walk(p, seconds=6.0, seed=1, sim=sim_for("adapted", mi=p.mi))
    k, imp, t = tr["stiffness"], p.impedance, tr.t
    assert k.shape == (600,) and np.all(k[t <= p.learning_start_s + 1e-9] == imp.start_nm_per_rad)
    assert np.all((k >= imp.low_nm_per_rad) & (k <= imp.high_nm_per_rad)) and np.ptp(k[t > 4.0]) > 1.0
    step = np.abs(np.diff(np.log(k)))  # at most rate x dt x (1 + |target|) per tick
    assert step.max() <= imp.rate_per_s * 0.01 * (1 + abs(imp.target)) + 1e-12
    assert summary(tr)["stiffness_final"] == k[-1]


def test_a_varied_robot_really_walks_varied():
    """Geometry and masses reach the simulator, the controller's force scale and its threshold."""
    from dataclasses import replace

    from medaextra.body.masses import THESIS_SCENE_MASSES
    from medaextra.body.robot import RobotGeometry
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import walk
    from medaextra.sim.physics import SimParams

    heavy = replace(THESIS_SCENE_MASSES, name="heavy feet", foot_kg=(2.0, 2.0, 2.0))
    base = walk(preset("corrected", alpha=0.1), seconds=1.5, seed=1)
    varied = walk(preset("corrected", alpha=0.1), seconds=1.5, seed=1, sim=SimParams(masses=heavy),
                  geometry=replace(RobotGeometry(), scale=4.5))
    assert varied.mass_kg == heavy.total_kg == base.mass_kg + 6.0
    assert varied.foot_force[-50:].sum(axis=1).mean() == pytest.approx(varied.weight_n, rel=0.1)
    assert not np.allclose(varied.q, base.q)


def test_a_load_pulse_reaches_the_controller_but_not_the_body():
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import PULSE_S, Perturbation, walk

    params = preset("corrected", alpha=0.1)
    plain = walk(params, seconds=3.2, seed=2)
    pulsed = walk(params, seconds=3.2, seed=2, perturbations=(Perturbation("pulse", "LM", 3.0, newtons=80.0),))
    k = int(np.searchsorted(plain.t, 3.0 - 1e-9))  # the tick at t = 3.0 s, where the pulse starts
    np.testing.assert_array_equal(plain.foot_force[:k + 1], pulsed.foot_force[:k + 1])  # the body feels nothing
    read = pulsed["force_bar"][:, 4] - plain["force_bar"][:, 4]  # LM
    assert read[k - 1] == 0 and read[k] == 80.0 / 4 and np.all(read[k + 1:k + 5] > 30)  # the average fills up
    assert np.all(read[k:k + int(round(PULSE_S / 0.01))] > 0)  # five ticks of pulse
    with pytest.raises(ValueError, match="Perturbation.newtons"):
        Perturbation("pulse", "LM", 3.0, newtons=float("nan"))


def test_walks_on_two_workers_are_the_walks_one_by_one():
    from medaextra.control import presets

    params = {("thesis", "0.1"): presets.preset("thesis", alpha=0.1), "corrected": presets.preset("corrected")}
    both = walk.walks(params, jobs=2, seconds=1.5, seed=3)
    assert list(both) == list(params) and [t.label for t in both.values()] == ["thesis, 0.1", "corrected"]
    for key, p in params.items():
        alone = walk.walk(p, seconds=1.5, seed=3)
        assert np.array_equal(both[key].q, alone.q) and np.array_equal(both[key]["cpg"], alone["cpg"])
    with pytest.raises(ValueError, match="walks.label"):
        walk.walks(params, seconds=1.5, label="x")
    with pytest.raises(ValueError, match=r"walks.params\['x'\]"):
        walk.walks({"x": "thesis"}, seconds=1.5)


def test_the_simulator_of_a_preset_follows_the_mi_only_where_the_preset_schedules_a_field():
    from medaextra.control.presets import SPRING_SCHEDULE
    from medaextra.experiments.walk import sim_for

    assert sim_for("scheduled").actuation.spring_nm_per_rad == dict(SPRING_SCHEDULE)[0.1]  # the preset's own MI
    assert sim_for("scheduled", mi=0.05).actuation.spring_nm_per_rad == SPRING_SCHEDULE[0][1]
    assert sim_for("scheduled", mi=0.13, foot_friction=1.0).foot_friction == 1.0
    assert sim_for("coordinated", mi=0.05) == sim_for("coordinated") == sim_for("coordinated", mi=0.13)
    with pytest.raises(ValueError, match="mi"):
        sim_for("scheduled", mi=float("nan"))
