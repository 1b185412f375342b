"""The emergence study's cells, criterion and targets (chapter 10), on synthetic seeds with known gaits."""

import numpy as np
import pytest

from medaextra.analysis import footfalls, gait
from medaextra.control.controller import ADAPTIVE
from medaextra.control.presets import EMERGENT_ALPHA, EMERGENT_NEIGHBOUR_RATIO
from medaextra.experiments import emergence as E
from medaextra.experiments import selforg
from medaextra.experiments.results import SeedResult, SelforgResult
from tests.test_results import seed_record

TRIPOD = gait.TEMPLATES["tripod"]
GOOD = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0)
BAD = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0, jitter_s=0.05)


def result(n_good, n=10, speed=0.35, fell=()):
    seeds = []
    for i in range(n):
        rec = seed_record(i, GOOD if i < n_good else BAD, speed=speed) | {"fell": i in fell}
        seeds.append(SeedResult.from_json(rec))
    return SelforgResult(params=selforg.Cell(seconds=12.0), seeds=seeds)


def test_cells_are_the_emergent_preset_with_the_neighbour_gain_scaled_by_alpha():
    c = E.cell(alpha=0.06, ratio=0.5, mi=0.15)
    cp = c.controller_params()
    assert c.preset == "emergent" and cp.mi == 0.15 and cp.alpha == 0.06 and cp.feedback.neighbour_gain == 0.03
    assert dict(c.sim_params().__dict__)["foot_stiffness_n_m"] > 0  # compliant feet come with the preset
    adaptive = E.cell(alpha=ADAPTIVE).controller_params()
    assert adaptive.alpha == ADAPTIVE and adaptive.adaptation == "budget"
    with pytest.raises(ValueError, match="None does not mean adaptive"):
        E.cell(alpha=None)
    assert adaptive.feedback.neighbour_gain == pytest.approx(EMERGENT_ALPHA * EMERGENT_NEIGHBOUR_RATIO)
    control = E.cell(alpha=0.0).controller_params()
    assert control.feedback.neighbour_gain == 0 and control.gate.mode == "none"
    grid = E.scan_cells()
    assert len(grid) == len(E.SCAN_ALPHAS) * len(E.SCAN_RATIOS)
    with pytest.raises(ValueError, match="cell.ratio"):
        E.cell(ratio=-1.0)


def test_score_choose_and_heat():
    cells = {(0.01, 0.0): result(3), (0.01, 1.0): result(9, fell=(9,)), (0.02, 0.0): result(8, speed=0.2),
             (0.02, 1.0): result(8, speed=0.4)}
    assert E.score(cells[(0.01, 1.0)]) == 0.0  # a fall disqualifies the cell
    assert E.score(cells[(0.02, 0.0)]) == pytest.approx(0.8)
    assert E.choose(cells) == (0.02, 1.0)  # a tie goes to the faster cell
    h = E.heat(cells, E.score)
    assert list(h.index) == [0.01, 0.02] and list(h.columns) == [0.0, 1.0]
    assert h.loc[0.02, 1.0] == pytest.approx(0.8) and h.loc[0.01, 1.0] == 0.0


def test_keeps_pattern_and_class_share():
    r = result(7)
    assert E.keeps_pattern(r, np.array(TRIPOD)) == pytest.approx(0.7)
    assert E.keeps_pattern(r, np.array(gait.TEMPLATES["wave"])) == 0.0
    assert E.keeps_pattern(r, None) == 0.0
    mirrored = gait.mirror_phases(np.array(TRIPOD))
    assert E.keeps_pattern(r, mirrored) == pytest.approx(0.7)  # mirror images count
    assert E.class_share(r) == ("tripod", pytest.approx(0.7))


def test_target_rows_report_the_distance():
    assert E.target("x", 0.7, 0.9) == {"target": "x", "measured": 0.7, "required": "≥ 0.9", "met": False,
                                       "distance": pytest.approx(0.2)}
    assert E.target("y", 3.0, 5.0, larger_is_better=False)["met"] is True
    assert E.target("y", 3.0, 5.0, larger_is_better=False)["distance"] == 0.0
    missing = E.target("z", None, 5.0, larger_is_better=False)
    assert missing["met"] is False and missing["distance"] is None and missing["required"] == "≤ 5"


