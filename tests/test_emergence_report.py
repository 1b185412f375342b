"""Chapter 10's glue (experiments.emergence_report), on synthetic seeds with known gaits: each sentence
follows its numbers."""

import numpy as np
import pandas as pd
import pytest

from medaextra.analysis import gait, stats
from medaextra.control.learning import BudgetParams
from medaextra.experiments import emergence as E
from medaextra.experiments import emergence_report as R
from medaextra.experiments import selforg
from medaextra.experiments.results import SeedResult, SelforgResult
from tests.test_emergence import BAD, GOOD
from tests.test_results import seed_record


def result(n_good, n=10, speed=0.35, fell=(), **fields):
    """``n`` seeds, the first ``n_good`` locked on a tripod; ``fields`` set on every seed (a list: per seed)."""
    seeds = []
    for i in range(n):
        extra = {k: (v[i] if isinstance(v, list) and len(v) == n else v) for k, v in fields.items()}
        rec = seed_record(i, GOOD if i < n_good else BAD, speed=speed) | {"fell": i in fell} | extra
        seeds.append(SeedResult.from_json(rec))
    return SelforgResult(params=selforg.Cell(seconds=12.0), seeds=seeds)


def test_the_scan_names_its_top_cell_and_whether_the_operating_point_is_it():
    scan = {(0.01, 0.0): result(2), (0.03, 0.0): result(7), (0.03, 1.0): result(10)}
    assert R.scores_above(scan, (0.01, 0.0)) == [(0.03, 1.0)]  # 10 of 10 against 2 of 10: more than chance
    assert R.scores_above(scan, (0.03, 0.0)) == []  # 10 against 7 of 10: the intervals overlap
    g = R.scan_glue(scan, (0.03, 1.0), (0.03, 0.0))
    assert g["top_score"] == (1.0, ".2f") and g["here_score"] == (0.7, ".2f") and g["n_cells"] == (3, "d")
    assert g["here_verdict"].startswith("no cell of the scan scores higher by more than chance over 10 seeds")
    assert R.scan_glue(scan, (0.03, 1.0), (0.03, 1.0))["here_verdict"] == "it is that cell"
    assert R.closest_template(scan) == pytest.approx(min(r.median_class_distance("measured") for r in scan.values()))


@pytest.mark.parametrize("n_w, verdict", [(10, "scores higher, by more than chance, than"),
                                          (5, "scores within chance of"), (0, "scores lower")])
def test_the_swapped_weights_are_compared_by_chance_not_by_value(n_w, verdict):
    here = result(10 if n_w == 0 else 2 if n_w == 10 else 6)
    assert R.weights_glue(result(n_w), here)["w_verdict"].startswith(verdict)


def test_the_coupling_verdict_follows_the_two_shares():
    em = {mi: result(9) for mi in E.CLASS_MIS}
    control = {mi: result(1) for mi in E.CLASS_MIS}
    assert R.coupled(em, control, 0.1) and not R.coupled(control, em, 0.1)
    g = R.control_glue(em, control, 0.1)
    assert g["coupling_verdict"].startswith("What locks with coupling is the coupling's doing")
    assert g["em_score_1"] == (0.9, ".2f") and g["mi_2"] == (0.15, "g")
    assert R.control_glue(em, em, 0.1)["coupling_verdict"].startswith("Over 10 seeds the two shares")


def test_duties_classes_and_their_glue():
    duty = {0.05: 0.7, 0.1: 0.6, 0.15: 0.5}
    em = {mi: result(9 if mi == 0.1 else 3, contact_duty_factor=[d] * 6, commanded_duty_factor=[d + 0.05] * 6)
          for mi, d in duty.items()}
    measured, commanded = R.duties(em)
    assert measured.shape == commanded.shape == (3, 6)
    np.testing.assert_allclose(measured.mean(axis=1), [0.7, 0.6, 0.5])
    classes = {mi: E.class_share(em[mi]) for mi in E.CLASS_MIS}
    assert R.class_count(classes, 0.8) == 1 and R.class_count(classes, 0.95) == 0
    g = R.duty_glue(classes, measured, commanded)
    assert g["cduty_0"] == (pytest.approx(0.75), ".2f") and "MI 0.1: tripod in 90%" in g["classes"]
    assert g["n_classes"] == (1, "d")  # 0.9 of the seeds at MI 0.1 hold the target share 0.8, 0.3 elsewhere do not


