from dataclasses import replace

import numpy as np
import pytest

from medaextra.control import presets as P
from medaextra.control.controller import ControllerParams


def test_every_named_preset_builds_and_an_unknown_one_names_them_all():
    for name in P.PRESETS:
        assert isinstance(P.preset(name), ControllerParams)
    with pytest.raises(ValueError, match="'thesis', 'corrected', 'selforg', 'emergent'"):
        P.preset("tripod")


def test_emergent_is_selforg_at_the_operating_point():
    s, e = P.preset("selforg"), P.preset("emergent")
    assert e.mi == P.EMERGENT_MI and e.alpha == P.EMERGENT_ALPHA and e.swing_s == P.EMERGENT_SWING_S
    assert e.feedback.rule == "tegotae"
    assert e.feedback.neighbour_gain == pytest.approx(P.EMERGENT_ALPHA * P.EMERGENT_NEIGHBOUR_RATIO)
    assert e.adaptation == "budget" and s.adaptation == "dual-rate"
    # the rest is the selforg preset's
    assert replace(e, mi=s.mi, alpha=s.alpha, swing_s=None, feedback=s.feedback, adaptation=s.adaptation) == s
    assert 0.5 < e.stance_duty < 0.6  # a 0.2-s swing of a 0.45-s CPG period
    assert P.preset("emergent", alpha=0.06).feedback.neighbour_gain == pytest.approx(0.06 * P.EMERGENT_NEIGHBOUR_RATIO)


def test_emergent_alpha_zero_switches_every_load_coupling_off():
    c = P.preset("emergent", alpha=0)
    assert c.alpha == 0 and c.feedback.neighbour_gain == 0
    assert c.gate.mode == "none" and c.gate.descent_m_s == 0
    drive = c.feedback.drive(np.full(6, c.alpha), np.linspace(0.0, 3.0, 6))
    assert np.all(drive == 0)
    assert P.uncoupled(P.preset("emergent")) == c


def test_with_overrides_reaches_into_groups_and_names_unknown_fields():
    p = P.with_overrides(P.preset("emergent"), [("gate.mode", "hold"), ("mi", 0.15)])
    assert p.gate.mode == "hold" and p.mi == 0.15
    with pytest.raises(ValueError, match="gate.colour"):
        P.with_overrides(p, [("gate.colour", 1)])


def test_the_neighbour_gain_reads_the_same_in_the_preset_the_study_and_the_explorer():
    from medaextra.experiments import emergence as E
    from medaextra.explore import ExploreParams

    for a in (0.015, 0.03, 0.07):
        g = P.neighbour_gain_for(a)
        assert g == round(a / 3, 6)
        assert P.preset("emergent", alpha=a).feedback.neighbour_gain == g
        assert E.cell(alpha=a).controller_params().feedback.neighbour_gain == g
        assert ExploreParams(alpha=a).controller_params().feedback.neighbour_gain == g
    assert P.neighbour_gain_for(0.03, 1.0) == 0.03


def test_a_preset_is_its_base_plus_named_changes():
    """Every entry's changes, applied on its base's parameters one by one, give the preset; a preset
    differs from its base only in the fields it names."""
    from dataclasses import fields

    from medaextra.control.controller import ADAPTIVE

    for name, entry in P.REGISTRY.items():
        params = P.preset(name)
        if entry.base is None:
            assert params == ControllerParams() and params.alpha == ADAPTIVE
            continue
        base = P.preset(entry.base)
        changed = {f.name for f in fields(ControllerParams) if getattr(params, f.name) != getattr(base, f.name)}
        named = {change[0].split(".")[0] for change in entry.controller}
        if entry.neighbour_ratio is not None:
            named.add("feedback")  # the neighbour gain follows alpha
        assert changed <= named, (name, changed - named)
    assert P.sim_changes("thesis") == () and P.sim_changes("selforg") == P.COMPLIANT_JOINTS
    assert P.sim_changes("emergent") == P.COMPLIANT_JOINTS + P.SOFT_FEET