def test_the_chapters_tables_from_its_cells():
    scan = {(0.01, 0.0): result(3), (0.01, 1.0): result(5), (0.03, 0.0): result(7), (0.03, 1.0): result(9, speed=0.5)}
    assert E.nearest(scan, (0.028, 0.1)) == (0.03, 0.0)
    maps = E.heat_maps(scan)
    assert list(maps) == list(E.HEAT_MEASURES)
    assert maps["locked on the shared pattern (the criterion)"].loc[0.03, 1.0] == pytest.approx(E.score(scan[(0.03, 1.0)]))
    coupled, control = {0.1: result(8), 0.15: result(6)}, {0.1: result(2), 0.15: result(1)}
    t = E.mi_table(coupled, control)
    assert list(t.index) == ["emergent, MI 0.1", "alpha = 0 control, MI 0.1", "emergent, MI 0.15", "alpha = 0 control, MI 0.15"]
    assert t.loc["emergent, MI 0.1", "locked on it"] == pytest.approx(coupled[0.1].locked_in_cluster("measured"))
    row = E.adaptive_row(coupled[0.1])
    assert row["locked on the shared pattern"] == E.score(coupled[0.1]) and row["in it"] == E.class_share(coupled[0.1])[1]
    robust = E.robustness_table(result(7), {"friction 0.3": result(4, fell=(9,))}, np.array(TRIPOD))
    assert list(robust.index) == ["level floor (reference)", "friction 0.3"]
    assert robust.loc["friction 0.3", "falls"] == 1 and robust.loc["level floor (reference)", "keeps the pattern"] == pytest.approx(0.7)


def test_the_tripod_offsets_and_antiphase_of_a_pattern():
    assert np.allclose(E.tripod_offsets(np.array(TRIPOD)), 0.0)
    off = E.tripod_offsets(np.mod(np.array(TRIPOD) + np.array([0.3, 0, 0, -0.2, 0, 0]), 1.0))
    assert off[0] == pytest.approx(0.3) and off[3] == pytest.approx(-0.2)
    assert np.allclose(E.antiphase_errors(np.array(TRIPOD)), 0.0)  # a tripod keeps every pair in antiphase
    assert E.antiphase_errors(np.zeros(6)) == [0.5] * 5 and E.tripod_offsets(None) is None


def test_the_settle_sentence_names_the_runs_that_end_off_the_budget():
    from medaextra.control.learning import BudgetParams

    b = BudgetParams()
    assert E.settle_text({0.05: (0.02, b.budget + 0.01), 0.15: (b.floor, 0.3)}, b).startswith("Each ends within 0.02")
    text = E.settle_text({0.05: (0.02, b.budget + 0.01), 0.1: (0.036, b.budget + 0.021)}, b)
    assert "except at MI 0.1, whose error is still +0.021 from the budget" in text and "MI 0.05" not in text


def test_the_antiphase_sentence_names_the_pairs_near_and_far():
    assert E.antiphase_text(np.array(TRIPOD)) == "RF–LF, RM–LM, RH–LH, LM–LH and RM–RH are within 0.15 cycle of antiphase"
    off = np.array(TRIPOD, dtype=float)
    off[0] = np.mod(off[0] + 0.3, 1.0)  # the right fore leg 0.3 cycle off: only RF-LF leaves antiphase
    assert E.antiphase_text(off).endswith("; RF–LF (0.30 cycle) is not")
    just = np.array(TRIPOD) + np.array([0.0, 0.0, 0.151, 0.0, 0.0, 0.0])  # RH–LH and RM–RH just over 0.15
    assert E.antiphase_text(just).endswith("RH–LH (0.151 cycle) and RM–RH (0.151 cycle) are not")
    assert E.antiphase_text(np.zeros(6)).startswith("no pair is within 0.15 cycle")
    assert E.antiphase_text(None) == "no pattern is shared"


def test_targets_are_data_and_the_table_says_the_distance():
    names = [name for name, _, _ in E.TARGETS]
    assert len(names) == len(set(names)) == 15
    t = E.target_table({"speed at the operating point [BL/s]": 0.3, "falls (all cells above)": 0})
    assert list(t.index) == ["speed at the operating point [BL/s]", "falls (all cells above)"]  # in TARGETS order
    assert t.loc["speed at the operating point [BL/s]", "distance"] == pytest.approx(E.TARGET_SPEED_BL_S - 0.3)
    assert bool(t.loc["falls (all cells above)", "met"])
    with pytest.raises(ValueError, match="target_table.measured"):
        E.target_table({"world peace": 1.0})
    here, control = result(8), result(2)
    robust = E.robustness_table(here, {"knock LF half a cycle": result(5), "friction 0.3": result(4)}, np.array(TRIPOD))
    m = E.measured_targets(here, control, {0.1: E.class_share(here)}, np.array([0.7, 0.6]), 1.2, 0, {0.1: here},
                           3.0, None, robust)
    assert set(m) == set(names)  # every target measured (these synthetic seeds have no clean shares: None)
    assert m["clean footfalls: worst leg's share of one-swing cycles"] is None
    assert m["robust: worst share keeping the pattern"] == pytest.approx(0.4)  # the knock has its own target
    assert m["duty factor falls with MI (1 = yes)"] == 1.0 and m["middle leg disabled: median cycles to relock"] is None


