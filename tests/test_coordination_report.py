"""Chapter 12's glue (experiments.coordination_report), on synthetic seeds and predictions: each number is
read from the table or prediction it names."""

import numpy as np
import pandas as pd
import pytest

from medaextra.analysis.gait import TEMPLATES
from medaextra.experiments import coordination_report as R
from medaextra.experiments import slow_end as E
from medaextra.experiments.results import SelforgResult
from tests.test_slow_end import RIPPLE, _prediction, _seed


@pytest.fixture(scope="module")
def cells():
    return E.slow_cells(20.0)


def test_design_and_sweep_numbers_are_read_from_their_tables(cells):
    half = SelforgResult(cells[E.HALF], [_seed(s, RIPPLE, RIPPLE) for s in range(1, 3)])
    tripod = np.array(TEMPLATES["tripod"])
    compare = pd.DataFrame({"distance [cycles]": [0.02, 0.01]},
                           index=pd.MultiIndex.from_tuples([(R.CRUSE[0], 0.05), R.CRUSE]))
    compare["model: pattern"], compare["body: pattern"] = "-", "-"
    noisy = {R.DESIGN: _prediction(tripod, 0.2), R.CRUSE: _prediction(tripod, 0.6)}
    clean = {R.DESIGN: _prediction(tripod + 0.02, 0.9), R.CRUSE: _prediction(tripod + 0.1, 0.9)}
    body = {(R.DESIGN[0], 0.05): half, (R.CRUSE[0], 0.05): half}
    n = R.design_numbers(compare, noisy, clean, body, (0.05, 0.1))
    assert R.design_models({"other": 0, R.CRUSE: 1, R.DESIGN: 2}) == {R.DESIGN: 2, R.CRUSE: 1}  # the two it reads
    assert n["cruse_d"] == [0.02, 0.01] and n["basins"] == [0.2, 0.6] and n["slow_locked"] == [1.0, 1.0]
    assert n["design_err"] == pytest.approx([0.02, 0.1])
    g = R.design_glue(n)
    assert g["cruse_d"] == ("0.02 and 0.01", None) and g["design_err"] == (pytest.approx(0.02), ".2f")
    sweep = {0.05: half, 0.1: SelforgResult(cells[E.HALF], [_seed(1, tripod, tripod)])}
    s = R.sweep_numbers(sweep)
    assert s["duty"] == pytest.approx([0.8, 0.8]) and s["slow"]["contralateral"] == pytest.approx(0.0, abs=1e-9)
    sg = R.sweep_glue(sweep, s, True)
    assert sg["same_controller"] == ("identical", None) and sg["duty_by_mi"][0] == "0.80, 0.80 at MI 0.05, 0.1"
    assert sg["slow_verdict"] == ("beyond", None)  # the ripple is a sixth of a cycle from the tetrapod


def test_the_mechanism_table_glue_reads_the_winner_tegotae_and_the_largest_control_share():
    rows = {("Cruse's rules", 0.1): ("tripod", 1.0, 0.9, 3.5), ("additive Tegotae", 0.1): ("-", 0.6, 0.0, 20.0),
            ("uncoupled control", 0.05): ("tetrapod", 0.2, 0.25, 9.0), ("uncoupled control", 0.1): ("-", 0.1, 0.1, 30.0)}
    table = pd.DataFrame({k: dict(zip(("class", "locked", "in class", "convergence [cycles]"), v)) for k, v in rows.items()}).T
    g = R.table_glue(table, (0.05, 0.1))
    assert g["cruse_locked"] == (1.0, ".2f") and g["cruse_class"] == (0.9, ".2f") and g["cruse_class_name"] == ("tripod", None)
    assert g["add_locked"] == (0.6, ".2f") and g["cruse_conv"] == (3.5, ".1f") and g["control_class"] == (0.25, ".2f")
    assert R.table_glue(table, (0.1,))["control_class"] == (0.1, ".2f")


