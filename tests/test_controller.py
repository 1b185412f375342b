from dataclasses import replace

import numpy as np
import pytest

from medaextra import legs
from medaextra.body.masses import THESIS_SCENE_KG, mass_model
from medaextra.control import controller as C
from medaextra.control import presets as P
from medaextra.control.cpg import period, so2_step
from medaextra.control.feedback import FeedbackParams, ForceParams
from medaextra.experiments import walk as E


def _ctl(p):
    return C.Controller(p, C.build_model(p))


def _thesis(**kw):
    return replace(P.preset("thesis"), **kw)


def test_model_scale_and_threshold_are_the_originals():
    m = C.build_model(P.preset("thesis"))
    assert m.scale[0] == pytest.approx(0.032026, abs=1e-6) and m.threshold_n == pytest.approx(5.0)
    w = mass_model("insect").total_kg * 9.81
    ins = C.build_model(P.preset("corrected"), masses="insect")
    assert ins.scale[0] * w / 3 == pytest.approx(1.0)
    assert ins.threshold_n == pytest.approx(5.0 * w / (THESIS_SCENE_KG * 9.81))  # the original's 5 N on its scene
    assert ins.dt_s == 0.01 and ins.duty.shape == (6,)


def test_feedback_slows_a_loaded_leg():
    """Same CPG, constant load: a positive alpha lengthens the cycle (the leg holds in late stance)."""
    def cycle_len(alpha, load):
        ctl = _ctl(_thesis(alpha=alpha, learning_start_s=0.0, force=ForceParams(noise_n=0.0)))
        ctl.reset(np.random.default_rng(0))
        o1 = []
        for k in range(3000):
            ctl.step(np.full(6, load), t=0.01 * (k + 1), noise=np.zeros(6))
            o1.append(ctl.state.o[0, 0])
        o1 = np.array(o1[1000:])
        up = np.flatnonzero((o1[:-1] < 0) & (o1[1:] >= 0))
        return np.diff(up).mean() if len(up) > 1 else np.inf

    free = cycle_len(0.0, 50.0)
    loaded = cycle_len(0.05, 50.0)  # alpha * F_tilde = 0.05 * 50 N * 0.032 = 0.08
    assert free == pytest.approx(44.7, abs=1.0)
    assert loaded > free + 2


def test_learning_and_feedback_start_late():
    ctl = _ctl(_thesis(force=ForceParams(noise_n=0.0)))
    ctl.reset(np.random.default_rng(0))
    for k in range(400):
        t = 0.01 * (k + 1)
        out = ctl.step(np.full(6, 30.0), t, np.zeros(6))
        if t <= 3.0:
            assert np.all(ctl.state.alpha == 0) and np.all(out.feedback == 0)
    assert np.all(ctl.state.alpha > 0)


def test_the_step_is_pure():
    p = P.preset("corrected", alpha=0.1)
    m = C.build_model(p)
    s0 = C.initial_state(p, m, np.random.default_rng(3))
    inputs = C.Sensing(force_n=np.full(6, 20.0), noise_n=np.zeros(6), t=3.5)
    s1, out1 = C.controller_step(s0, inputs, m, p)
    s1b, out1b = C.controller_step(s0, inputs, m, p)
    assert s1.o.tobytes() == s1b.o.tobytes() and out1.targets.tobytes() == out1b.targets.tobytes()
    assert s0.o.tobytes() == C.initial_state(p, m, np.random.default_rng(3)).o.tobytes()  # s0 untouched
    with pytest.raises(AttributeError):
        s1.o = None  # frozen


def test_identical_and_random_initial_phases():
    s = _ctl(P.preset("thesis")).reset(np.random.default_rng(1))
    assert np.all(s.o == 0)
    b = _ctl(P.preset("corrected"))
    s1 = b.reset(np.random.default_rng(1)).o.copy()
    s2 = b.reset(np.random.default_rng(2)).o.copy()
    assert not np.allclose(s1, s2) and np.all(np.hypot(s1[:, 0], s1[:, 1]) > 0.7)


def test_online_kernel_switch_changes_the_targets():
    bug = C.build_model(P.preset("thesis"))
    fixed = C.build_model(_thesis(online_kernel="trained"))
    o = bug.network.centers[:, 5]
    assert fixed.denominators is None and bug.denominators is not None
    assert not np.allclose(bug.network.predict(o, bug.denominators), fixed.network.predict(o, fixed.denominators))


def test_short_closed_loop_run_is_bit_identical():
    p = P.preset("corrected", alpha=None)
    a = E.walk(p, seconds=1.0, seed=5)
    b = E.walk(p, seconds=1.0, seed=5)
    for name in ("q", "foot_force", "base_pos", "targets"):
        assert getattr(a, name).tobytes() == getattr(b, name).tobytes()
    for name in ("cpg", "alpha", "predicted"):
        assert a[name].tobytes() == b[name].tobytes()
    c = E.walk(p, seconds=1.0, seed=6)
    assert not np.array_equal(a["cpg"], c["cpg"])


