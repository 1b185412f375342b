"""Across cells: the best cell, what removing an ingredient does, the emergence criterion."""

import pandas as pd
import pytest

from medaextra.analysis import footfalls, gait
from medaextra.experiments import selforg, study
from medaextra.experiments.results import SeedResult, SelforgResult
from tests.test_results import seed_record

GOOD = footfalls.synthetic_contact(gait.TEMPLATES["tripod"], 0.45, 0.6, 12.0)
BAD = footfalls.synthetic_contact(gait.TEMPLATES["tripod"], 0.45, 0.6, 12.0, jitter_s=0.05)


def cell(n_good, n=10, speed=0.35):
    return SelforgResult(params=selforg.Cell(seconds=12.0),
                         seeds=[SeedResult.from_json(seed_record(i, GOOD if i < n_good else BAD, speed=speed))
                                for i in range(n)])


def test_best_table_and_emergence():
    cells = {"none": cell(0, speed=0.1), "half": cell(5), "most": cell(9)}
    assert study.best(cells, lambda c: c.agreement().fraction_locked) == ("most", 0.9)
    assert study.best({"none": cells["none"]}, lambda c: c.agreement().fraction_locked) == (None, 0.0)
    t = study.table(cells)
    assert list(t.index) == ["none", "half", "most"] and t.loc["most", "measured: locked"] == 0.9
    em = study.emergence(cells)
    assert em.met and em.measured_class == ("most", 0.9) and em.measured_locked_class == "tripod"
    assert em.fast_cells == 2 and em.n_cells == 3


def test_effects_in_words():
    values = pd.Series({"base": 0.5, "a": 0.2, "b": 0.7, "c": 0.5})
    text = study.effects(values, "base", "locking")
    assert text.startswith("removing an ingredient lowers the locking most in the row a (20%)")
    assert "it rises in the row b (70%)" in text and text.endswith("(with every ingredient: 50%)")
    both = study.effects(pd.Series({"base": 0.5, "a": 0.9, "b": 0.7}), "base", "locking")
    assert both.startswith("the locking rises in the rows a (90%), b (70%)")
    assert study.effects(pd.Series({"base": 0.5, "x": 0.5}), "base", "locking").startswith("no removal changes")


def test_unloading_of_a_short_run():
    un = study.unloading(selforg.Cell(seconds=6.0), 1)
    assert un.footfalls.shape == un.trace.foot_force.shape and 0 <= un.stance_short <= 1
    assert un.footfall_trace["contact"].max() == 1.0 and len(un.stance_runs) + len(un.swing_runs) > 0
    with pytest.raises(KeyError):
        un.trace["no such signal"]


def test_footfall_table_of_known_seeds():
    from medaextra.analysis import footfalls as ff
    from medaextra.experiments.results import SeedResult, SelforgResult
    from tests.test_results import TRIPOD, seed_record

    good = ff.synthetic_contact(TRIPOD, 0.45, 0.6, 12.0)
    rec = seed_record(1, good) | {"clean_share": [0.8, 1.0, 1.0, 0.9, 1.0, 0.96],
                                  "contact_duty_factor": [0.6, 0.7, 0.72, 0.62, 0.7, 0.7],
                                  "commanded_duty_factor": [0.7] * 6}
    cells = {"a": SelforgResult(params=None, seeds=[SeedResult.from_json(rec)]),
             "no data": SelforgResult(params=None, seeds=[SeedResult.from_json(seed_record(2, good))])}
    t = study.footfall_table(cells)
    assert list(t.index) == ["a"]  # a cell without the per-cycle counts has no row
    row = t.loc["a"]
    assert row["worst leg"] == "RF" and row["clean, worst leg"] == 0.8 and row["seeds clean on every leg"] == 0.0
    assert row["duty error, fore legs"] == pytest.approx(-0.09)
    assert row["duty error, mid and hind"] == pytest.approx(0.005)


def test_best_by_breaks_ties_with_the_next_measure_and_the_runner_binds_seeds():
    cells = {"a": cell(6), "b": cell(8, speed=0.2), "c": cell(8)}
    assert study.best_by(cells, study.locked_share) == "b"  # the first of the tie
    assert study.best_by(cells, study.locked_share, lambda r: r.aggregate["mean_speed_bl_s"]) == "c"
    assert study.shared_share(cells["a"]) == cells["a"].agreement("measured").cluster_fraction
    assert study.locked_on_shared(cells["c"]) == cells["c"].locked_in_cluster()
    run = study.Runner((1,), 6.0)
    r = run(alpha=0.0)
    assert [s.seed for s in r.seeds] == [1] and r.params.seconds == 6.0 and r.params.alpha == 0.0
    assert run(selforg.Cell(preset="emergent"), seconds=7.0).params.seconds == 7.0


def test_runner_many_runs_the_cells_as_calling_it_would(monkeypatch):
    calls = []

    def fake(params, seed):
        calls.append((params.alpha, params.seconds, seed))
        return SeedResult.from_json(seed_record(seed, GOOD))

    monkeypatch.setattr(selforg, "run_seed", fake)
    monkeypatch.setenv("MEDAEXTRA_JOBS", "1")
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    run = study.Runner((1, 2), 6.0)
    many = run.many({"zero": selforg.Cell(alpha=0.0), "low": selforg.Cell(alpha=0.01, seconds=30.0)})
    assert list(many) == ["zero", "low"] and calls == [(0.0, 6.0, 1), (0.0, 6.0, 2), (0.01, 6.0, 1), (0.01, 6.0, 2)]
    assert many["low"].params == run.spec(selforg.Cell(alpha=0.01)) and many["low"].seeds == run(alpha=0.01).seeds
    kept = run.many({"again": many["zero"], "changed": {"alpha": 0.02}})
    assert kept["again"] is many["zero"] and kept["changed"].params.alpha == 0.02 and len(calls) == 8
    with pytest.raises(ValueError, match=r"Runner\.many\.cells\['x'\] = 3 is invalid"):
        run.many({"x": 3})


def test_a_shown_table_has_the_same_values_with_each_view_written_once():
    cells = {"none": cell(0, speed=0.1), "half": cell(5), "most": cell(9)}
    t = study.table(cells, extra=("measured: median distance to nearest template",))
    s = study.shown(t)
    assert list(s.columns) == ["none", "half", "most"]
    views = list(s.index.get_level_values(0))
    assert views == sorted(views, key=["commanded", "measured", ""].index)  # each view's measures together
    assert views.count("measured") == 6 and s.index[-1] == ("", "falls")  # the extra measured column joins them
    for (view, measure), row in s.iterrows():
        name = f"{view}: {measure}" if view else measure
        assert list(row) == list(t[name]), name  # the values are the table's own
    wide = study.shown(t[["measured: locked", "speed [BL/s]", "commanded: locked"]], transpose=False)
    assert list(wide.columns) == [("measured", "locked"), ("", "speed [BL/s]"), ("commanded", "locked")]
    assert list(wide.index) == ["none", "half", "most"] and wide[("measured", "locked")].tolist() == [0.0, 0.5, 0.9]