def test_the_hold_glue_names_the_smallest_holding_and_largest_cycling_drive_and_the_span():
    nan = np.nan
    holds = pd.DataFrame([[nan] * 6, [nan] * 6, [0.9, nan, 0.92, 0.91, 0.9, 0.93], [0.88] * 6],
                         index=[0.05, 0.1, 0.15, 0.2], columns=["RF", "RM", "RH", "LF", "LM", "LH"])
    n = R.hold_numbers(holds)
    assert n == {"holding": 0.2, "cycling": 0.1}  # 0.15 holds some legs only: neither
    params = type("P", (), {"mi": 0.1, "alpha": 0.03})()
    glue = R.hold_glue(holds, n, 0.07, params)
    assert glue["hold_span"] == ("0.88-0.93", None) and glue["peak_drive"] == (0.07, ".3f")
    assert glue["hold_drive"] == (0.2, "g") and glue["cycle_drive"] == (0.1, "g") and glue["mi_op"] == (0.1, "g")


def test_the_weightings_are_chapter_10_s_and_the_normalised_one_and_the_pulse_glue_reads_each_mechanism():
    w = R.weightings()
    assert list(w) == ["chapter 10 (0.7 / 0.1 / 0.2)", "normalised, back to front"]
    assert all(m.shape == (6, 6) for m in w.values()) and np.allclose(w["normalised, back to front"].sum(axis=1), 1.0)
    glue = R.pulse_glue({"additive Tegotae": 0.01, "Tegotae on the phase": 0.3, "Cruse's rules": 0.0})
    assert glue == {"add_max": (0.01, ".3f"), "teg_max": (0.3, ".2f"), "cruse_max": (0.0, ".3f")}


def test_the_coordinated_preset_is_cruse_s_rules():
    assert R.same_controller()


def test_leg_offsets_are_circular_per_leg_and_take_the_nearer_mirror_image():
    from medaextra.analysis.gait import mirror_phases

    tripod = np.array(TEMPLATES["tripod"])
    moved = np.mod(tripod + np.array([0.3, 0.0, 0.0, -0.14, 0.0, 0.0]), 1.0)
    off = R.leg_offsets(moved, tripod)
    assert list(off) == ["RF", "RM", "RH", "LF", "LM", "LH"]
    assert off["RF"] == pytest.approx(0.3) and off["LF"] == pytest.approx(0.14) and off["RM"] == pytest.approx(0.0, abs=1e-12)
    assert tripod[3] == 0.0  # LF steps with LH: 0.04 early is 0.96, across the wrap
    assert R.leg_offsets(np.mod(tripod - np.array([0, 0, 0, 0.04, 0, 0]), 1.0), tripod)["LF"] == pytest.approx(0.04)
    tetra = np.array(TEMPLATES["tetrapod"])  # not its own mirror image
    shifted = np.mod(tetra + np.array([0.03, 0.0, -0.02, 0.0, 0.01, 0.0]), 1.0)
    near = R.leg_offsets(mirror_phases(shifted), tetra)  # matched as the mirror: the shift read back
    assert max(near.values()) == pytest.approx(0.03) and near["RF"] == pytest.approx(0.03) and near["RH"] == pytest.approx(0.02)
    no_mirror = np.abs(np.mod(mirror_phases(shifted) - tetra + 0.5, 1.0) - 0.5)
    assert no_mirror.max() > 0.3  # without the mirror the same vector lies a third of a cycle off
    mirrored = R.leg_offsets(mirror_phases(moved), tripod)  # the mirror image, matched as the mirror: sides swapped
    assert mirrored["LF"] == pytest.approx(0.3) and mirrored["RF"] == pytest.approx(0.14) and max(mirrored.values()) == pytest.approx(0.3)
    assert R.leg_offsets(None, tripod) is None and R.leg_offsets(tripod, None) is None


def _friction_cells(cells, level_pattern, patterns, locked=None):
    """The level floor (every seed on ``level_pattern``) and a friction cell whose seeds walk ``patterns``
    (the first ``locked`` of them locked; default all)."""
    level = SelforgResult(cells[E.HALF], [_seed(s, level_pattern, level_pattern) for s in range(1, 5)])
    locked = len(patterns) if locked is None else locked
    seeds = [_seed(k + 1, p, p, locked=k < locked) for k, p in enumerate(patterns)]
    return level, {"friction 1.0": SelforgResult(cells[E.HALF], seeds)}