def test_params_validation_and_overrides():
    with pytest.raises(ValueError, match=r"ControllerParams\.online_kernel"):
        C.ControllerParams(online_kernel="wide")
    with pytest.raises(ValueError, match=r"ControllerParams\.alpha"):
        C.ControllerParams(alpha=-0.1)
    with pytest.raises(ValueError, match=r"ControllerParams\.force"):
        C.ControllerParams(force=ForceParams(stand_window_s=(0.5, 2.0)))  # ends after the targets start
    with pytest.raises(ValueError, match="preset.name"):
        P.preset("fancy")
    p = P.with_overrides(P.preset("selforg"), (("gate.mode", "none"), ("mi", 0.1), ("feedback.neighbour_gain", 0.2)))
    assert p.gate.mode == "none" and p.mi == 0.1 and p.feedback.neighbour_gain == 0.2
    assert p.gate.descent_m_s == P.preset("selforg").gate.descent_m_s  # the rest of the group stays
    for bad in ("gate.shape", "gait", "mi.value"):
        with pytest.raises(ValueError, match=rf"with_overrides\.name = '{bad}'"):
            P.with_overrides(p, ((bad, 1),))
    with pytest.raises(ValueError, match=r"GateParams\.mode"):
        P.with_overrides(p, (("gate.mode", "sometimes"),))


def test_aligned_network_puts_the_hold_point_before_lift_off():
    p = P.preset("selforg")
    net = C.build_model(p).network
    o = np.tile([np.cos(np.radians(130.0)), np.sin(np.radians(130.0))], (6, 1)) * 0.9
    np.testing.assert_allclose(net.phase(o), 0.70 - p.hold_lead, atol=0.03)  # straight-line strokes: duty 0.70


@pytest.mark.slow
def test_a_fixed_swing_time_lowers_the_stance_share_with_mi():
    base = P.preset("selforg")
    assert base.swing_s is None and base.stance_duty == 0.70
    duties = []
    for mi in (0.02, 0.05, 0.1):
        p = replace(base, mi=mi, swing_s=0.2)
        assert p.period_s == pytest.approx(period(mi) * 0.01)
        assert p.stance_duty == pytest.approx(1 - 0.2 / p.period_s)  # swing 0.2 s, stance the rest
        net = C.build_model(p).network
        np.testing.assert_allclose(net.duty_factor, p.stance_duty, atol=1.0 / net.centers.shape[1])  # per centre
        duties.append(p.stance_duty)
    assert duties[0] > 5 / 6 - 0.02 and abs(duties[1] - 2 / 3) < 0.05 and abs(duties[2] - 0.5) < 0.06
    with pytest.raises(ValueError, match=r"ControllerParams\.swing_s.*stance share"):
        replace(base, mi=0.2, swing_s=0.3)  # longer than the 0.28-s period
    with pytest.raises(ValueError, match=r"ControllerParams\.swing_s.*trajectory='straight'"):
        replace(P.preset("corrected"), swing_s=0.2)


def test_standing_normalisation_reads_one_at_the_own_load():
    ctl = _ctl(replace(P.preset("selforg"), alpha=0.0, force=ForceParams(normalisation="standing", noise_n=0.0)))
    ctl.reset(np.random.default_rng(0))
    load = np.array([20.0, 40.0, 25.0, 22.0, 41.0, 24.0])
    out = None
    for k in range(150):
        out = ctl.step(load, 0.01 * (k + 1), np.zeros(6))
    np.testing.assert_allclose(out.force_tilde, 1.0, rtol=1e-9)


def test_knock_moves_a_cpg_half_a_cycle():
    ctl = _ctl(replace(P.preset("selforg"), alpha=0.0))
    ctl.reset(np.random.default_rng(2))
    before = ctl.state.o.copy()
    ctl.knock(3, 0.5)
    after = ctl.state.o
    np.testing.assert_array_equal(np.delete(after, 3, 0), np.delete(before, 3, 0))
    # the free-running CPG from the old state reaches the new one after half a period (to one step)
    cp = ctl.model.cpg
    per = period(params=cp)
    o = before[3:4]
    path = [o]
    for _ in range(int(round(per / 2)) + 1):
        o, _ = so2_step(o, cp, np.zeros((1, 2)))
        path.append(o)
    path = np.concatenate(path)
    step = np.linalg.norm(np.diff(path, axis=0), axis=1).max()
    assert np.linalg.norm(path[int(round(per / 2))] - after[3]) <= step
    np.testing.assert_allclose(np.tanh(ctl.state.a[3]), after[3], atol=1e-6)


def test_neighbour_rule_pushes_a_loaded_leg_on():
    """alpha F_i - g sum_j F_j: with neighbours loaded, the leg's feedback is weaker than its own load
    alone would make it."""
    base = replace(P.preset("selforg"), alpha=0.05, learning_start_s=0.0, targets_start_s=0.01,
                   force=ForceParams(normalisation="standing", stand_window_s=(0.0, 0.01), noise_n=0.0, window=1))

    def feedback(gain, load):
        ctl = _ctl(replace(base, feedback=FeedbackParams(rule="neighbour", neighbour_gain=gain)))
        ctl.reset(np.random.default_rng(0))
        ctl.step(np.full(6, 30.0), 0.005, np.zeros(6))  # standing window: each leg reads 1 at 30 N
        for k in range(4):
            ctl.step(load, 0.02 + 0.01 * k, np.zeros(6))
        a = ctl.state.a.copy()  # the feedback uses the previous tick's pre-activations
        return ctl.step(load, 0.07, np.zeros(6)).feedback, a

    load = np.array([30.0, 30.0, 0.0, 30.0, 0.0, 0.0])
    own, _ = feedback(0.0, load)
    mixed, a = feedback(0.01, load)
    drive = 0.05 * load / 30.0 - 0.01 * (legs.NEIGHBOURS @ (load / 30.0))
    np.testing.assert_allclose(mixed[:, 0], -drive * np.cos(a[:, 0]), rtol=1e-9)
    assert abs(mixed[0, 0]) < abs(own[0, 0])  # RF: its neighbours RM and LF carry load
