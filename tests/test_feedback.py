"""Force pre-processing, feedback rules, hold point and touch-down gate."""

from dataclasses import replace

import numpy as np
import pytest

from medaextra import legs
from medaextra.body.kinematics import forward
from medaextra.body.masses import mass_model
from medaextra.control import controller as C
from medaextra.control import presets as P
from medaextra.control import feedback as F


def test_thesis_force_scale_is_the_originals():
    thesis = mass_model("thesis").total_kg
    assert F.ForceParams().scale(thesis) == pytest.approx(0.032026, abs=1e-6)
    w = mass_model("insect").total_kg * 9.81
    assert F.ForceParams(normalisation="tripod").scale(mass_model("insect").total_kg) * w / 3 == pytest.approx(1.0)


def test_filtered_force_is_the_moving_average_of_the_last_samples():
    buf = np.zeros((6, 4))
    for k, v in enumerate([4.0, 8.0, 12.0, 16.0, 20.0]):
        buf, f_bar = F.filtered_force(buf, np.full(6, v))
    np.testing.assert_allclose(f_bar, (8 + 12 + 16 + 20) / 4)
    np.testing.assert_array_equal(buf[0], [8, 12, 16, 20])


def test_rules_and_the_cpg_input():
    alpha, f = np.full(6, 0.05), np.array([1.0, 1.0, 0.0, 1.0, 0.0, 0.0])
    np.testing.assert_array_equal(F.FeedbackParams().drive(alpha, f), alpha * f)
    nb = F.FeedbackParams(rule="neighbour", neighbour_gain=0.01)
    np.testing.assert_allclose(nb.drive(alpha, f), alpha * f - 0.01 * (legs.NEIGHBOURS @ f))
    a = np.array([[0.3, -0.2]] * 6)
    s = F.cpg_input(np.full(6, 0.1), a)
    np.testing.assert_allclose(s[0], [-0.1 * np.cos(0.3), -0.1 * np.sin(-0.2)])
    assert set(F.RULES) == {"local", "neighbour", "tegotae"}
    with pytest.raises(ValueError, match=r"FeedbackParams\.rule"):
        F.FeedbackParams(rule="owaki")
    with pytest.raises(ValueError, match=r"FeedbackParams\.neighbour_gain"):
        F.FeedbackParams(neighbour_gain=-1.0)


def test_tegotae_rule_weighs_each_neighbour_by_its_position():
    alpha = np.full(6, 0.03)
    p = F.FeedbackParams(rule="tegotae", neighbour_gain=0.02, anterior_weight=0.7, posterior_weight=0.1,
                         contralateral_weight=0.2)
    for j, leg in enumerate(legs.LEGS):  # a unit load on one leg at a time reaches exactly its neighbours
        f = np.zeros(6)
        f[j] = 1.0
        expect = alpha * f
        i_front = {"RM": "RF", "RH": "RM", "LM": "LF", "LH": "LM"}  # leg -> the leg in front
        for i, other in enumerate(legs.LEGS):
            if i_front.get(other) == leg:  # j is the leg in front of i
                expect[i] -= 0.02 * 0.7
            if i_front.get(leg) == other:  # j is the leg behind i
                expect[i] -= 0.02 * 0.1
        expect[legs.MIRROR_INDEX[j]] -= 0.02 * 0.2
        np.testing.assert_allclose(p.drive(alpha, f), expect, err_msg=leg)
    # equal weights of 1 are the neighbour rule; mirror-symmetric whatever the weights
    ones = F.FeedbackParams(rule="tegotae", neighbour_gain=0.02, anterior_weight=1, posterior_weight=1,
                            contralateral_weight=1)
    f = np.array([0.9, 1.3, 0.2, 0.0, 1.1, 0.7])
    np.testing.assert_allclose(ones.drive(alpha, f),
                               F.FeedbackParams(rule="neighbour", neighbour_gain=0.02).drive(alpha, f))
    m = legs.MIRROR_INDEX
    np.testing.assert_allclose(p.drive(alpha, f[m]), p.drive(alpha, f)[m])
    np.testing.assert_allclose(p.weights().sum(axis=1), [0.3, 1.0, 0.9, 0.3, 1.0, 0.9])
    for name in ("anterior_weight", "posterior_weight", "contralateral_weight"):
        with pytest.raises(ValueError, match=rf"FeedbackParams\.{name}"):
            F.FeedbackParams(**{name: -0.1})


