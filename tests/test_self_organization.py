"""Chapter 9's glue: the settings, the foot-contact comparison, the Tegotae step and the summary, on
synthetic seeds with known gaits and known clean shares."""

from dataclasses import replace

import numpy as np
import pytest

from medaextra.analysis import footfalls, gait
from medaextra.analysis.gait import LockCriterion
from medaextra.body.masses import mass_model
from medaextra.body.trajectories import straight_line_trajectories
from medaextra.control.presets import preset
from medaextra.experiments import selforg, study
from medaextra.experiments import self_organization as S
from medaextra.experiments.results import SeedResult, SelforgResult
from medaextra.experiments.walk import open_loop_walk
from tests.test_results import seed_record

GOOD = footfalls.synthetic_contact(gait.TEMPLATES["tripod"], 0.45, 0.6, 12.0)
BAD = footfalls.synthetic_contact(gait.TEMPLATES["tripod"], 0.45, 0.6, 12.0, jitter_s=0.05)


def scattered(i):
    """A steady gait at phases of its own (seed ``i``): locked, but in no shared pattern."""
    return footfalls.synthetic_contact(np.random.default_rng(i).random(6), 0.45, 0.6, 12.0)


def cell(shares, n_good=None, alpha=0.03, falls=0, bad=lambda i: BAD):
    """A cell with one seed per clean-share row (6 values), the first ``n_good`` seeds on a steady tripod,
    the others ``bad(i)``."""
    n_good = len(shares) if n_good is None else n_good
    seeds = [SeedResult.from_json(seed_record(i, GOOD if i < n_good else bad(i))
                                  | {"clean_share": share, "contact_duty_factor": [0.6] * 6,
                                     "commanded_duty_factor": [0.7, 0.6, 0.6, 0.7, 0.6, 0.6], "fell": i < falls})
             for i, share in enumerate(shares)]
    return SelforgResult(params=selforg.Cell(seconds=12.0, alpha=alpha), seeds=seeds)


FORE_WORSE = [[0.5, 1.0, 1.0, 0.5, 1.0, 1.0], [0.6, 0.9, 0.9, 0.6, 0.9, 0.9], [0.7, 1.0, 0.9, 0.7, 1.0, 0.9]]


def test_settings_are_the_presets_and_the_lock_criterion():
    p, base, strokes = preset("selforg"), selforg.Cell(), straight_line_trajectories()
    g = S.settings_glue(p, base, strokes, 4, 10.0, 20.0, 0.03)
    assert g["n_seeds"] == (4, "d") and g["long_seconds"] == (20.0, ".0f") and g["alpha_fixed"] == (0.03, "g")
    assert g["window"] == (LockCriterion().window, "d") and g["mi"] == (p.mi, "g")
    assert g["ff_threshold_n"][0] == pytest.approx(base.footfalls.threshold_fraction * mass_model("thesis").weight_n())
    assert g["spring"][0] == base.sim_params().actuation.spring_nm_per_rad and 0 < g["duty"][0] < 1


def test_the_fore_legs_clean_gap_is_per_seed_and_skips_seeds_without_a_share():
    c = cell(FORE_WORSE + [[1.0] * 5 + [None]])
    assert S.fore_clean_gap(c) == pytest.approx([0.5, 0.3, 0.25])
    assert S.mean_clean(study.footfall_table({"a": c, "b": cell([[0.4] * 6])})).tolist() == pytest.approx(
        [np.mean(FORE_WORSE), 0.4])


@pytest.mark.parametrize("shares, verdict", [
    (FORE_WORSE, "the fore legs step less cleanly than the mid and hind legs"),
    ([row[3:] + row[:3] for row in ([[1.0, 0.5, 0.5, 1.0, 0.5, 0.5]] * 3)], "the fore legs step more cleanly"),
    ([[0.5, 1.0, 1.0, 0.5, 1.0, 1.0], [1.0, 0.5, 0.5, 1.0, 0.5, 0.5]], "neither the fore legs nor the others"),
])
def test_feet_glue_reads_the_four_cells_and_the_gap_decides_the_sentence(shares, verdict):
    feet = {"rigid": cell(shares), "soft": cell([[0.97] * 6] * 3, n_good=1), "rigid0": cell([[0.3] * 6]),
            "soft0": cell([[0.6] * 6])}
    g = S.feet_glue(feet, study.footfall_table(feet), "rigid", "soft", "rigid0", "soft0")
    assert g["fore_clean_verdict"].startswith(verdict)
    assert g["clean_soft"] == (pytest.approx(0.97), ".0%") and g["clean_rigid0"][0] == pytest.approx(0.3)
    assert g["best_feet"] == "soft" and g["best_feet_verdict"] == "meets"  # 0.97 >= the 95 % target
    assert g["fore_duty_rigid"] == (pytest.approx(0.1), ".2f")  # measured 0.6 against a commanded 0.7
    assert g["soft_ff_locked"] == (pytest.approx(1 / 3), ".0%") and g["rigid_ff_locked"][0] == 1.0


