"""One controller on many seeds: a row per seed, the same on any number of workers, cached."""

import json

import pytest

from medaextra.control import presets
from medaextra.experiments import replicates as R
from medaextra.experiments.walk import walk, walks


def test_rows_per_seed_on_one_and_two_workers_and_from_the_cache(tmp_path):
    p = presets.preset("corrected", alpha=0.1)
    one = R.walk_seeds(p, [2, 1], seconds=5.0, jobs=1)
    two = R.walk_seeds(p, [1, 2, 2], seconds=5.0, jobs=2, cache_dir=tmp_path)
    assert list(one.index) == [1, 2] and one.equals(two)
    again = R.walk_seeds(p, [1, 2], seconds=5.0, jobs=2, cache_dir=tmp_path)
    assert again.equals(one)
    row = one.loc[1]
    assert 0.0 <= row["contact_fraction"] <= 1.0 and 0.0 <= row["agreement"] <= 1.0
    turn = walk(p, seconds=5.0, seed=1).turn_deg(p.learning_start_s)  # after the onset, not since the release
    assert row["heading_rate_deg_s"] == pytest.approx(abs(turn) / (5.0 - p.learning_start_s), rel=1e-2)
    assert row["alpha_fore"] == pytest.approx((row["alpha_RF"] + row["alpha_LF"]) / 2)
    assert row["alpha_RF"] == pytest.approx(0.1)  # fixed alpha
    assert one.loc[1, "distance_m"] != one.loc[2, "distance_m"]  # two seeds, two walks


def test_many_controllers_in_one_go_are_walk_seeds_of_each(tmp_path):
    a, b = presets.preset("corrected", alpha=0.1), presets.preset("thesis", alpha=0.1)
    first = R.walk_seeds(a, [1], seconds=4.0, jobs=1, cache_dir=tmp_path)
    many = R.walk_seeds_many({"a": a, "b": b, "a again": a}, [1, 2], seconds=4.0, jobs=2, cache_dir=tmp_path)
    assert list(many) == ["a", "b", "a again"] and many["a"].equals(many["a again"])
    assert many["a"].loc[[1]].equals(first)
    assert many["b"].equals(R.walk_seeds(b, [1, 2], seconds=4.0, jobs=1))
    with pytest.raises(ValueError, match=r"walk_seeds_many.params\['b'\]"):
        R.walk_seeds_many({"b": "thesis"}, [1], seconds=4.0)


def test_walks_the_caller_has_give_their_seeds_rows_without_walking_again(tmp_path, monkeypatch):
    a, b = presets.preset("corrected", alpha=0.1), presets.preset("thesis", alpha=0.1)
    params = {("corrected", "fixed"): a, ("thesis", "fixed"): b}
    walked = walks(params, seconds=4.0, seed=2, snapshots_at=(3.5,))  # the figures' runs, with their pictures
    plain = R.walk_seeds_many(params, [1, 2, 3], seconds=4.0, jobs=1)
    calls = []
    monkeypatch.setattr(R, "walk", lambda p, seconds, seed: calls.append(seed) or walk(p, seconds=seconds, seed=seed))
    given = R.walk_seeds_many(params, [1, 2, 3], seconds=4.0, jobs=1, cache_dir=tmp_path, walked=walked, walked_seed=2)
    assert sorted(calls) == [1, 1, 3, 3]  # seed 2 of each controller came from its trace
    assert all(given[k].equals(plain[k]) for k in params)  # the same rows, to the bit
    calls.clear()
    again = R.walk_seeds_many(params, [1, 2, 3], seconds=4.0, jobs=1, cache_dir=tmp_path)
    assert sorted(calls) == [2, 2] and all(again[k].equals(plain[k]) for k in params)  # seed 2 was not cached
    one = {("thesis", "fixed"): walked[("thesis", "fixed")]}  # a trace for some of the controllers only
    assert R.walk_seeds_many(params, [2], seconds=4.0, jobs=1, walked=one, walked_seed=2)[("thesis", "fixed")].equals(
        plain[("thesis", "fixed")].loc[[2]])
    with pytest.raises(ValueError, match=r"walk_seeds_many.walked_seed = 5 is invalid"):
        R.walk_seeds_many(params, [1, 2], seconds=4.0, walked=walked, walked_seed=5)
    swapped = {("corrected", "fixed"): walked[("thesis", "fixed")]}
    with pytest.raises(ValueError, match=r"walk_seeds_many.walked\[\('corrected', 'fixed'\)\] = 'thesis, fixed'"):
        R.walk_seeds_many(params, [2], seconds=4.0, walked=swapped, walked_seed=2)
    with pytest.raises(ValueError, match=r"walk_seeds_many.walked\[.*\] = 4.0 is invalid: must be a walk of 3 s"):
        R.walk_seeds_many(params, [2], seconds=3.0, walked=one, walked_seed=2)