def test_the_chapter_settings_robust_cells_and_walks_of_cells():
    from medaextra.control.learning import BudgetParams
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import walk

    p, b = preset("emergent"), BudgetParams()
    g = E.preset_glue(p, b)
    assert g["alpha"] == (p.alpha, "g") and g["w_a"] == (p.feedback.anterior_weight, "g") and g["budget"] == (b.budget, "g")
    assert g["class_max"][0] == gait.CLASS_DISTANCE_MAX and g["ratio"][0] == EMERGENT_NEIGHBOUR_RATIO
    cells = E.robust_cells(0.015, 1 / 3, at_s=10.0)
    assert len(cells) == 7 and all(c.controller_params() == E.cell(alpha=0.015, ratio=1 / 3).controller_params()
                                   for c in cells.values())
    assert cells["knock LF half a cycle"].perturbation == (("knock", "LF", 10.0),)
    assert cells["friction 1.0"].sim_params().foot_friction == 1.0 and cells["5° slope"].terrain == "slope"
    two = {"control": E.cell(alpha=0.0, seconds=6.0), "coupled": E.cell(seconds=6.0)}
    traces = E.cell_walks(two, seconds=1.5, seed=2, jobs=2)
    for name, c in two.items():
        alone = walk(c.controller_params(), seconds=1.5, seed=2, sim=c.sim_params())
        assert np.array_equal(traces[name].q, alone.q)


def test_the_neighbour_term_sentences():
    hi, lo = result(9, speed=0.4), result(1, speed=0.2)
    scan = {(a, r): (hi if r == 1 / 3 else lo) for a in E.SCAN_ALPHAS for r in E.SCAN_RATIOS}
    assert E.no_neighbour_text(scan, 0.9, 10) == "scores at most 0.10, lower by more than chance"
    assert E.no_neighbour_text(scan, 0.2, 10).startswith("scores at most 0.10, lower, though not by more than chance")
    assert E.no_neighbour_text(scan, 0.05, 10) == "scores as high (0.10)"
    assert E.strong_neighbour_worse(scan, hi) == [True] * len(E.SCAN_ALPHAS)  # g/alpha = 1 walks slower here
    assert E.strong_neighbour_worse(scan, lo) == [False] * len(E.SCAN_ALPHAS)


@pytest.mark.parametrize("fell, tilt, clear", [(False, 29.9, True), (False, 30.0, False), (True, 5.0, False)])
def test_an_open_loop_walk_is_clear_of_falling_only_with_half_the_fall_tilt_to_spare(fell, tilt, clear):
    from medaextra.sim.trace import FALL_TILT_DEG

    assert FALL_TILT_DEG == 60.0
    assert E.OpenLoop(speed_bl_s=0.5, cost_of_transport=1.0, fell=fell, max_tilt_deg=tilt).clear_of_falling is clear


def test_the_open_loop_tripod_reports_its_largest_tilt():
    ol = E.open_loop_tripod(seconds=2.0)
    assert 0.0 < ol.max_tilt_deg < 90.0 and ol.clear_of_falling and ol.speed_bl_s > 0


def test_the_open_loop_tripod_runs_on_the_simulator_of_the_body_named_at_its_mi(monkeypatch):
    from medaextra.control.presets import SPRING_SCHEDULE

    seen = []

    def walk(trajectories, period_s, seconds, params):
        seen.append(params)
        raise StopIteration

    monkeypatch.setattr(E, "open_loop_walk", walk)
    for body in ("emergent", "scheduled"):
        with pytest.raises(StopIteration):
            E.open_loop_tripod(seconds=2.0, mi=SPRING_SCHEDULE[-1][0], body=body)
    assert seen[0] == E.sim_for("emergent")
    assert seen[1].actuation.spring_nm_per_rad == SPRING_SCHEDULE[-1][1] != seen[0].actuation.spring_nm_per_rad