def test_robustness_glue_names_what_keeps_the_pattern_and_what_fell():
    robust = {"insect masses": result(5, fell=(0, 1), undefined=[["contact_duty_factor"]] * 1 + [[]] * 9),
              "friction 0.3": result(9)}
    assert R.early_falls(robust) == {"insect masses": 1, "friction 0.3": 0}
    table = pd.DataFrame({"keeps the pattern": [1.0, 0.5, 0.9], "falls": [0, 2, 0]},
                         index=["level floor (reference)", "insect masses", "friction 0.3"])
    g = R.robust_glue(robust, table, 10, 10.0, None, 4.0)
    assert g["kept"] == "friction 0.3" and g["fell"] == "insect masses (2 of 10)"
    assert g["insect_fell"] == (2, "d") and g["insect_early"] == (1, "d")
    assert "does not return" in g["knock_sentence"] and g["relock_sentence"] == "with RM disabled it relocks in 4 cycles"


def test_the_cost_of_transport_ratio_is_against_the_open_loop_tripod():
    here = result(5, cost_of_transport=[1.0, 3.0, 2.0, 2.0, 50.0] * 2)  # one slow seed in five
    ol = E.OpenLoop(speed_bl_s=0.8, cost_of_transport=0.5, fell=False, max_tilt_deg=3.0)
    assert R.median_cot(here) == 2.0  # the median: the slow seeds do not move it
    assert R.cot_ratio(here, ol) == pytest.approx(4.0)
    assert R.cot_ratio(here, E.OpenLoop(speed_bl_s=0.0, cost_of_transport=None, fell=False, max_tilt_deg=1.0)) is None
    g = R.cot_glue(here, ol)
    assert g["cot"] == (2.0, ".2f") and g["ol_tilt"] == (3.0, ".0f") and g["fall_tilt"] == (60.0, ".0f")


def test_the_gain_glue_reads_rising_errors_settled_gains_and_the_per_leg_gains():
    alphas = E.SCAN_ALPHAS
    cells = {(mi, a): result(5, error_rate=a * (1 if mi != 0.15 else -1) + 0.1) for mi in E.CLASS_MIS for a in alphas}
    curves = R.error_curves(cells)
    assert list(curves) == list(E.CLASS_MIS)
    np.testing.assert_allclose(curves[0.05][0], alphas)
    np.testing.assert_allclose(curves[0.05][1], np.array(alphas) + 0.1)
    per_leg = result(5, alpha_final=[0.02, 0.05, 0.01, 0.02, 0.04, 0.01])
    assert R.middle_above(per_leg) and not R.middle_above(result(5, alpha_final=[0.05, 0.04, 0.01, 0.02, 0.04, 0.01]))
    adaptive = {mi: result(5, alpha_final=[0.03] * 6, error_rate=0.12) for mi in E.CLASS_MIS}
    settle = R.settled(adaptive)
    assert settle[0.1] == (pytest.approx(0.03), pytest.approx(0.12))
    g = R.gain_glue(per_leg, curves, settle, BudgetParams())
    assert g["rising"] == "MI 0.05, MI 0.1" and g["pl_middle"] == (pytest.approx(0.045), ".3f")
    assert g["settle_verdict"] == E.settle_text(settle, BudgetParams())


def test_the_pattern_glue_and_the_fore_legs_verdict():
    tripod = np.array(gait.TEMPLATES["tripod"], float)
    g = R.pattern_glue(tripod)
    assert g["fore_offset"] == "0.00 (RF) and 0.00 (LF)" and g["pattern"].startswith("RF ")
    assert R.pattern_glue(None) == {"fore_offset": "-", "pattern": "-", "antiphase": "no pattern is shared"}
    assert not R.fore_legs_furthest(tripod) and not R.fore_legs_furthest(None)
    fore_off = tripod + np.array([0.3, 0.05, 0.0, 0.0, 0.05, 0.0])
    assert R.fore_legs_furthest(fore_off)
    assert not R.fore_legs_furthest(tripod + np.array([0.3, 0.35, 0.0, 0.0, 0.0, 0.0]))  # RM further off than RF