def test_alpha_left_out_is_the_presets_own_and_adaptive_is_named():
    from medaextra.control.controller import ADAPTIVE

    assert P.preset("thesis").alpha == ADAPTIVE and P.preset("corrected", None).alpha == ADAPTIVE
    assert P.preset("selforg").alpha == P.SELFORG_ALPHA and P.preset("emergent").alpha == P.EMERGENT_ALPHA
    adaptive = P.preset("emergent", ADAPTIVE)
    assert adaptive.adaptive and adaptive.adaptation == "budget"
    # an adaptive emergent cell keeps the neighbour gain of the preset's own alpha
    assert adaptive.feedback.neighbour_gain == P.neighbour_gain_for(P.EMERGENT_ALPHA)
    assert not P.preset("selforg").adaptive and P.preset("selforg", ADAPTIVE).adaptation == "dual-rate"
    for bad in ("sometimes", -0.1, float("nan")):
        with pytest.raises(ValueError, match="alpha"):
            P.preset("selforg", bad)
    with pytest.raises(ValueError, match="None does not mean adaptive"):
        ControllerParams(alpha=None)


def test_the_neighbour_rule_overrides():
    p = P.with_overrides(P.preset("selforg"), P.neighbour_rule(0.01))
    assert p.feedback.rule == "neighbour" and p.feedback.neighbour_gain == 0.01
    assert P.neighbour_rule(0.02, "tegotae") == (("feedback.rule", "tegotae"), ("feedback.neighbour_gain", 0.02))


def test_coordinated_is_the_emergent_body_with_cruses_rules_and_no_load_into_the_cpgs():
    c, e = P.preset("coordinated"), P.preset("emergent")
    assert c.coordination.rule == "cruse" and c.alpha == 0 and c.feedback.neighbour_gain == 0
    assert c.gate == e.gate and c.mi == e.mi and c.swing_s == e.swing_s  # the touch-down gate stays
    assert c.feedback.rule == "local" and c.adaptation == e.adaptation
    assert P.sim_changes("coordinated") == P.sim_changes("emergent")
    assert P.preset("coordinated", alpha=0.0) == c  # its own alpha: the same experiment, so the same cache key
    assert P.with_overrides(e, P.MECHANISMS["Cruse's rules"][1]) == c  # the chapter's mechanism of that name
    assert P.preset("emergent", alpha=0.0).coordination.rule == "none"  # the control: every coupling off


def test_every_mechanism_is_a_valid_change_of_the_emergent_preset():
    for name, (about, changes) in P.MECHANISMS.items():
        params = P.with_overrides(P.preset("emergent"), changes)
        assert about and params.mi == P.EMERGENT_MI, name
        if dict(changes).get("alpha") == 0.0:
            assert params.feedback.neighbour_gain == 0.0 and params.coordination.active, name


def test_a_scheduled_field_follows_the_mi_and_only_the_scheduled_preset_has_one():
    knots = ((0.05, 100.0), (0.1, 200.0), (0.15, 400.0))
    assert [P.scheduled_value(knots, m) for m in (0.01, 0.05, 0.075, 0.1, 0.125, 0.15, 0.5)] == \
        pytest.approx([100.0, 100.0, 150.0, 200.0, 300.0, 400.0, 400.0])
    # the winner's controller with the partners' half-cycle target, on another body
    assert P.preset("scheduled") == P.with_overrides(P.preset("coordinated"), P.PARTNER_TARGET)
    assert P.preset("scheduled").coordination.antiphase_max_duty == pytest.approx(2 / 3)
    field, schedule = P.REGISTRY["scheduled"].sim_schedule[0]
    assert field == "actuation.spring_nm_per_rad" and schedule == P.SPRING_SCHEDULE
    for mi, spring in P.SPRING_SCHEDULE:
        assert P.sim_changes("scheduled", mi) == P.sim_changes("coordinated") + ((field, spring),)
    assert P.sim_changes("scheduled") == P.sim_changes("scheduled", P.preset("scheduled").mi)  # the preset's own MI
    for name in P.PRESETS:
        if name != "scheduled":  # no other preset's simulator depends on the MI
            assert P.sim_changes(name, 0.02) == P.sim_changes(name) == P.sim_changes(name, 0.3)


@pytest.mark.parametrize("knots, mi, words", [
    ((), 0.1, "schedule"), (((0.1, 1.0), (0.05, 2.0)), 0.1, "strictly rising"), (((0.1, float("inf")),), 0.1, "finite values"),
    (((0.1, "x"),), 0.1, "pairs of numbers"), (((0.1, 1.0),), 0.0, "positive finite"), (((0.1, 1.0),), float("nan"), "mi")])
def test_a_bad_schedule_or_mi_names_the_owner(knots, mi, words):
    with pytest.raises(ValueError, match="owner") as err:
        P.scheduled_value(knots, mi, "owner")
    assert words in str(err.value)