def test_toward_glue_says_whether_the_tegotae_cell_beats_its_control_by_more_than_chance():
    p = preset("selforg")
    many, none = cell([[1.0] * 6] * 10), cell([[1.0] * 6] * 10, n_good=0, bad=scattered)
    g = S.toward_glue(many, none, p, 0.2, 0.01)
    assert g["tg_verdict"] == "more than without coupling by more than chance over 10 seeds"
    assert g["tg_cluster"][0] == 1.0 and g["ctl_cluster"][0] < 1.0 and g["tg_gain"] == (0.01, "g")
    duties = [float(v) for v in g["duty_by_mi"].split(", ")]
    assert duties == sorted(duties, reverse=True)  # a fixed swing: the stance share falls with MI
    assert S.toward_glue(many, many, p, 0.2, 0.01)["tg_verdict"] == "a difference that 10 seeds do not tell from chance"


def test_summary_glue_counts_falls_and_compares_the_neighbour_term_with_the_decoupled_cells():
    main = {"alpha = 0": cell([[1.0] * 6] * 4, n_good=0, alpha=0.0), "fixed": cell([[1.0] * 6] * 4, n_good=2),
            "adaptive": cell([[1.0] * 6] * 4, n_good=1, falls=1)}
    tripod = open_loop_walk(straight_line_trajectories(), 0.8, 2.0)
    for n_good, sentence in ((4, "does the most"), (0, "no better")):
        best = cell([[1.0] * 6] * 4, n_good=n_good)
        g = S.summary_glue({"main": main, "neighbour": {"g": best}}, {"knock": cell([[1.0] * 6] * 2, falls=2)}, "fixed",
                           best, tripod)
        assert sentence in g["neighbour_heading"]
        assert g["falls_total"] == (3, "d") and g["n_cells"] == (3, "d")  # the alpha = 0 control is no candidate
        assert g["best_decoupled_locked"] == "50% (main: fixed)" and g["cot_fixed"] == (2.0, ".2f")
        assert g["tripod_speed"] == (tripod.speed_bl_s, ".2f")


def test_pooled_locking_weighs_each_cell_by_its_seeds_and_the_verdicts_follow_the_numbers():
    main = {"alpha = 0": cell([[1.0] * 6] * 2, n_good=0), "fixed": cell([[1.0] * 6] * 6, n_good=6),
            "adaptive": cell([[1.0] * 6] * 2, n_good=1)}
    cmd, ff, n = S.pooled_locked(main)
    assert n == 10 and cmd == pytest.approx(0.7) and ff == pytest.approx(0.7)  # synthetic: both views alike
    g = S.agreement_glue(main, "fixed")
    assert g["ff_locked_fixed"] == (1.0, ".0%") and g["cmd_locked_control"] == (0.0, ".0%")
    assert g["feedback_verdict"] == "makes the footfall pattern steadier"
    assert g["overstate_verdict"] == "a gap that 10 runs do not tell from chance"
    main["fixed"], main["alpha = 0"] = main["alpha = 0"], main["fixed"]
    assert S.agreement_glue(main, "fixed")["feedback_verdict"] == "makes the footfall pattern less steady"


def test_neighbour_glue_names_the_cell_its_classes_and_whether_it_meets_the_share():
    grid = {(0.025, 0.01): cell([[1.0] * 6] * 10, n_good=9, bad=scattered),
            (0.02, 0.01): cell([[1.0] * 6] * 10, n_good=5, bad=scattered)}
    g = S.neighbour_glue(grid, (0.025, 0.01))
    assert g["nb_best_alpha"] == (0.025, "g") and g["nb_best_g"] == (0.01, "g")
    assert g["nb_best_classes"] == "9 tripod" and g["nb_meets"] == "meets"  # 0.9 >= the 80 % share
    assert S.neighbour_glue(grid, (0.02, 0.01))["nb_meets"] == "falls short of"


def test_a_best_cell_is_called_the_best_only_when_it_is_ahead_by_more_than_chance():
    grid = {"a": cell([[1.0] * 6] * 10, n_good=10, bad=scattered), "b": cell([[1.0] * 6] * 10, n_good=2, bad=scattered)}
    assert S.rank_text(grid, "a") == "ahead of every other cell by more than chance over 10 seeds"
    grid["c"] = cell([[1.0] * 6] * 10, n_good=8, bad=scattered)  # 8 of 10 against 10 of 10: within chance
    assert S.rank_text(grid, "a") == ("the highest-scoring, but 1 of the other 2 cells are within chance of it over "
                                      "10 seeds: among the best, not the best")


def test_lag_glue_calls_it_a_lag_only_when_the_shift_removes_most_of_the_error():
    import pandas as pd

    def lag(removed, per_cycle=(2.0, 2.5)):
        return pd.DataFrame({"removed by the shift": [0.0, removed], "mismatch per cycle [ticks]": list(per_cycle),
                             "best shift [ticks]": [0, -3], "error rate": [0.1, 0.05]}, index=["alpha = 0", "adaptive"])

    assert S.lag_glue(lag(0.6))["lag_verdict"] == "most of it is a timing lag"
    assert S.lag_glue(lag(0.5))["lag_verdict"] == "it is not mainly a timing lag"
    assert S.lag_glue(lag(0.6))["mismatch_alpha"] == "about the same whatever α is"
    assert S.lag_glue(lag(0.6, (1.0, 2.0)))["mismatch_alpha"] == "depending on α"


