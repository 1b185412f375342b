"""Phase mechanisms: Tegotae on the phase, Cruse's rules, the touch-down reset, the orbit."""

from dataclasses import replace

import numpy as np
import pytest

from medaextra.control import coordination as K
from medaextra.control.controller import build_model, controller_step, initial_state, Sensing
from medaextra.control.networks import network_for
from medaextra.control.presets import preset
from medaextra.legs import LEGS

DUTY = np.full(6, 0.6)
PERIOD = 0.45
DT = 0.01


@pytest.mark.parametrize("field, value", [("rule", "walknet"), ("weighting", "even"), ("own_gain", -1.0),
                                          ("cruse_gain", np.nan), ("rule1_contralateral", 1),
                                          ("hold_timeout_s", 0.0), ("rule2_delay_s", 2.0), ("reset", "yes"),
                                          ("antiphase_weight", -1.0), ("antiphase_window", 0.0),
                                          ("antiphase_window", 0.6), ("antiphase_max_duty", 0.0),
                                          ("antiphase_max_duty", 1.5)])
def test_bad_parameters_name_the_field(field, value):
    with pytest.raises(ValueError, match=f"CoordinationParams.{field}"):
        K.CoordinationParams(**{field: value})


def test_reset_thresholds_must_leave_a_hysteresis():
    with pytest.raises(ValueError, match="reset_down"):
        K.CoordinationParams(reset_up=0.2, reset_down=0.2)


def test_weights_normalised_per_leg_and_back_to_front_weighs_the_leg_behind_most():
    owaki = K.CoordinationParams(weighting="owaki").weights()
    i = {leg: n for n, leg in enumerate(LEGS)}
    assert owaki[i["LM"], i["LF"]] == 0.7 and owaki[i["LM"], i["LH"]] == 0.1 and owaki[i["LM"], i["RM"]] == 0.2
    assert owaki[i["LF"]].sum() == pytest.approx(0.3)  # the fore leg has no leg in front: lopsided
    for weighting in ("normalised", "back-to-front"):
        np.testing.assert_allclose(K.CoordinationParams(weighting=weighting).weights().sum(axis=1), 1.0)
    btf = K.CoordinationParams(weighting="back-to-front").weights()
    assert btf[i["LM"], i["LH"]] > btf[i["LM"], i["LF"]]


def test_owaki_angle_maps_stance_to_the_second_half_circle():
    psi = np.array([0.0, 0.3, 0.6 - 1e-12, 0.6, 0.8, 1.0 - 1e-12])
    theta = K.owaki_angle(psi, DUTY)
    np.testing.assert_allclose(theta, [np.pi, 1.5 * np.pi, 2 * np.pi, 0.0, 0.5 * np.pi, np.pi], atol=1e-9)


def test_tegotae_holds_a_leg_at_its_standing_load_just_at_lift_off():
    """own_gain 1, F_tilde 1, no neighbour load: the shift cancels the free advance dt / T at theta = 2 pi."""
    p = K.CoordinationParams(rule="tegotae", own_gain=1.0, neighbour_gain=0.0)
    psi = np.full(6, 0.6 - 1e-9)
    shift = K.tegotae_shift(psi, DUTY, np.ones(6), PERIOD, DT, p)
    np.testing.assert_allclose(shift, -DT / PERIOD, rtol=1e-6)
    assert np.all(K.tegotae_shift(psi, DUTY, np.zeros(6), PERIOD, DT, p) == 0)
    early = K.tegotae_shift(np.full(6, 0.1), DUTY, np.ones(6), PERIOD, DT, p)
    assert np.all(early > 0)  # a loaded leg is hurried through early stance (cos theta < 0)


def test_neighbour_load_pushes_a_held_leg_on():
    p = K.CoordinationParams(rule="tegotae", own_gain=1.0, neighbour_gain=1.0)
    psi = np.full(6, 0.55)
    alone = K.tegotae_shift(psi, DUTY, np.eye(6)[0] * 2, PERIOD, DT, p)
    helped = K.tegotae_shift(psi, DUTY, np.full(6, 2.0), PERIOD, DT, p)
    assert helped[0] > alone[0]


