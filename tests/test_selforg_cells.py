"""Chapter 9's cells (experiments.selforg_cells): each is the change it is named for, and a valid Cell."""

import pytest

from medaextra.body.trajectories import straight_line_trajectories
from medaextra.control.cpg import period
from medaextra.control.presets import preset
from medaextra.experiments import self_organization as S
from medaextra.experiments import selforg, study
from medaextra.experiments import selforg_cells as C
from tests.test_self_organization import cell


def test_every_ablation_is_a_valid_cell_that_changes_the_experiment():
    base = selforg.canonical_params(selforg.Cell())
    keys = [selforg.canonical_params(selforg.Cell(**changes)) for changes in C.ABLATIONS.values()]
    assert all(k != base for k in keys) and len({str(k) for k in keys}) == len(keys)


def _spec(changes):
    return study.Runner(range(1, 3), 10.0).spec(**changes)


def test_the_recovery_cells_perturb_half_way_and_the_neighbour_ones_late_on_the_grid_cell():
    cells = C.recovery_cells(20.0, 30.0, (0.025, 0.01))
    assert set(cells) == set(S.RECOVERY_ROWS.values())
    knock, amp = _spec(cells["knock LF"]), _spec(cells["disable RM"])
    assert knock.seconds == 20.0 and knock.perturbation == (("knock", "LF", 10.0),) and knock.alpha == selforg.Cell().alpha
    assert amp.perturbation == (("disable", "RM", 10.0),)
    nb = _spec(cells["disable RM, neighbour term"])
    assert nb.seconds == 30.0 and nb.alpha == 0.025 and nb.perturbation == (("disable", "RM", 21.0),)
    assert nb.overrides == (("feedback.rule", "neighbour"), ("feedback.neighbour_gain", 0.01))
    assert nb.controller_params().feedback.neighbour_gain == 0.01


def test_the_feet_cells_reuse_the_rigid_main_cells_and_put_the_others_on_soft_feet():
    main = {"alpha = 0": cell([[1.0] * 6]), "alpha = 0.03": cell([[0.9] * 6])}
    feet = C.feet_cells(main, "alpha = 0.03")
    assert feet["rigid, alpha = 0"] is main["alpha = 0"] and feet["rigid, alpha = 0.03"] is main["alpha = 0.03"]
    soft0, soft = _spec(feet["compliant, alpha = 0"]), _spec(feet["compliant, alpha = 0.03"])
    assert soft0.alpha == 0.0 and soft.alpha == selforg.Cell().alpha
    for c in (soft0, soft):
        assert c.sim_params().foot_stiffness_n_m > 0 and selforg.Cell().sim_params().foot_stiffness_n_m == 0
    table = S.feet_table(main, study.footfall_table(main))
    assert list(table.columns[-3:]) == ["measured: locked", "measured: cluster", "speed [BL/s]"]


def test_the_toward_cells_differ_only_in_coupling():
    cells = {k: _spec(v) for k, v in C.toward_cells("alpha = 0.03", 0.2, 0.01).items()}
    assert list(cells) == ["uncoupled control", "alpha = 0.03", "alpha = 0.03, Tegotae g = 0.01"]
    params = {k: c.controller_params() for k, c in cells.items()}
    assert all(p.mi == 0.1 and p.swing_s == 0.2 for p in params.values())
    assert all(c.sim_params().foot_stiffness_n_m > 0 for c in cells.values())
    control, fixed, tg = params.values()
    assert control.alpha == 0.0 and control.gate.mode == "none" and fixed.gate.mode != "none"
    assert tg.feedback.rule == "tegotae" and tg.feedback.neighbour_gain == 0.01 and fixed.feedback.neighbour_gain == 0


def test_the_grid_is_every_pair_of_gains_and_its_rows_are_labelled():
    cells = C.grid_cells(30.0)
    assert list(cells) == [(a, g) for a in C.GRID[0] for g in C.GRID[1]]
    c = _spec(cells[(0.025, 0.0075)])
    assert c.seconds == 30.0 and c.alpha == 0.025 and c.controller_params().feedback.neighbour_gain == 0.0075
    rows = S.grid_rows({(0.02, 0.01): "r"})
    assert rows == {"alpha 0.02, g 0.01": "r"}


def test_the_open_loop_tripod_is_the_strokes_at_the_presets_period(monkeypatch):
    p, base, strokes = preset("selforg"), selforg.Cell(), straight_line_trajectories()
    seen = {}
    monkeypatch.setattr(C, "open_loop_walk", lambda s, period_s, seconds, params: seen.update(
        strokes=s, period_s=period_s, seconds=seconds, params=params) or "walk")
    assert C.open_loop_tripod(strokes, p, base, 12.0) == "walk"
    assert seen["strokes"] is strokes and seen["seconds"] == 12.0 and seen["params"] == base.sim_params()
    assert seen["period_s"] == pytest.approx(period(p.mi) * 0.01)  # the CPG's period in 10-ms ticks, in s