def test_recovery_glue_reads_each_named_row_and_a_missing_return_is_a_dash():
    import pandas as pd

    rows = {name: {"measured: returned": 0.5, "measured: relocked": 0.25, "commanded: returned": 1.0,
                   "measured: median cycles to return": float("nan") if name.startswith("disable") else 3.0,
                   "path speed before [BL/s]": 0.4, "path speed after [BL/s]": 0.2} for name in S.RECOVERY_ROWS.values()}
    g = S.recovery_glue(pd.DataFrame(rows).T, 45.0)
    assert g["very_long"] == (45.0, ".0f")
    assert g["knock_cycles"] == "3" and g["amp_cycles"] == "-" and g["nb_amp_cycles"] == "-"
    assert g["nb_knock_relocked"] == (0.25, ".0%") and g["amp_speed_after"] == (0.2, ".2f")


def test_ablation_scan_and_longer_glue_follow_their_cells():
    import pandas as pd

    table = pd.DataFrame({"speed [BL/s]": [0.5, 0.2, 0.4], "commanded: locked": [0.5, 0.0, 1.0],
                          "measured: locked": [0.5, 0.5, 0.5]}, index=["selforg", "no gate", "stiff"])
    g = S.ablation_glue(table)
    assert g["abl_slowest"] == "no gate (0.20 against 0.50)"
    scan = {"a": cell([[1.0] * 6] * 4, n_good=1), "b": cell([[1.0] * 6] * 4, n_good=3), "c": cell([[1.0] * 6] * 4, n_good=2)}
    assert S.scan_glue(scan)["scan_best"] == "b" and S.scan_glue(scan)["scan_ff_range"] == "25% to 75%"
    longer = {"fixed": cell([[1.0] * 6] * 2), "adaptive": cell([[1.0] * 6] * 2, n_good=1)}
    g = S.longer_glue(longer, "fixed", 0.02)
    assert g["long_fixed_ff_locked"] == (1.0, ".0%") and g["long_adaptive_ff_locked"] == (0.5, ".0%")
    assert g["alpha_learnt_lo"] == (0.03, ".3f") and g["alpha_learnt_above"] == (1.0, ".0%")  # every seed ends at 0.03


def test_lift_offs_per_cycle_skip_seeds_without_a_count_for_every_leg():
    c = cell([[1.0] * 6] * 3)
    steps = S.lift_offs_per_cycle({"a": c, "b": c})
    assert steps.shape == (6, 6) and np.allclose(steps, 1.0)  # a steady tripod: one lift-off per leg and cycle
    gap = SelforgResult(params=c.params, seeds=[replace(c.seeds[0], measured=replace(
        c.seeds[0].measured, steps_per_cycle=[1.0] * 5 + [None])), c.seeds[1]])
    assert S.lift_offs_per_cycle({"a": gap}).shape == (1, 6)  # the seed without a count for LH is left out
    un = study.Unloading(trace=None, footfalls=np.zeros((1, 6)), stance_runs=np.array([1]), swing_runs=np.array([30]),
                         stance_short=0.9, swing_long=0.6)
    g = S.unloading_glue(un, {"a": c})
    assert g["stance_short"] == (0.9, ".0%") and g["steps_per_cycle"].startswith("1.00 (legs and seeds from 1.00")


def test_the_sensitivity_verdict_counts_the_definitions_that_keep_the_direction():
    import pandas as pd

    main = {"alpha = 0": cell([[1.0] * 6] * 4, n_good=4), "fixed": cell([[1.0] * 6] * 4, n_good=1)}  # fixed locks fewer
    sens = pd.DataFrame({"a": [1.0, 0.25], "b": [0.5, 0.75]}, index=["alpha = 0", "fixed"])
    assert S.sensitivity_verdict(sens, main, "fixed") == "holds for 1 of the 2 definitions"
    assert S.sensitivity_verdict(sens[["a"]], main, "fixed") == "holds for every definition"


def test_class_names_are_the_majority_classes_on_either_events():
    assert S.class_names({"a": cell([[1.0] * 6] * 4), "b": cell([[1.0] * 6] * 4)}) == "tripod"
    assert S.class_names({"a": cell([[1.0] * 6] * 4, n_good=0, bad=scattered)}) == "none"
    tripod = cell([[1.0] * 6] * 4)
    wave_cmd = replace(tripod.seeds[0], commanded=replace(tripod.seeds[0].commanded, gait_class="wave"))
    only_commanded = SelforgResult(params=tripod.params, seeds=[wave_cmd] * 4)  # measured: tripod; commanded: wave
    assert S.class_names({"a": only_commanded}) == "tripod, wave"  # both kinds of events, in alphabetical order