def test_ground_numbers_read_each_locked_seed_s_legs_off_the_level_floor_s_places(cells):
    from medaextra.analysis.gait import mirror_phases

    tripod = np.array(TEMPLATES["tripod"])
    one = np.mod(tripod + np.array([0.0, 0.01, 0.0, 0.4, 0.02, 0.0]), 1.0)  # LF 0.4 off
    both = np.mod(tripod + np.array([0.4, 0.0, 0.0, 0.4, 0.0, 0.0]), 1.0)  # both fore legs
    hind = np.mod(tripod + np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.0]), 1.0)
    # a seed on the mirror image of ``one`` counts as ``one`` (its cluster mean with ``one`` would not)
    n = R.ground_numbers(*_friction_cells(cells, tripod, [one, mirror_phases(one), both, hind, one], locked=4))
    assert n["locked"] == 0.8 and n["keeps"] == 0.0
    assert n["fore_only"] == 0.75 and n["both_fore"] == 0.25 and n["fore_off"] == pytest.approx(0.4)
    assert not R.second_basin(n)  # a hind leg off in one of four locked seeds
    n = R.ground_numbers(*_friction_cells(cells, tripod, [one, mirror_phases(one), both, one], locked=4))
    assert n["fore_only"] == 1.0 and R.second_basin(n)
    g = R.targets_glue(pd.DataFrame({"met": [True, False, True]}), n, {
        name: {"relocked": 0.5, "cycles": None if name == "one leg off" else 3.0, "trot": 0.25}
        for name in ("middle legs off", "middle legs off, not skipped", "one leg off")})
    assert g["met"] == (2, "d") and g["n_goals"] == (3, "d") and g["fr_off"] == ("0.40", None)
    assert g["fr_locked"] == (1.0, ".2f") and g["fr_keeps"] == (0.0, ".2f") and g["fr_both"] == (0.25, ".2f")
    assert g["ml_cycles"] == ("3.0", None) and g["ms_trot"] == (0.25, ".2f")
    assert not any(k.startswith("ol_") for k in g)  # one leg off: five_leg_glue
    kept = R.ground_numbers(*_friction_cells(cells, tripod, [tripod] * 4))
    assert kept["keeps"] == 1.0 and kept["fore_only"] == 0.0 and not R.second_basin(kept)  # the same pattern kept
    few = R.ground_numbers(*_friction_cells(cells, tripod, [one] * 4, locked=1))
    assert few["locked"] == 0.25 and not R.second_basin(few)
    none = R.ground_numbers(*_friction_cells(cells, tripod, [one] * 2, locked=0))
    assert none["fore_off"] is None and none["fore_only"] == 0.0


def _lost_cell(cells, finals, relocked):
    """A lost-leg cell whose seeds end on ``finals`` (phase vectors, None for a lost leg), relocking after
    ``relocked`` cycles (None: never)."""
    from dataclasses import replace

    seeds = []
    for k, (final, cycles) in enumerate(zip(finals, relocked)):
        s = _seed(k + 1, np.nan_to_num(R.TROT), np.nan_to_num(R.TROT))
        rec = {"relocked_cycles": cycles, "final_phases": final}
        seeds.append(replace(s, measured=replace(s.measured, recovery=rec)))
    return SelforgResult(cells[E.HALF], seeds)


