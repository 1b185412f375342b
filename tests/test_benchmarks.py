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