@pytest.mark.parametrize("seeds", [[], [-1], [1.5], "12", None])
def test_bad_seeds_are_refused(seeds):
    with pytest.raises(ValueError, match="walk_seeds"):
        R.walk_seeds(presets.preset("corrected", alpha=0.1), seeds, seconds=1.0)


def _computed(cluster) -> int:
    """Tasks of walk_seeds' per-seed function (``_one``) that the cluster's scheduler saw finish."""
    return sum(prefix.state_counts["memory"] for name, prefix in cluster.scheduler.task_prefixes.items()
               if name.strip("_") == "one")


@pytest.mark.slow
def test_a_dask_cluster_of_two_workers_gives_the_rows_of_one_and_of_two_processes(dask_cluster, monkeypatch):
    from medaextra.experiments import cluster

    p = presets.preset("corrected", alpha=0.1)
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    one = R.walk_seeds(p, [1, 2], seconds=4.0, jobs=1)  # a short walk, past the feedback onset (3 s)
    two = R.walk_seeds(p, [2, 1], seconds=4.0, jobs=2)
    explicit = R.walk_seeds(p, [1, 2], seconds=4.0, scheduler=dask_cluster.scheduler_address)
    before = _computed(dask_cluster)
    monkeypatch.setenv("MEDAEXTRA_DASK", dask_cluster.scheduler_address)  # no scheduler named: the variable's
    monkeypatch.setattr(cluster, "run_parallel", lambda *a, **k: pytest.fail("the seeds ran on worker processes"))
    from_env = R.walk_seeds(p, [1, 2], seconds=4.0)
    assert _computed(dask_cluster) == before + 2 and before >= 2
    rows = [json.dumps(f.to_dict(orient="index")) for f in (one, two, explicit, from_env)]  # NaN as NaN
    assert rows[0] == rows[1] == rows[2] == rows[3] and one.loc[1, "distance_m"] != one.loc[2, "distance_m"]
    assert all(f.equals(one) for f in (two, explicit, from_env))


def test_jobs_default_to_medaextra_jobs_else_the_cores(monkeypatch, pool_sizes):
    sizes, PoolStarted = pool_sizes
    p = presets.preset("corrected", alpha=0.1)
    with pytest.raises(PoolStarted):
        R.walk_seeds(p, [1, 2, 3, 4, 5], seconds=4.0)
    monkeypatch.setenv("MEDAEXTRA_JOBS", "3")
    with pytest.raises(PoolStarted):
        R.walk_seeds(p, [1, 2, 3, 4, 5], seconds=4.0)
    assert sizes == [4, 3]
    monkeypatch.setenv("MEDAEXTRA_JOBS", "0")
    with pytest.raises(ValueError, match="MEDAEXTRA_JOBS='0' is invalid"):
        R.walk_seeds(p, [1, 2], seconds=4.0)
    with pytest.raises(ValueError, match=r"walk_seeds\.jobs = 0 is invalid"):
        R.walk_seeds(p, [1, 2], seconds=4.0, jobs=0)
