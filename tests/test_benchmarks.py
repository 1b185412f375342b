"""Benchmarks report ratios measured side by side."""

import pytest

from medaextra.experiments import benchmarks


def test_benchmark_reports_consistent_numbers():
    b = benchmarks.benchmark(ticks=50, repeats=1)
    assert b["ratio"] == pytest.approx(b["steps_per_s_closed_loop"] / b["steps_per_s_bare"])
    assert b["real_time_factor_closed_loop"] == pytest.approx(b["steps_per_s_closed_loop"] * 0.002)


@pytest.mark.slow
def test_seed_benchmark_compares_the_same_work_both_ways():
    b = benchmarks.seed_benchmark(seconds=6.0, seeds=2, repeats=1)
    assert b["same_results"] is True
    for name in ("prepare", "phase", "cell"):
        assert b[f"{name}_ratio"] == pytest.approx(b[f"{name}_baseline_s"] / b[f"{name}_s"])
        assert b[f"{name}_s"] > 0
    with pytest.raises(ValueError, match="seeds"):
        benchmarks.seed_benchmark(seeds=0)


def test_tick_benchmark_compares_the_loop_with_the_physics_inside_it():
    b = benchmarks.tick_benchmark(preset="selforg", seconds=1.0, repeats=1)
    assert b["ticks"] == 100 and b["physics_steps"] == 500
    assert 0.0 < b["engine_s"] < b["closed_s"]
    assert b["ratio"] == pytest.approx(b["engine_s"] / b["closed_s"])
    assert b["python_share"] == pytest.approx(1.0 - b["ratio"])
    assert b["ratio_bare"] == pytest.approx(b["bare_s"] / b["closed_s"])
    assert b["tick_ms"] == pytest.approx(1e3 * b["closed_s"] / 100)
    with pytest.raises(ValueError, match="repeats"):
        benchmarks.tick_benchmark(repeats=0)


def test_tick_verdict_names_the_target_and_the_distance_to_it():
    assert benchmarks.TICK_RATIO_TARGET == 0.85
    short = benchmarks.tick_verdict({"ratio": 0.54})
    assert short == ("falls short of the book's target, a ratio of at least 0.85 (Python at most 15 % of a tick), "
                     "by 0.31")
    assert benchmarks.tick_verdict({"ratio": 0.9}).startswith("reaches the book's target")
    assert benchmarks.tick_verdict({"ratio": 0.9}).endswith("with 0.05 to spare")
    assert benchmarks.tick_verdict({"ratio": 0.5}, target=0.6).endswith("(Python at most 40 % of a tick), by 0.10")