def test_cruse_rule1_holds_the_leg_in_front_of_a_swinging_leg():
    p = K.CoordinationParams(rule="cruse", rule1_contralateral=False)
    psi = np.full(6, 0.3)
    psi[LEGS.index("LH")] = 0.8  # swinging
    _, blocked = K.cruse_rates(psi, DUTY, PERIOD, p)
    assert blocked.tolist() == [leg == "LM" for leg in LEGS]
    _, blocked = K.cruse_rates(psi, DUTY, PERIOD, replace(p, rule1_contralateral=True))
    assert blocked.tolist() == [leg in ("LM", "RH") for leg in LEGS]
    lm = LEGS.index("LM")
    prev = psi.copy()
    prev[lm] = 0.6 - 1e-4  # about to lift off
    out, moved, _, _, held, _ = K.coordinated(prev, prev + DT / PERIOD, DUTY, np.ones(6), np.zeros(6), np.ones(6, bool),
                                           np.zeros(6), PERIOD, DT, p)
    assert out[lm] == prev[lm] and moved[lm] and held[lm] == DT


def test_cruse_rule1_hold_ends_after_the_timeout():
    p = K.CoordinationParams(rule="cruse", rule1_contralateral=False, hold_timeout_s=0.05)
    psi = np.full(6, 0.3)
    psi[LEGS.index("LH")], psi[LEGS.index("LM")] = 0.8, 0.6 - 1e-4
    out, _, _, _, held, _ = K.coordinated(psi, psi + DT / PERIOD, DUTY, np.ones(6), np.zeros(6), np.ones(6, bool),
                                       np.full(6, 0.05), PERIOD, DT, p)
    assert out[LEGS.index("LM")] > 0.6 and held[LEGS.index("LM")] == 0


def test_half_cycle_target_excites_a_leg_whose_partner_nears_half_a_cycle_past_lift_off():
    p = K.CoordinationParams(rule="cruse", rule2_contra=0.0, rule3_contra=0.0, rule2_weight=0.0, rule3_weight=0.0,
                             antiphase_weight=2.0, antiphase_window=0.1)
    psi = np.full(6, 0.35)  # late stance (stance share 0.58 > excite_from): no excitation but the target's
    lf, rf = LEGS.index("LF"), LEGS.index("RF")
    psi[rf] = np.mod(DUTY[rf] + 0.45, 1.0)  # RF lifted off 0.45 cycle ago: inside [0.4, 0.5)
    rate, _ = K.cruse_rates(psi, DUTY, PERIOD, p)
    assert rate[lf] == 1.0 + p.cruse_gain * 2.0  # exactly one partner in the window
    assert np.all(np.delete(rate, lf) == 1.0)
    psi[rf] = np.mod(DUTY[rf] + 0.5, 1.0)  # half a cycle past: the window has closed
    rate, _ = K.cruse_rates(psi, DUTY, PERIOD, p)
    np.testing.assert_array_equal(rate, 1.0)
    off = replace(p, antiphase_weight=0.0)  # off: the rates of the rules without it, bit for bit
    psi = np.random.default_rng(3).uniform(0, 1, (50, 6))
    np.testing.assert_array_equal(K.cruse_rates(psi, DUTY, PERIOD, off)[0],
                                  K.cruse_rates(psi, DUTY, PERIOD, replace(off, antiphase_window=0.3))[0])


def test_half_cycle_target_acts_only_on_legs_whose_stance_share_is_below_its_bound():
    p = K.CoordinationParams(rule="cruse", antiphase_weight=0.5)
    psi = np.random.default_rng(4).uniform(0, 1, (200, 6))
    without = K.cruse_rates(psi, DUTY, PERIOD, replace(p, antiphase_weight=0.0))[0]
    always = K.cruse_rates(psi, DUTY, PERIOD, p)[0]
    assert np.any(always != without)  # the target moves some legs at these phases
    # a bound at or below the legs' stance share: the rules without the target, bit for bit
    np.testing.assert_array_equal(K.cruse_rates(psi, DUTY, PERIOD, replace(p, antiphase_max_duty=DUTY.min()))[0], without)
    # above it: the target at every stance share, bit for bit
    np.testing.assert_array_equal(K.cruse_rates(psi, DUTY, PERIOD, replace(p, antiphase_max_duty=DUTY.max() + 0.01))[0],
                                  always)
    mixed = np.array([0.5, 0.5, 0.5, 0.7, 0.7, 0.7])  # right legs below 2/3, left legs above
    on = K.cruse_rates(psi, mixed, PERIOD, replace(p, antiphase_max_duty=2 / 3))[0]
    np.testing.assert_array_equal(on[:, :3], K.cruse_rates(psi, mixed, PERIOD, p)[0][:, :3])
    np.testing.assert_array_equal(on[:, 3:], K.cruse_rates(psi, mixed, PERIOD, replace(p, antiphase_weight=0.0))[0][:, 3:])


