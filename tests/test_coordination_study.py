"""The coordination study (chapter 12): mechanism cells, holds, pulses, the fitted model, tables, targets."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from medaextra.control.presets import MECHANISMS, preset
from medaextra.experiments import coordination as C
from medaextra.experiments import targets as T
from medaextra.experiments.results import GaitView, SeedResult, SelforgResult
from medaextra.experiments.selforg import Cell


def test_mechanism_cells_are_cells_of_the_emergent_preset():
    for name in MECHANISMS:
        cell = C.mechanism_cell(name, mi=0.05, seconds=8.0)
        assert cell.preset == "emergent" and cell.mi == 0.05 and cell.controller_params().mi == 0.05
    assert C.mechanism_cell("Cruse's rules").controller_params() == Cell(preset="coordinated").controller_params()
    with pytest.raises(ValueError, match="mechanism_cell.name = 'walknet'"):
        C.mechanism_cell("walknet")


def test_holds_fall_in_late_stance_and_weak_drives_do_not_hold():
    table = C.hold_table(preset("emergent"), drives=(0.05, 0.2))
    assert list(table.columns) == ["RF", "RM", "RH", "LF", "LM", "LH"]
    assert table.loc[0.05].isna().all()  # MI 0.1: the unit keeps cycling
    assert ((table.loc[0.2] > 0.8) & (table.loc[0.2] < 1.0)).all()


def test_neighbour_input_sums_each_legs_weights():
    w = np.eye(6)[[1, 0, 1, 4, 3, 4]]
    out = C.neighbour_input({"w": w, "twice": 2 * w})
    assert out.loc["w"].tolist() == [1.0] * 6 and out.loc["twice", "LM"] == 2.0


def test_tick_jitter_is_one_tick_per_step():
    period, dt = 0.45, 0.01
    sigma = C.tick_jitter(period, dt)
    assert sigma * np.sqrt(period) == pytest.approx(dt / period)  # the phase scatter accumulated over one step


def test_load_shares_are_one_when_the_weight_spreads_equally():
    stance = np.array([[1, 1, 1, 1, 1, 1], [1, 0, 1, 0, 1, 0]], bool)
    force = np.array([[30.0] * 6, [60, 0, 60, 0, 60, 0]])
    np.testing.assert_allclose(C.load_shares(force, stance, np.full(6, 30.0)), 1.0)


@pytest.fixture(scope="module")
def response():
    return C.phase_response(C.mechanism_cell("Cruse's rules", mi=0.1, seconds=10.0), leg="LM", n_phases=2,
                            from_s=8.0, jobs=1)


def test_phase_response_reads_every_leg_after_each_pulse(response):
    assert response.shift.shape == (2, 6) and response.receiver_phases.shape == (2, 6)
    assert np.all(np.diff(response.pulse_phases) > 0) and response.pulse_phases[0] < 0.05
    assert response.drive_s > 0 and 0 < response.duty < 1
    np.testing.assert_array_equal(response.in_stance("LM"), 0.0)  # Cruse's rules do not read load


def test_phase_response_needs_a_walk_long_enough():
    with pytest.raises(ValueError, match="phase_response.cell.seconds"):
        C.phase_response(C.mechanism_cell("Cruse's rules", seconds=6.0), from_s=5.5, n_phases=1, jobs=1)
    with pytest.raises(ValueError, match="phase_response.leg"):
        C.phase_response(C.mechanism_cell("Cruse's rules", seconds=6.0), leg="XX")


def test_fitted_model_reads_the_period_and_loads_of_a_walk():
    model = C.fitted_model(C.mechanism_cell("Cruse's rules", mi=0.1, seconds=7.0), from_s=4.0)
    params = preset("coordinated")
    assert model.coordination == params.coordination
    assert model.period_s == pytest.approx(params.period_s, rel=0.15)
    assert np.all(np.array(model.load_share) > 0.2) and np.all(np.array(model.load_share) < 2.0)
    assert model.noise == pytest.approx(C.tick_jitter(model.period_s, 0.01))


def test_models_and_predictions_on_two_workers_are_those_of_one():
    import pickle

    models = C.fitted_models(("Cruse's rules",), (0.1,), seconds=6.0, jobs=2)
    assert models == C.fitted_models(("Cruse's rules",), (0.1,), seconds=6.0, jobs=1)
    models = {**models, "no noise": replace(models[("Cruse's rules", 0.1)], noise=0.0)}
    two, one = C.predictions(models, 20, seconds=6.0, jobs=2), C.predictions(models, 20, seconds=6.0, jobs=1)
    assert list(two) == list(models) and all(pickle.dumps(two[k]) == pickle.dumps(one[k]) for k in models)


def _seed(seed, locked, cls, phases, duty=0.55, tcs=0.8):
    view = GaitView(locked=locked, gait_class=cls, template=cls, class_distance=0.0, convergence_cycles=2,
                    convergence_s=1.0, mean_phases=list(phases), max_window_std_rad=0.01, period_cv=0.01,
                    duty=[duty] * 6, direction="back-to-front", steps_per_cycle=[1.0] * 6, cycles=40, phases=[])
    return SeedResult(seed=seed, commanded=view, measured=view, speed_bl_s=0.9, fell=False, heading_change_deg=5.0,
                      alpha_final=[0.0] * 6, cost_of_transport=1.0, distance_m=2.0, cycle_starts=[], locked_variants={},
                      contact_duty_factor=[duty] * 6, commanded_duty_factor=[duty] * 6, tcs=tcs)


TRIPOD = (0.5, 0.0, 0.5, 0.0, 0.5, 0.0)


def test_tables_and_targets_from_results():
    cell = Cell(preset="coordinated", seconds=20.0)
    good = SelforgResult(cell, [_seed(s, True, "tripod", TRIPOD) for s in range(1, 5)])
    bad = SelforgResult(cell, [_seed(1, False, "unclassified", (0.1, 0.3, 0.7, 0.2, 0.9, 0.0), duty=0.7, tcs=0.1)])
    row = C.mechanism_row(good)
    assert row["locked"] == 1.0 and row["class"] == "tripod" and row["TCS"] == pytest.approx(0.8)
    table = C.mechanism_table({("a", 0.1): good, ("b", 0.1): bad})
    assert table.index.names == ["mechanism", "MI"] and table.loc[("b", 0.1), "locked"] == 0.0
    assert T.class_fraction(good, "tripod") == 1.0 and T.class_fraction(bad, ("tripod", "wave")) == 0.0
    assert T.contralateral_error(TRIPOD) == 0.0 and T.template_error(TRIPOD) == 0.0
    assert T.template_error(np.array(TRIPOD) + [0.02, 0, 0, 0, 0, 0]) == pytest.approx(0.02)
    cell_slow = Cell(preset="coordinated", seconds=20.0, mi=0.05)
    slow = SelforgResult(cell_slow, [_seed(s, True, "tripod", TRIPOD, duty=0.77) for s in range(1, 5)])
    perturbed = {"knock": good, "middle legs off": good, "one leg off": good, **{k: good for k in T.GROUNDS}}
    goals = T.target_rows({0.05: slow, 0.1: good}, bad, perturbed, 1.1, 0.05)
    assert isinstance(goals, pd.DataFrame) and len(goals) == 21
    assert goals.loc["operating MI: share of seeds in one canonical class", "met"]
    assert goals.loc["slow end: share in tetrapod or wave", "distance"] == pytest.approx(0.8)
    assert goals.loc["stance share at the slow end (tetrapod)", "distance"] == pytest.approx(0.07)
    assert goals.loc["stance share falls with MI (1 = yes)", "met"]  # 0.77 at MI 0.05, 0.55 at 0.1
    assert goals.loc["cost of transport / open-loop tripod", "met"] and T.ratio(1.0, None) is None
    assert pd.isna(goals.loc["adaptive springs: worst share in one class over MI (not built)", "measured"])
    adapted = T.target_rows({0.05: slow, 0.1: good}, bad, perturbed, 1.1, 0.05, adapted={0.05: slow, 0.1: bad})
    assert adapted.loc["adaptive springs: worst share in one class over MI", "measured"] == 0.0  # bad: none in a class
    assert not adapted.loc["adaptive springs: worst share in one class over MI", "met"] and len(adapted) == 21


def test_the_median_seed_s_cycles_count_a_seed_that_never_recovers_as_never():
    from dataclasses import replace

    cell = Cell(preset="coordinated", seconds=20.0)

    def cell_of(cycles):
        seeds = [_seed(k + 1, True, "tripod", TRIPOD) for k in range(len(cycles))]
        seeds = [replace(s, measured=replace(s.measured, recovery={"relocked_cycles": c, "returned_cycles": c}))
                 for s, c in zip(seeds, cycles)]
        return SelforgResult(cell, seeds)

    assert T.median_cycles(cell_of([3, 2, None, 4]), "relocked_cycles") == 3.5  # the never is the largest
    assert T.median_cycles(cell_of([3, None, None, 4]), "relocked_cycles") is None  # the median seed never does
    assert T.median_cycles(cell_of([1, 1, 2]), "returned_cycles") == 1.0
    perturbed = {"knock": cell_of([1, 1, 2]), "middle legs off": cell_of([3, 3, None, None]),
                 "one leg off": cell_of([None] * 3), **{k: cell_of([1]) for k in T.GROUNDS}}
    goals = T.target_rows({0.1: cell_of([1, 1])}, cell_of([1]), perturbed, 1.0, 0.05)
    assert goals.loc["knock (half a cycle): median seed's cycles to return", "measured"] == 1.0
    assert not goals.loc["both middle legs off: median seed's cycles to relock", "met"]  # 2 of 4 never relock
    assert pd.isna(goals.loc["both middle legs off: median seed's cycles to relock", "measured"])


def test_band_target_measures_the_distance_outside_the_band():
    assert T.band_target("x", 0.55, 0.5, 0.6)["distance"] == 0.0
    assert T.band_target("x", 0.65, 0.5, 0.6)["distance"] == pytest.approx(0.05)
    assert T.band_target("x", None, 0.5, 0.6)["met"] is False


def test_pattern_distance_counts_the_mirror():
    tetra = np.array([0.0, 2 / 3, 1 / 3, 2 / 3, 1 / 3, 0.0])
    mirror = np.array([1 / 3, 0.0, 2 / 3, 2 / 3, 1 / 3, 0.0])
    assert C.pattern_distance(tetra, mirror) == pytest.approx(0.0, abs=1e-12)
    assert C.pattern_distance(tetra, None) is None
    assert C.phases_text(TRIPOD) == "0.50 0.00 0.50 0.00 0.50"


def test_winner_cells_perturb_the_coordinated_preset():
    cells = C.winner_cells(at_s=10.0)
    assert set(T.GROUNDS) < set(cells) and all(c.preset == "coordinated" for c in cells.values())
    assert [p.leg for p in cells["middle legs off"].perturbations()] == ["RM", "LM"]


def test_ipsilateral_lags_of_the_templates():
    from medaextra.analysis.gait import TEMPLATES

    np.testing.assert_allclose(T.ipsilateral_lags(TEMPLATES["tetrapod"]), [1 / 3] * 4)
    np.testing.assert_allclose(T.ipsilateral_lags(TEMPLATES["tripod"]), [0.5] * 4)
    assert T.ipsilateral_lags(None) is None
