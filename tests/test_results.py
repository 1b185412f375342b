"""Typed study results: a seed's record survives JSON, and a cell's agreement has known answers."""

import json
from dataclasses import replace

import numpy as np
import pytest

from medaextra.analysis import footfalls, gait
from medaextra.experiments import selforg
from medaextra.experiments.results import Agreement, SeedResult, SelforgResult

TRIPOD = gait.TEMPLATES["tripod"]


def seed_record(seed, contact, heading=0.0, speed=0.3, rate=0.0):
    """A flat record of one seed whose commanded and measured events are the synthetic ``contact`` (``heading``:
    its turn since the release, deg; ``rate``: its turn per second after the feedback onset, deg/s)."""
    summary = gait.analyse(*contact).summary()
    return {"seed": seed, **summary, **{f"contact_{k}": v for k, v in summary.items()}, "speed_bl_s": speed,
            "fell": False, "heading_change_deg": heading, "heading_rate_deg_s": rate, "alpha_final": [0.03] * 6, "cost_of_transport": 2.0,
            "distance_m": 1.0, "cycle_starts": [], "contact_locked_variants": {"v": summary["locked"]}}


@pytest.fixture(scope="module")
def real():
    return selforg.run_seed(selforg.Cell(seconds=6.0), 2)


def test_a_seed_round_trips_through_json(real):
    flat = real.to_json()
    json.dumps(flat, allow_nan=False)
    assert SeedResult.from_json(json.loads(json.dumps(flat))) == real
    assert {"locked", "contact_locked", "phases", "contact_phases", "contact_locked_variants", "undefined"} <= set(flat)
    assert "speed_before_bl_s" not in flat  # only perturbed runs report speeds before and after
    assert real.view("measured") is real.measured and len(real.alpha_final) == 6
    for key in ("clean_share", "contact_duty_factor", "commanded_duty_factor"):
        assert len(flat[key]) == 6 and all(0.0 <= v <= 1.0 for v in flat[key]), key
    row = SelforgResult(params=selforg.Cell(seconds=6.0), seeds=[real]).to_json()["seeds"][0]
    assert row["contact_duty_factor"] == flat["contact_duty_factor"] and "clean_share" in row


def test_footfall_summary_of_known_seeds():
    good = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0)
    seeds = []
    for i, share in enumerate([[1.0] * 6, [1.0] * 5 + [0.9], [0.96] * 6, [0.5] * 6]):
        rec = seed_record(i, good) | {"clean_share": share, "contact_duty_factor": [0.65] * 6,
                                      "commanded_duty_factor": [0.7] * 6}
        seeds.append(SeedResult.from_json(rec))
    summary = SelforgResult(params=None, seeds=seeds).footfall_summary()
    np.testing.assert_allclose(summary["clean_share"], [0.865] * 5 + [0.84])
    assert summary["clean_seeds"] == 0.5  # two of four seeds step cleanly on every leg in >= 95 % of cycles
    np.testing.assert_allclose(summary["duty_error"], [-0.05] * 6)
    assert SelforgResult(params=None, seeds=[SeedResult.from_json(seed_record(9, good))]).footfall_summary() == {
        "clean_share": None, "clean_seeds": None, "duty_error": None}


def test_agreement_and_the_table_row_of_known_seeds():
    good = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0)
    bad = footfalls.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0, jitter_s=0.05)
    cell = SelforgResult(params=selforg.Cell(seconds=12.0),
                         seeds=[SeedResult.from_json(seed_record(i, good if i < 8 else bad, heading=5.0 * i,
                                                                rate=0.3 * (9 - i))) for i in range(10)])
    a = cell.agreement("commanded")
    assert isinstance(a, Agreement) and a.fraction_locked == 0.8 and a.majority_class == "tripod"
    assert a.majority_fraction == 0.8 and a.cluster_fraction == 1.0 and len(a.cluster_seeds) == 10
    assert cell.locked_in_cluster() == 0.8
    np.testing.assert_allclose(cell.cluster_mean(), TRIPOD, atol=0.02)
    assert cell.mean_heading_deg() == pytest.approx(22.5)
    # straight: under 1 deg/s after the onset (seeds 6-9), whatever the turn before it (seed 9: 45 deg)
    assert cell.straight_fraction() == 0.4 and cell.straight_fraction(max_rate_deg_s=0.5) == 0.2
    unknown = replace(cell, seeds=[replace(s, heading_rate_deg_s=None) for s in cell.seeds])
    assert unknown.straight_fraction() == 0.0  # a seed without the rate is not counted straight
    assert cell.sensitivity() == {"as defined": 0.8, "v": 0.8}
    row = cell.row()
    assert row["measured: majority class"] == "tripod" and row["falls"] == 0
    assert cell.aggregate["contact_fraction_locked"] == 0.8 and cell.alpha_final().shape == (10, 6)
