"""Chapters 7 and 8's numbers, from synthetic runs and seed rows with known answers."""

import numpy as np
import pandas as pd
import pytest

from medaextra.control import presets
from medaextra.control.learning import DualRateParams
from medaextra.experiments import adaptation as A
from tests.test_trace import make_trace

KEYS = [(name, label) for name in ("thesis", "corrected") for label in A.ALPHAS] + [A.POLARITY]


def run(period_ticks: int = 40, m: int = 1500):
    """A 15-s trace whose CPGs turn once per ``period_ticks`` (leg i a little later than leg 0)."""
    t = np.arange(1, m + 1) * 0.01
    phase = 2 * np.pi * (np.arange(m)[:, None] / period_ticks + np.arange(6) / 12)
    base = make_trace(m=m)
    signals = {**base.signals, "cpg": np.stack([np.sin(phase), -np.cos(phase)], axis=-1),
               "alpha": np.tile(np.linspace(0.1, 0.2, 6), (m, 1)), "error": np.full((m, 6), 0.5),
               "network_targets": np.full((m, 6, 3), -1.0)}
    assert np.allclose(base.t, t)
    return make_trace(m=m, signals=signals)


def seeds(shift: float = 0.0, n: int = 3) -> pd.DataFrame:
    rows = {"jitter_s": 0.02 + shift + 0.001 * np.arange(n), "period_s": 0.45 - shift + 0.001 * np.arange(n),
            "error_late": np.full(n, 0.5), "fore_fti_min_deg": np.full(n, -130.0), "agreement": np.full(n, 0.6),
            "touchdowns_per_cycle": np.full(n, 2.0), "coherence_max": np.full(n, 0.5), "contact_fraction": 0.5 + shift,
            "speed_bl_s": np.full(n, 0.05), "distance_m": np.full(n, 0.3 + shift),
            "heading_rate_deg_s": np.full(n, 2.0)}
    rows.update({f"alpha_{leg}": np.full(n, 0.107) for leg in ("RF", "RM", "RH", "LF", "LM", "LH")})
    rows.update({f"alpha_{seg}": np.full(n, 0.107) for seg in ("fore", "mid", "hind")})
    return pd.DataFrame(rows, index=pd.Index(range(1, n + 1), name="seed"))


def test_variants_are_the_presets_at_each_alpha():
    v = A.variants()
    assert list(v) == KEYS
    assert v[("corrected", "fixed 0.1")] == presets.preset("corrected", 0.1)
    assert v[A.POLARITY].forward_model.polarity == "intended"
    assert list(A.variants(labels=("adaptive",), polarity=False)) == [("thesis", "adaptive"), ("corrected", "adaptive")]


def test_cycle_numbers_of_known_cycles():
    runs = {key: run() for key in KEYS}
    over = {key: seeds() for key in KEYS}
    n = A.cycle_numbers(runs, over)
    assert n["period_open"] == pytest.approx(0.4, abs=1e-3) and n["jitter_thesis_fixed"] < 0.011  # to the tick
    np.testing.assert_allclose(n["periods_thesis_adaptive"], 0.4, atol=1e-3)
    assert n["open_jitter"] == pytest.approx(0.022)  # the seeds' largest
    assert n["fed_jitter"] == A.pooled(over, [("thesis", "fixed 0.1"), ("thesis", "adaptive")], "jitter_s")
    assert len(n["corrected_periods"]) == 6 and n["jitter_seeds_corr"] == pytest.approx(0.021)


def test_alpha_numbers_of_known_runs():
    runs = {key: run() for key in KEYS}
    over = {key: seeds() for key in KEYS}
    p = DualRateParams()
    n = A.alpha_numbers(runs, over, p)
    np.testing.assert_allclose(n["alpha_thesis_final"], np.linspace(0.1, 0.2, 6))
    assert n["error_thesis"] == 0.5 and n["polarity_ratio"] == 1.0 and n["polarity_interval"] == (1.0, 1.0)
    assert n["near"].all()  # 0.107 is the fixed point of an error of 0.5
    assert n["fore_fti_min"] == pytest.approx(np.degrees(-1.0)) and n["fore_fti_clipped"] in (0.0, 1.0)
    np.testing.assert_allclose(n["alpha_seeds_by_segment"], 0.107)


def test_contact_and_path_numbers_of_known_runs():
    runs = {key: run() for key in KEYS if key[1] != "open loop" and key != A.POLARITY}
    over = {key: seeds(0.1 if key[0] == "corrected" else 0.0) for key in runs}
    n = A.contact_numbers(runs, over, 15.0, 0.4)
    assert n["agree_thesis"] == 1.0 and n["contact_thesis"] == pytest.approx(0.5, abs=0.01)
    assert n["td_per_cycle_thesis"] == pytest.approx(2.0, abs=0.1)  # a touch-down every 20 ticks, a cycle of 40
    assert len(n["thesis_seeds"]) == 6 and len(n["coh_thesis"]) == 5 and np.allclose(n["coh_thesis"], 1.0)
    p = A.path_numbers(runs, over)
    assert p["thesis_distance_seeds"] == pytest.approx(0.3) and p["corr_distance_seeds"] == pytest.approx(0.4)
    assert p["n_walks"] == 12 and not p["straight"].any() and p["corr_rate_both"] == 2.0
    assert p["thesis_speed_bl"] == runs[("thesis", "adaptive")].metrics()["speed_bl_s"]


def test_the_corrected_preset_is_farther_per_run_only_where_its_distances_lie_apart():
    runs = {key: run() for key in KEYS if key[1] != "open loop" and key != A.POLARITY}
    over = {key: seeds(0.1 if key[0] == "corrected" else 0.0) for key in runs}
    spread = seeds(0.0, n=5)
    spread["distance_m"] = [0.1, 0.5, 0.2, 0.6, 0.3]  # with the learner the corrected runs overlap the thesis ones
    over[("corrected", "adaptive")] = spread
    p = A.path_numbers(runs, over)
    assert p["farther"] == {"fixed 0.1": True, "adaptive": False}
    assert p["thesis_fixed_distance_seeds"] == pytest.approx(0.3)
    assert A.distance_verdict(False, 0.3) == "is not apart from the thesis preset's 0.3 m over these seeds"
    assert A.distance_verdict(True, 2.04).startswith("lies above the thesis preset's 2.0 m")
    assert p["fixed_distance_ratio"] == pytest.approx(0.4 / 0.3)