def test_cruse_excitation_only_speeds_late_stance():
    p = K.CoordinationParams(rule="cruse", rule2_contra=0.0, rule3_contra=0.0)
    psi = np.full(6, 0.45)  # every leg late in stance: rule 3 from the leg in front
    rate, _ = K.cruse_rates(psi, DUTY, PERIOD, p)
    assert np.all(rate >= 1)
    assert rate[LEGS.index("LH")] > 1 and rate[LEGS.index("LF")] == 1  # no leg in front of LF, rule 2 idle
    rate, _ = K.cruse_rates(np.full(6, 0.1), DUTY, PERIOD, p)
    np.testing.assert_array_equal(rate, 1.0)  # early stance runs at the CPG's pace


def test_no_mechanism_leaves_the_phase_alone():
    p = K.CoordinationParams()
    assert not p.active
    prev, new = np.linspace(0, 0.9, 6), np.linspace(0, 0.9, 6) + 0.02
    out, moved, *_ = K.coordinated(prev, new, DUTY, np.ones(6), np.zeros(6), np.ones(6, bool), np.zeros(6),
                                   PERIOD, DT, p)
    assert out is new and not moved.any()


def test_reset_fires_once_per_touch_down():
    p = K.CoordinationParams(reset=True)
    psi = np.full(6, 0.95)  # late swing
    lp, armed, held = np.zeros(6), np.ones(6, bool), np.zeros(6)
    fired = []
    for load in [0.0, 1.0, 1.0, 1.0]:
        out, moved, lp, armed, held, _ = K.coordinated(psi, psi + 0.001, DUTY, np.full(6, load), lp, armed, held,
                                                    PERIOD, DT, p)
        fired.append(bool(moved[0] and out[0] == 0.0))
    assert fired == [False, False, True, False]  # low-passed 0, 0.2, 0.36 (>= 0.25: reset), then disarmed
    assert not armed[0]


def test_orbit_puts_a_phase_back_on_the_limit_cycle():
    params = replace(preset("emergent"), coordination=K.CoordinationParams(rule="cruse"))
    net = network_for(params)
    orbit = K.Orbit.of(net.phase, params.mi)
    psi = np.array([0.0, 0.13, 0.42, 0.5, 0.77, 0.99])
    o = orbit.at(psi)
    back = net.phase(o)
    d = np.mod(back - psi + 0.5, 1.0) - 0.5
    assert np.max(np.abs(d)) < 0.01
    radius = np.hypot(*orbit.states[0, 1:-1].T)
    assert np.all(np.abs(np.hypot(o[:, 0], o[:, 1]) - radius.mean()) < 3 * radius.std() + 0.02)


def test_controller_runs_a_phase_mechanism_only_after_the_feedback_onset():
    params = replace(preset("emergent"), coordination=K.CoordinationParams(rule="cruse"))
    plain = preset("emergent")
    model, model_plain = build_model(params), build_model(plain)
    assert model.orbit is not None and model_plain.orbit is None
    rng = np.random.default_rng(3)
    s1 = initial_state(params, model, rng)
    s2 = initial_state(plain, model_plain, np.random.default_rng(3))
    for k in range(400):
        t = (k + 1) * 0.01
        sense = Sensing(force_n=np.full(6, 30.0), noise_n=np.zeros(6), t=t)
        s1, _ = controller_step(s1, sense, model, params)
        s2, _ = controller_step(s2, sense, model_plain, plain)
        if t <= params.learning_start_s:
            np.testing.assert_array_equal(s1.o, s2.o)
    assert not np.array_equal(s1.o, s2.o)


def test_with_every_leg_present_the_neighbours_are_the_body_s():
    from medaextra.legs import ANTERIOR, CONTRALATERAL, POSTERIOR

    for present in (None, np.ones(6, bool)):
        a, p, c = K.neighbour_matrices(present)
        assert a is ANTERIOR and p is POSTERIOR and c is CONTRALATERAL


