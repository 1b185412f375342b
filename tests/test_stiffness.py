"""Joint springs that stiffen with speed (experiments.stiffness): the schedule's interpolation and its checks,
its cells, and the numbers chapter 12 reads from a sweep, on synthetic seeds with known classes."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from medaextra.analysis.gait import TEMPLATES
from medaextra.control.impedance import ImpedanceParams
from medaextra.control.presets import PARTNER_TARGET, with_overrides
from medaextra.experiments import slow_end as E
from medaextra.experiments import stiffness as K
from medaextra.experiments.coordination import mechanism_cell
from medaextra.experiments.results import SelforgResult
from medaextra.experiments.selforg import Cell, canonical_params
from medaextra.sim.physics import Actuation
from tests.test_slow_end import _seed

TRIPOD, TETRAPOD, WAVE = (np.array(TEMPLATES[c]) for c in ("tripod", "tetrapod", "wave"))
KNOTS = ((0.05, 100.0), (0.1, 200.0), (0.15, 400.0))


def test_the_spring_is_each_knot_s_at_its_mi_linear_between_and_constant_beyond():
    for mi, k in KNOTS:
        assert K.scheduled_spring(mi, KNOTS) == k
    assert K.scheduled_spring(0.075, KNOTS) == pytest.approx(150.0)
    assert K.scheduled_spring(0.125, KNOTS) == pytest.approx(300.0)
    assert K.scheduled_spring(0.01, KNOTS) == 100.0 and K.scheduled_spring(0.5, KNOTS) == 400.0
    assert K.scheduled_spring(np.float32(0.1), ((0.1, 150.0),)) == 150.0  # one knot: one spring everywhere
    springs = [K.scheduled_spring(mi) for mi in np.linspace(0.02, 0.2, 50)]
    assert np.all(np.diff(springs) >= 0)  # the book's schedule stiffens with speed, never softens


def test_the_book_s_schedule_is_soft_at_the_slow_end_and_stiffer_than_the_body_at_the_fast_end():
    assert K.scheduled_spring(E.SLOW_MI) == E.SOFT_SPRING_NM_PER_RAD
    assert K.scheduled_spring(K.SPRING_SCHEDULE[-1][0]) > Actuation().spring_nm_per_rad
    # at the slow MI the scheduled springs alone are the slow end's softer cell
    assert K.scheduled_cell(E.SLOW_MI, 20.0, partners=False) == E.slow_cells(20.0)[E.SOFT]


def test_a_scheduled_cell_is_the_winner_with_its_joint_spring_and_the_partners_target():
    cell, winner = K.scheduled_cell(0.1, 15.0), mechanism_cell("Cruse's rules", mi=0.1, seconds=15.0)
    assert cell.controller_params() == with_overrides(winner.controller_params(), PARTNER_TARGET) and cell.seconds == 15.0
    assert cell.controller_params().coordination.antiphase_weight > 0 == winner.controller_params().coordination.antiphase_weight
    assert K.scheduled_cell(0.1, 15.0, partners=False).controller_params() == winner.controller_params()
    sim, body = cell.sim_params(), winner.sim_params()
    assert sim.actuation.spring_nm_per_rad == K.scheduled_spring(0.1) != body.actuation.spring_nm_per_rad
    assert replace(sim, actuation=body.actuation) == body
    assert K.scheduled_cell(0.1, 15.0, KNOTS).sim_params().actuation.spring_nm_per_rad == 200.0


@pytest.mark.parametrize("schedule, words", [
    ((), "at least one knot"), (((0.1, 100.0), (0.1, 200.0)), "strictly rising"), (((0.1, 100.0), (0.05, 200.0)), "strictly rising"),
    (((0.1, -5.0),), "springs above 0"), (((0.1, 2e5),), "at most 1e5"), (((0.1, "stiff"),), "pairs of numbers"),
    (((float("nan"), 100.0),), "strictly rising"), ((0.1, 100.0), "pairs of numbers"), ((("0.1", 100.0),), "pairs of numbers"),
    (((0.1, 100.0, 3.0),), "pairs of numbers"), (None, "pairs of numbers")])
def test_a_bad_schedule_is_refused_naming_it(schedule, words):
    with pytest.raises(ValueError, match="scheduled_spring.schedule") as err:
        K.scheduled_spring(0.1, schedule)
    assert words in str(err.value)


@pytest.mark.parametrize("mi", [0.0, -0.1, float("nan"), float("inf"), "0.1", True])
def test_a_bad_mi_is_refused_naming_it(mi):
    with pytest.raises(ValueError, match="scheduled_spring.mi"):
        K.scheduled_spring(mi)


def _result(mi, patterns, contact=0.6):
    return SelforgResult(K.scheduled_cell(mi, 8.0, KNOTS), [_seed(i + 1, p, p, contact=contact) for i, p in enumerate(patterns)])


@pytest.fixture(scope="module")
def sweep():
    return {0.05: _result(0.05, [TETRAPOD, TETRAPOD, TETRAPOD, TRIPOD + 0.2], contact=0.7),
            0.1: _result(0.1, [TRIPOD] * 4, contact=0.6), 0.15: _result(0.15, [TRIPOD, TRIPOD, TRIPOD, WAVE], contact=0.55)}


def test_the_numbers_are_the_class_shares_at_both_ends_and_their_distance_to_the_target(sweep):
    fixed = {0.15: _result(0.15, [TRIPOD, WAVE, WAVE, WAVE])}
    n = K.schedule_numbers(sweep, fixed, operating_mi=0.1, target=0.8)
    assert n["slow"] == 0.75 and n["fast"] == 0.75 and n["operating"] == 1.0 and n["fixed_fast"] == 0.25
    assert n["slow_class"] == "tetrapod" and n["fast_class"] == "tripod"
    assert n["slow_gap"] == pytest.approx(0.05) and n["fast_gap"] == pytest.approx(0.05)
    assert n["duty"] == pytest.approx([0.7, 0.6, 0.55])
    met = K.schedule_numbers(sweep, fixed, operating_mi=0.1, target=0.75)
    assert met["slow_gap"] == 0.0 == met["fast_gap"]
    glue = K.schedule_glue(n, target=0.8)
    assert glue["sched_target"][0] == "0.8 of the seeds: at the slow end missed by 0.05, at the fast end missed by 0.05"
    assert K.schedule_glue(met, target=0.75)["sched_target"][0].endswith("slow end met, at the fast end met")
    assert glue["sched_slow_class"] == ("the tetrapod", None) and glue["sched_body"] == (200.0, "g")
    assert K.schedule_glue({**n, "fast_class": None})["sched_fast_class"] == ("no canonical class", None)
    assert glue["sched_fixed_fast"] == (0.25, ".2f") and glue["sched_knots"][0].startswith("80 at MI 0.065, ")


def test_the_table_has_one_row_per_mi_with_its_spring(sweep):
    table = K.schedule_table(sweep)
    assert list(table.index) == ["0.05", "0.1", "0.15"] and table.index.name == "MI" and tuple(table.columns) == K.SHOWN
    assert list(table["spring [N m/rad]"]) == [100.0, 200.0, 400.0]
    assert list(table["class"]) == ["tetrapod", "tripod", "tripod"] and table.loc["0.1", "in class"] == 1.0


@pytest.mark.parametrize("mi", [0.04, 0.065, 0.08, 0.1, 0.13, 0.2])
def test_the_scheduled_preset_is_the_scheduled_cell_at_every_mi(mi):
    """``Cell(preset="scheduled")`` resolves to the parameters of the chapter's scheduled cell (so the two share
    their cached seeds), its spring the schedule's at the cell's MI."""
    cell = Cell(preset="scheduled", mi=mi, seconds=20.0)
    assert canonical_params(cell) == canonical_params(K.scheduled_cell(mi, 20.0))
    assert cell.sim_params().actuation.spring_nm_per_rad == K.scheduled_spring(mi)
    assert Cell(preset="scheduled", seconds=20.0, overrides=(("mi", mi),)).sim_params().actuation.spring_nm_per_rad \
        == K.scheduled_spring(mi)  # an MI set as an override is the MI the spring follows too


def test_a_spring_set_on_the_cell_wins_over_the_schedule():
    cell = Cell(preset="scheduled", mi=0.13, seconds=20.0, sim_overrides=(("actuation.spring_nm_per_rad", 50.0),))
    assert cell.sim_params().actuation.spring_nm_per_rad == 50.0  # the cell's own change comes last
    with pytest.raises(ValueError, match="Cell.mi"):
        Cell(preset="scheduled", mi=-0.2, seconds=20.0)


def test_the_scheduled_control_is_chapter_10_s_body_uncoupled_on_the_scheduled_springs():
    from medaextra.control.presets import preset, uncoupled

    for mi in (0.04, 0.1, 0.13):
        control = K.scheduled_control(mi, 20.0)
        assert control.sim_params() == Cell(preset="scheduled", mi=mi).sim_params()
        assert control.controller_params() == replace(uncoupled(preset("emergent")), mi=mi)
        assert control.controller_params().coordination.rule == "none" and control.seconds == 20.0


def test_the_robust_cells_are_the_winner_cells_of_the_scheduled_preset_and_its_control():
    from medaextra.experiments.coordination import winner_cells

    cells = K.robust_cells(0.1, 20.0)
    assert list(cells)[-1] == "uncoupled control" and cells["uncoupled control"] == K.scheduled_control(0.1, 20.0)
    seen = cells.pop(K.NOT_SKIPPED)  # the middle legs off, the rules never skipping a lost leg: one field apart
    assert seen.controller_params() == replace(cells["middle legs off"].controller_params(), coordination=replace(
        cells["middle legs off"].controller_params().coordination, absent_after_cycles=0.0))
    assert cells["middle legs off"].controller_params().coordination.absent_after_cycles > 0
    for name, cell in winner_cells(10.0, preset="scheduled").items():
        assert canonical_params(cells[name]) == canonical_params(replace(cell, seconds=20.0))
    assert cells["knock"].perturbation == (("knock", "LF", 10.0),)  # halfway through the walk
    assert cells["friction 1.0"].sim_params().actuation.spring_nm_per_rad == K.scheduled_spring(0.1)


def test_the_cost_ratio_is_the_median_seed_s_over_the_open_loop_tripod_s_on_the_same_springs(monkeypatch):
    seen = {}

    def tripod(seconds, mi=None, body="emergent"):
        seen.update(seconds=seconds, mi=mi, body=body)
        return type("OpenLoop", (), {"cost_of_transport": 2.0})()

    monkeypatch.setattr(K, "open_loop_tripod", tripod)
    result = SelforgResult(K.scheduled_cell(0.1, 20.0), [_seed(s, TRIPOD, TRIPOD) for s in range(1, 4)])
    assert K.cot_ratio(result, 0.1, 20.0) == pytest.approx(1.5)  # every seed 3.0 (tests.test_slow_end._seed)
    assert seen == {"seconds": 20.0, "mi": 0.1, "body": "scheduled"}


def test_the_adapted_numbers_read_the_learnt_springs_and_the_worst_class_share(sweep):
    springs = {0.05: [80.0, 80.0, 80.0, 80.0], 0.1: [140.0, 150.0, 145.0, 160.0], 0.15: [200.0, 210.0, 220.0, 190.0]}
    adapted = {mi: SelforgResult(r.params, [replace(s, stiffness_final=k) for s, k in zip(r.seeds, springs[mi])])
               for mi, r in sweep.items()}
    n = K.adapted_numbers(adapted)  # the cells' learner: Cell's default, impedance off, bounds 80-400
    assert n["params"] == ImpedanceParams() and n["springs"] == [80.0, 147.5, 205.0] and n["slow"] == 0.75
    assert K.adapted_claim(n)  # at the bound, 2.6 times as stiff at the fastest MI, under 0.8 x 320 there
    assert not K.adapted_claim(n, rise_min=3.0) and not K.adapted_claim(n, short_of=0.6)
    assert n["spread"][2] == pytest.approx(220.0 / 190.0) and n["spread"][0] == 1.0
    assert n["classes"] == ["tetrapod", "tripod", "tripod"] and n["shares"] == [0.75, 1.0, 0.75]
    assert n["worst"] == 0.75 and n["gap"] == pytest.approx(0.05)  # the target: 0.8 of the seeds
    softer = {mi: SelforgResult(replace(r.params, overrides=(("impedance.low_nm_per_rad", 50.0),)), r.seeds)
              for mi, r in adapted.items()}
    assert not K.adapted_claim(K.adapted_numbers(softer))  # 80 is not within 5 % of a bound of 50
    glue = K.adapted_glue(n, {"slow": 0.75}, 4)
    assert glue["ad_slow"] == (0.75, ".2f") and glue["ad_slow_vs"] == ("the same share", None)
    assert K.adapted_glue(n, {"slow": 1.0}, 4)["ad_slow_vs"][0] == "fewer, though not by more than chance"
    assert K._versus(0.25, 1.0, 12) == "fewer, by more than chance" and K._versus(0.9, 0.5, 12).startswith("more, ")
    assert glue["ad_springs"] == ("80, 148, 205", None) and glue["ad_worst_mi"] == (0.05, "g")
    assert glue["ad_mis"] == ("0.05, 0.1, 0.15", None) and glue["ad_low"] == (80.0, "g") and glue["ad_u"] == (-0.01, "g")
    assert glue["ad_classes"][0] == "MI 0.05: the tetrapod (0.75); MI 0.1: the tripod (1.00); MI 0.15: the tripod (0.75)"
    assert glue["ad_share"] == (0.8, "g")
    assert glue["ad_target"] == ("missed by 0.05", None)
    table = K.adapted_table(adapted)
    assert tuple(table.columns) == K.ADAPTED_SHOWN and list(table.index) == ["0.05", "0.1", "0.15"]
    assert list(table["learnt spring [N m/rad]"]) == [80.0, 147.5, 205.0]
    assert table.loc["0.1", "scheduled spring"] == K.scheduled_spring(0.1)
    none = {0.1: SelforgResult(sweep[0.1].params, sweep[0.1].seeds)}  # no seed learnt a spring
    assert pd.isna(K.adapted_table(none).loc["0.1", "learnt spring [N m/rad]"])


def _turning(mi, rates, partners=True):
    """A scheduled result (or, without ``partners``, the springs alone) whose seeds, all tripods, turn at ``rates``."""
    seeds = [replace(_seed(i + 1, TRIPOD, TRIPOD), heading_rate_deg_s=r) for i, r in enumerate(rates)]
    return SelforgResult(K.scheduled_cell(mi, 8.0, partners=partners), seeds)


def test_partner_numbers_read_the_rates_with_and_without_the_target_and_where_it_is_off():
    straight, turning = [0.1, 0.2, 0.15, 0.12, 0.3, 0.18], [0.9, 1.4, 1.2, 0.7, 1.6, 1.1]
    sweep = {mi: _turning(mi, straight) for mi in (0.04, 0.05, 0.065, 0.08, 0.1, 0.13)}
    twin = _turning(0.04, straight, partners=False)
    n = K.partner_numbers(sweep, _turning(0.1, turning, partners=False), 0.1, twin)
    # the networks' stance shares: 0.75, 0.725 and 0.675 at the three slowest MIs, at or above 2/3
    assert n["off_at"] == [0.04, 0.05, 0.065] and n["weight"] == 0.5 and n["bound"] == pytest.approx(2 / 3)
    assert n["slow_same"] and n["separated"]
    assert n["median"] == (pytest.approx(np.median(straight)), pytest.approx(np.median(turning)))
    assert n["straight"] == (1.0, pytest.approx(2 / 6)) and n["tripod"] == (1.0, 1.0)
    other = _turning(0.04, [0.1, 0.2, 0.15, 0.12, 0.3, 0.19], partners=False)  # one seed turned otherwise
    assert not K.partner_numbers(sweep, _turning(0.1, turning, partners=False), 0.1, other)["slow_same"]
    spread = K.partner_numbers(sweep, _turning(0.1, [0.1, 1.4, 0.12, 0.7, 0.2, 1.1], partners=False), 0.1, twin)
    assert not spread["separated"]  # the rates without overlap those with: not by more than the spread
    glue = K.partner_glue(n, 0.1)
    assert glue["pt_off"] == ("0.04, 0.05 and 0.065", None) and glue["pt_verdict"][0].startswith("lower by more")
    fell = replace(sweep[0.1], seeds=[replace(s, heading_rate_deg_s=None) for s in sweep[0.1].seeds[:2]] + sweep[0.1].seeds[2:])
    assert len(K.heading_rates(fell)) == 4  # a seed that fell has no rate and is left out


def test_the_robust_cells_fold_rf_up_at_the_slower_mi_and_with_the_shorter_swing_and_walk_that_swing_level():
    cells, keys = K.robust_cells(0.1, 20.0), K.lost_leg_keys()
    assert keys == {"slower": "one leg off, MI 0.08", "short": "one leg off, 0.17-s swing", "level": "level floor, 0.17-s swing"}
    one = cells["one leg off"]
    slower, short, level = (cells[keys[k]] for k in ("slower", "short", "level"))
    assert slower == replace(one, mi=K.SLOWER_MI) and slower.perturbation == (("disable", "RF", 10.0),)
    assert slower.sim_params().actuation.spring_nm_per_rad == K.scheduled_spring(K.SLOWER_MI) < K.scheduled_spring(0.1)
    assert short.controller_params() == replace(one.controller_params(), swing_s=K.LOST_SWING_S) != one.controller_params()
    assert short.sim_params() == level.sim_params() == one.sim_params() and short.perturbation == one.perturbation
    assert level.controller_params() == short.controller_params() and level.perturbation == () and level.seconds == 20.0
    assert list(K.robust_cells(0.1, 20.0, slower_mi=None)) == [k for k in cells if k not in keys.values()]