def test_the_lost_leg_numbers_count_relocks_and_trots_over_every_seed(cells):
    trot = [0.02, None, 0.5, 0.47, None, 0.0]
    mirror = [0.0, None, 0.52, 0.5, None, 0.0]
    other = [0.3, None, 0.5, 0.8, None, 0.0]
    one_off = [None, 0.05, 0.4, 0.1, 0.42, 0.0]
    perturbed = {"middle legs off": _lost_cell(cells, [trot, mirror, trot, trot], [3, 2, None, None]),
                 "middle legs off, not skipped": _lost_cell(cells, [other, other, trot, other], [None] * 4),
                 "one leg off": _lost_cell(cells, [one_off] * 4, [None] * 4)}
    n = R.lost_leg_numbers(perturbed)
    assert n["middle legs off"] == {"relocked": 0.5, "cycles": 2.5, "trot": 1.0}
    other_end = R.lost_leg_numbers({**perturbed, "middle legs off": _lost_cell(cells, [trot, other, other, other], [3] * 4)})
    assert other_end["middle legs off"]["trot"] == 0.25  # a relock on another pattern is no trot
    assert n["middle legs off, not skipped"] == {"relocked": 0.0, "cycles": None, "trot": 0.25}
    assert n["one leg off"]["relocked"] == 0.0 and n["one leg off"]["trot"] == 0.0  # RF without footfalls: no trot
    assert R.trot_after_middle_loss(n)
    assert not R.trot_after_middle_loss({**n, "middle legs off, not skipped": {**n["middle legs off"]}})
    assert not R.trot_after_middle_loss({**n, "middle legs off": {**n["middle legs off"], "cycles": 6.0}})
    assert not R.trot_after_middle_loss({**n, "middle legs off": {**n["middle legs off"], "relocked": 0.2}})
    assert not R.trot_after_middle_loss({**n, "middle legs off": {**n["middle legs off"], "trot": 0.5}})


def test_cruse_apart_compares_the_class_shares_of_cruse_and_additive_tegotae_at_mi_0_1():
    def table(add, win):
        rows = {("Cruse's rules", 0.1): win, ("additive Tegotae", 0.1): add, ("uncoupled control", 0.1): 0.0}
        t = pd.DataFrame({k: {"in class": v, "class": "-", "locked": v, "convergence [cycles]": 1.0} for k, v in rows.items()}).T
        t["in class"] = t["in class"].astype(float)
        return t

    assert R.cruse_apart(table(0.0, 1.0), 12) and not R.cruse_apart(table(0.4, 0.6), 12)
    assert not R.cruse_apart(table(1.0, 0.0), 12)  # the other way round is no win
    g = R.table_glue(table(0.0, 1.0), (0.1,), True, 12)
    assert g["cruse_verdict"] == ("Over 12 seeds the two class shares are apart by more than chance.", None)
    assert "not apart" in R.table_glue(table(0.4, 0.6), (0.1,), False, 12)["cruse_verdict"][0]
    assert "cruse_verdict" not in R.table_glue(table(0.4, 0.6), (0.1,))


def test_the_neighbour_input_glue_and_the_fore_legs_check():
    from medaextra.experiments.coordination import neighbour_input

    inputs = neighbour_input(R.weightings())
    assert R.input_glue(inputs) == {"fore_in": (pytest.approx(0.3), ".1f"), "middle_in": (pytest.approx(1.0), ".1f"),
                                    "hind_in": (pytest.approx(0.9), ".1f")}
    assert R.fore_input_low(inputs)
    assert not R.fore_input_low(inputs.iloc[::-1])  # the normalised weighting first: every leg gets 1


def _one_leg_cell(cell, pre_final, relocked):
    """A run of ``cell`` that folds RF up: per seed RM's phase before the loss and over the last window
    (``pre_final`` pairs, LM's last phase 0.4) and cycles to relock (None: never)."""
    from dataclasses import replace

    seeds = []
    for k, ((pre, final), cycles) in enumerate(zip(pre_final, relocked)):
        s = _seed(k + 1, np.nan_to_num(R.TROT), np.nan_to_num(R.TROT))
        rec = {"relocked_cycles": cycles, "pre_phases": [0.5, pre, 0.5, 0.0, 0.5, 0.0],
               "final_phases": [None, final, 0.6, 0.0, 0.4, 0.0]}
        seeds.append(replace(s, measured=replace(s.measured, recovery=rec)))
    return SelforgResult(cell, seeds)


def _level(cell, tcs, duty, tripods):
    from dataclasses import replace

    seeds = [replace(_seed(k + 1, TEMPLATES["tripod"], TEMPLATES["tripod"], contact=duty), tcs=tcs)
             for k in range(tripods)]
    seeds += [replace(_seed(k + 1, RIPPLE, RIPPLE, locked=False, contact=duty), tcs=None) for k in range(tripods, 4)]
    return SelforgResult(cell, seeds)