def test_hold_point_of_a_loaded_unit():
    assert F.hold_point(0.05) is None  # a light load only slows the rhythm
    assert F.hold_point(0.12) == pytest.approx(124, abs=1.5)  # an independent computation: 124 / 130 / 134 deg
    assert F.hold_point(0.2) == pytest.approx(130, abs=1.5)
    assert F.hold_point(0.3) == pytest.approx(134, abs=1.5)


def _selforg_model(**kw):
    p = replace(P.preset("selforg"), alpha=0.0, **kw)
    return p, C.build_model(p)


def test_gate_holds_a_cpg_entering_stance_without_touch_down():
    p, m = _selforg_model(gate=F.GateParams(mode="hold"))
    net = m.network
    o_prev = net.centers[:, -1].copy()  # just before touch-down (phase 0.99) on every leg
    o_new = net.centers[:, 0].copy()  # the next step would be in stance
    args = (net.phase(o_prev), net.phase(o_new))
    held, _, hold_time = F.gate(o_prev, o_prev, np.zeros(6), o_new, o_new, *args, np.zeros(6, bool), m.duty,
                                m.start_state, p.gate, 0.01)
    np.testing.assert_array_equal(held, o_prev)
    assert np.all(hold_time == 0.01)
    released, _, _ = F.gate(o_prev, o_prev, np.zeros(6), o_new, o_new, *args, np.ones(6, bool), m.duty,
                            m.start_state, p.gate, 0.01)  # touch-down: no hold
    np.testing.assert_array_equal(released, o_new)


def test_held_foot_descends_at_the_set_speed_up_to_the_limit():
    p, m = _selforg_model()
    targets = m.network.predict(m.network.centers[:, -1])[:, :3]
    hold = np.array([0.05, 0.0, 0.2, 1.0, 0.0, 0.0])  # s held
    low = F.lowered(targets, hold, p.gate)
    dz = forward(targets)[:, 2] - forward(low)[:, 2]
    np.testing.assert_allclose(dz, [0.005, 0.0, 0.02, 0.03, 0.0, 0.0], atol=1e-9)
    np.testing.assert_array_equal(low[hold == 0], targets[hold == 0])


def test_params_validation():
    for cls, field, value in ((F.ForceParams, "window", 0), (F.ForceParams, "normalisation", "weight"),
                              (F.GateParams, "mode", "open"), (F.GateParams, "timeout_s", 0.0)):
        with pytest.raises(ValueError, match=rf"{cls.__name__}\.{field}"):
            cls(**{field: value})


def test_a_new_rule_is_one_function_and_one_name(monkeypatch):
    """The seam: register a drive under a name and the controller runs it."""
    def crosstalk_drive(alpha, f_tilde, params):
        return alpha * (f_tilde - f_tilde.mean())

    monkeypatch.setitem(F.RULES, "crosstalk", crosstalk_drive)
    p = replace(P.preset("corrected", alpha=0.2), feedback=F.FeedbackParams(rule="crosstalk"),
                force=F.ForceParams(noise_n=0.0), learning_start_s=0.0)
    ctl = C.Controller(p, C.build_model(p))
    ctl.reset(np.random.default_rng(0))
    load = np.array([40.0, 10.0, 30.0, 20.0, 50.0, 0.0])
    ctl.step(load, 0.01, np.zeros(6))  # alpha becomes 0.2 after this tick
    a, alpha = ctl.state.a.copy(), ctl.state.alpha.copy()
    out = ctl.step(load, 0.02, np.zeros(6))
    expected = F.cpg_input(alpha * (out.force_tilde - out.force_tilde.mean()), a)
    np.testing.assert_allclose(out.feedback, expected, rtol=1e-12)
    assert np.all(alpha == 0.2) and np.abs(out.feedback).max() > 0