def test_the_adaptive_table_has_fixed_and_adaptive_rows_per_mi_then_the_dual_rate_learner():
    fixed = {mi: result(5 + k) for k, mi in enumerate(E.CLASS_MIS)}  # each MI its own share: 0.5, 0.6, 0.7
    adaptive = {mi: result(2 + k) for k, mi in enumerate(E.CLASS_MIS)}  # 0.2, 0.3, 0.4
    table = R.adaptive_table(fixed, adaptive, result(1), 0.03, 0.1)
    assert list(table.index) == ["fixed alpha 0.03, MI 0.05", "error-budget gain, MI 0.05", "fixed alpha 0.03, MI 0.1",
                                 "error-budget gain, MI 0.1", "fixed alpha 0.03, MI 0.15", "error-budget gain, MI 0.15",
                                 "dual-rate learner (thesis), MI 0.1"]
    locked = table["locked on the shared pattern"].tolist()
    assert locked == pytest.approx([0.5, 0.2, 0.6, 0.3, 0.7, 0.4, 0.1])  # each row its own cell
    g = R.adaptive_glue(adaptive[0.1], result(1))
    assert g["ad_score"] == (0.3, ".2f") and g["dual_score"] == (0.1, ".2f") and g["class_pct"] == "90%"


def test_recovery_cycles_targets_and_the_closing_numbers():
    robust = {"knock LF half a cycle": result(5), "RM disabled": result(5)}
    assert R.recovery_cycles(robust) == (None, None)  # no seed reports a recovery
    back = [{"returned_cycles": c, "relocked_cycles": None} for c in (1.0, 2.0, 3.0, None, 9.0)] * 2
    robust = {"knock LF half a cycle": result(5, contact_recovery=back),
              "RM disabled": result(5, contact_recovery=[{"returned_cycles": None, "relocked_cycles": 4.0}] * 10)}
    assert R.recovery_cycles(robust) == (2.5, 4.0)  # the knock's return over the seeds that did; the lost leg's relock
    targets = pd.DataFrame({"met": [True, False, True]}, index=["a", "b", "c"])
    assert R.targets_glue(targets) == {"n_met": (2, "d"), "n_targets": (3, "d"), "met_list": "a; c"}
    assert R.targets_glue(targets.assign(met=False))["met_list"] == "none"
    here = result(10, n=20, clean_share=[1.0, 1.0, 0.8, 1.0, 1.0, 1.0], contact_duty_factor=[0.6] * 6,
                  commanded_duty_factor=[0.6] * 6)
    assert R.clean_worst(here) == pytest.approx(0.8)
    assert R.share_low(here) == pytest.approx(stats.wilson_interval(10, 20)[0]) and 0.2 < R.share_low(here) < 0.5
    scan = {(a, r): result(10, n=20) for a in E.SCAN_ALPHAS for r in E.SCAN_RATIOS}
    best = (E.SCAN_ALPHAS[1], E.SCAN_RATIOS[1])
    g = R.closing_glue(scan, best, here, 0.5)
    assert g["g0_verdict"] == "scores as high (0.50)" and g["clean_worst"] == (pytest.approx(0.8), ".0%")
    conv = here.agreement("measured").median_convergence_cycles
    assert conv is not None and g["conv_s"] == f"{conv * 0.5:.0f}"  # cycles of a 0.5-s period, in seconds
    none = result(0, n=20, clean_share=[1.0] * 6, contact_duty_factor=[0.6] * 6, commanded_duty_factor=[0.6] * 6)
    assert R.closing_glue(scan, best, none, 0.5)["conv_s"] == "-"  # no seed converges
    # the rule without neighbours is compared with the scan's own cell of the operating point, on the scan's
    # seeds: a longer run of the operating point on more seeds (here, 10 of 20) does not enter the verdict
    small = {k: result(1, n=12) for k in scan} | {best: result(12, n=12)}
    assert R.closing_glue(small, best, here, 0.5)["g0_verdict"] == "scores at most 0.08, lower by more than chance"
    assert R.closing_glue(small, best, none, 0.5)["g0_verdict"] == "scores at most 0.08, lower by more than chance"


def test_only_seeds_that_fell_may_lack_a_stance_share():
    fell = {"insect masses": result(5, fell=(0,), undefined=[["contact_duty_factor"]] + [[]] * 9)}
    assert R.only_fallen_undefined(fell)
    assert not R.only_fallen_undefined({"x": result(5, undefined=[["contact_duty_factor"]] + [[]] * 9)})


def test_the_curve_cells_are_every_mi_and_scan_alpha_at_the_ratio():
    cells = R.curve_cells(1.0 / 3.0)
    assert list(cells) == [(mi, a) for mi in E.CLASS_MIS for a in E.SCAN_ALPHAS]
    c = cells[(0.15, E.SCAN_ALPHAS[0])]
    assert c == E.cell(alpha=E.SCAN_ALPHAS[0], ratio=1.0 / 3.0, mi=0.15)