def test_without_the_middle_legs_fore_and_hind_legs_are_neighbours():
    present = np.array([leg not in ("RM", "LM") for leg in LEGS])
    a, p, c = K.neighbour_matrices(present)
    i = LEGS.index
    assert a[i("RH"), i("RF")] == 1 and a[i("LH"), i("LF")] == 1 and a.sum() == 2  # the hind legs' leg in front
    np.testing.assert_array_equal(p, a.T)
    assert c[i("RF"), i("LF")] == 1 and c[i("RH"), i("LH")] == 1 and c.sum() == 4  # the middle legs' pair is gone
    a, p, c = K.neighbour_matrices(np.array([leg != "RF" for leg in LEGS]))  # one fore leg lost
    assert a[i("RM"), :].sum() == 0 and a[i("RH"), i("RM")] == 1 and a.sum() == 3
    assert c[i("LF"), :].sum() == 0 and c[:, i("RF")].sum() == 0 and c.sum() == 4


def test_a_leg_without_load_for_a_cycle_is_lost_to_the_rules_and_comes_back_with_load():
    p = K.CoordinationParams(rule="cruse", rule1_contralateral=False)
    rh, rm = LEGS.index("RH"), LEGS.index("RM")
    psi = np.full(6, 0.3)
    psi[rh] = 0.8  # RH swings: it holds RM at the end of its stance (rule 1) while the rules see it
    psi[rm] = 0.6 - 1e-4
    load = np.ones(6)
    load[rh] = 0.0

    def tick(unloaded, load=load):
        out, _, _, _, _, unloaded = K.coordinated(psi, psi + DT / PERIOD, DUTY, load, np.zeros(6), np.ones(6, bool),
                                                  np.zeros(6), PERIOD, DT, p, unloaded)
        return out, unloaded

    out, unloaded = tick(np.zeros(6))
    assert out[rm] == psi[rm] and unloaded[rh] == DT and unloaded[rm] == 0.0  # held; RH's time without load runs
    out, unloaded = tick(np.full(6, PERIOD))  # RH has carried nothing for a whole cycle: lost, RM lifts off
    assert out[rm] > psi[rm]
    out, unloaded = tick(np.full(6, PERIOD), load=np.ones(6))  # RH loaded again: back, and holding RM
    assert out[rm] == psi[rm] and unloaded[rh] == 0.0
    never = replace(p, absent_after_cycles=0.0)
    out, *_ = K.coordinated(psi, psi + DT / PERIOD, DUTY, load, np.zeros(6), np.ones(6, bool), np.zeros(6), PERIOD,
                            DT, never, np.full(6, 10 * PERIOD))
    assert out[rm] == psi[rm]  # 0: never lost
    out, _, _, _, _, none = K.coordinated(psi, psi + DT / PERIOD, DUTY, load, np.zeros(6), np.ones(6, bool),
                                          np.zeros(6), PERIOD, DT, p)
    assert out[rm] == psi[rm] and none is None  # without the time (the reduced model): no leg is ever lost


@pytest.mark.parametrize("field,value", [("absent_after_cycles", -1.0), ("absent_after_cycles", 101.0),
                                         ("absent_load", -0.1), ("absent_load", float("nan"))])
def test_bad_lost_leg_settings_are_refused_naming_them(field, value):
    with pytest.raises(ValueError, match=field):
        K.CoordinationParams(**{field: value})


@pytest.mark.slow
def test_on_the_ground_no_leg_of_the_winner_is_ever_lost_and_a_folded_leg_is():
    from medaextra.experiments.coordination import winner_cells
    from medaextra.experiments.selforg import Cell
    from medaextra.experiments.walk import walk

    class Longest:
        def __init__(self):
            self.unloaded, self.period = np.zeros(6), None

        def before(self, k, t, sim, policy):
            st = policy.controller.state
            if st is not None and st.unloaded_s is not None:
                self.unloaded = np.maximum(self.unloaded, st.unloaded_s)
                self.period = policy.controller.model.period_s

        def after(self, k, t, sim, obs):
            pass

    for cell, lost in ((Cell(preset="scheduled", seconds=8.0), ()),
                       (replace(winner_cells(4.0, preset="scheduled")["one leg off"], seconds=8.0), ("RF",))):
        longest = Longest()
        walk(cell.controller_params(), seconds=8.0, seed=1, sim=cell.sim_params(), perturbations=cell.perturbations(),
             hooks=(longest,))
        gone = [leg for leg, s in zip(LEGS, longest.unloaded) if s >= cell.controller_params().coordination.absent_after_cycles * longest.period]
        assert gone == list(lost), (longest.unloaded, longest.period)