def test_five_leg_numbers_read_the_leg_behind_the_lost_one_and_the_claims_need_each_part():
    from medaextra.experiments import stiffness as K

    cells, keys = K.robust_cells(0.1, 20.0), K.lost_leg_keys()
    perturbed = {"one leg off": _one_leg_cell(cells["one leg off"], [(0.98, 0.05), (0.0, 0.9), (0.02, 0.3)], [None] * 3),
                 keys["slower"]: _one_leg_cell(cells[keys["slower"]], [(0.0, 0.42), (0.97, 0.4), (None, 0.45)], [4, None, 2]),
                 keys["short"]: _one_leg_cell(cells[keys["short"]], [(0.0, 0.95), (0.97, 0.1), (0.0, 0.5)], [3, 5, 4]),
                 keys["level"]: _level(cells[keys["level"]], 0.5, 0.62, 3)}
    n = R.five_leg_numbers(perturbed, _level(cells["one leg off"], 0.7, 0.58, 4))
    assert n["here"]["moved"] == pytest.approx(1 / 3)  # 0.02 -> 0.3 moved; 0.98 -> 0.05 and 0 -> 0.9 (circularly 0.1) did not
    assert n["slower"]["moved"] == pytest.approx(2 / 3)  # no phase before the loss: not moved
    assert n["here"]["phase"] == pytest.approx(float(np.mod(np.angle(np.exp(2j * np.pi * np.array([0.05, 0.9, 0.3])).mean())
                                                            / (2 * np.pi), 1.0)))
    assert n["slower"]["lm_phase"] == pytest.approx(0.4) and n["short"]["relocked"] == 1.0 and n["short"]["cycles"] == 4.0
    assert n["slower"]["relocked"] == pytest.approx(2 / 3) and n["slower"]["cycles"] == 3.0
    assert n["here"]["stance"] == pytest.approx(0.575) and n["slower"]["stance"] == n["short"]["stance"] == pytest.approx(0.625)
    assert (n["slower"]["mi"], n["slower"]["swing_s"], n["short"]["mi"], n["short"]["swing_s"]) == (0.08, 0.2, 0.1, 0.17)
    assert n["level"] == {"tripod": 1.0, "tcs": 0.7, "duty": pytest.approx(0.58)}
    assert n["level short"] == {"tripod": 0.75, "tcs": 0.5, "duty": pytest.approx(0.62)}
    assert not R.five_legs_need_stance(n)  # RM moved in 1/3 with the short swing, over a quarter
    ok = {**n, "short": {**n["short"], "moved": 0.0}}
    assert not R.five_legs_need_stance(ok)  # at MI 0.08 RM moved in 2/3 against 1/3: not half the seeds more
    assert R.five_legs_need_stance(ok, moved=0.3)
    assert not R.five_legs_need_stance({**ok, "slower": {**ok["slower"], "relocked": 0.0}}, moved=0.3)  # no more than at MI 0.1
    assert not R.five_legs_need_stance({**ok, "short": {**ok["short"], "relocked": 0.4}}, moved=0.3)  # under half more
    assert not R.five_legs_need_stance(ok, moved=0.3, cycles=3.0)
    assert not R.five_legs_need_stance(ok, moved=0.3, together=0.01)  # RM's mean last phase ~0.42, LM's 0.4
    assert not R.five_legs_need_stance({**ok, "here": {**ok["here"], "stance": 0.6}}, moved=0.3)  # 3/5 at MI 0.1
    assert R.short_swing_cost(n) and not R.short_swing_cost(n, tcs=0.25)
    assert not R.short_swing_cost({**n, "level short": {**n["level short"], "tcs": None}})
    glue = R.five_leg_glue(n)
    assert glue["os_mi"] == (0.08, "g") and glue["sw_s"] == (0.17, "g") and glue["ol_cycles"] == ("-", None)
    assert glue["os_cycles"] == ("3.0", None) and glue["os_stance"] == (pytest.approx(0.625), ".3f")
    assert glue["os_lm"] == ("0.40", None) and glue["swl_tcs"] == ("0.50", None) and glue["lv_tripod"] == (1.0, ".2f")
