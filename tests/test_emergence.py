"""The emergence study's cells, criterion and targets (chapter 10), on synthetic seeds with known gaits."""

import numpy as np
import pytest

from medaextra.analysis import footfalls, gait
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
    return SelforgResult(params=selforg.SelforgParams(seconds=12.0), seeds=seeds)


def test_cells_are_the_emergent_preset_with_the_neighbour_gain_scaled_by_alpha():
    c = E.cell(alpha=0.06, ratio=0.5, mi=0.15)
    cp = c.controller_params()
    assert c.preset == "emergent" and cp.mi == 0.15 and cp.alpha == 0.06 and cp.feedback.neighbour_gain == 0.03
    assert dict(c.sim_params().__dict__)["foot_stiffness_n_m"] > 0  # compliant feet come with the preset
    adaptive = E.cell(alpha=None).controller_params()
    assert adaptive.alpha is None and adaptive.adaptation == "budget"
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
