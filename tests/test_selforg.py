import json
import re
from dataclasses import replace

import pytest

from medaextra.experiments import selforg as S
from medaextra.experiments.results import SeedResult, SelforgResult


def _fake(seed, locked, cls, conv=5, speed=0.3):
    return {"seed": seed, "locked": locked, "gait_class": cls, "convergence_cycles": conv if locked else None,
            "speed_bl_s": speed, "fell": False}


def aggregate(records):
    return SelforgResult(params=None, seeds=[SeedResult.from_json(d) for d in records]).aggregate


def test_aggregate_counts_the_majority_among_locked_seeds():
    seeds = [_fake(i, True, "tetrapod", conv=i) for i in range(1, 8)] + [_fake(8, True, "tripod"),
                                                                         _fake(9, False, "unclassified"),
                                                                         _fake(10, False, "tetrapod")]
    agg = aggregate(seeds)
    assert agg["fraction_locked"] == 0.8 and agg["majority_class"] == "tetrapod"
    assert agg["majority_fraction"] == 0.7 and agg["median_convergence_cycles"] == 4.5


@pytest.fixture(scope="module")
def short():
    return S.Cell(seconds=6.0)


@pytest.mark.slow
def test_results_do_not_depend_on_the_number_of_workers(short):
    a = S.run_seeds(short, [2, 1], jobs=1)
    b = S.run_seeds(short, [1, 2], jobs=2)
    assert [s.seed for s in a.seeds] == [1, 2]
    assert json.dumps([s.to_json() for s in a.seeds]) == json.dumps([s.to_json() for s in b.seeds])


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_results(short):
    pytest.importorskip("distributed")
    a = S.run_seeds(short, [1], jobs=1)
    c = S.run_seeds(short, [1], jobs=1, scheduler="local")
    assert a.seeds == c.seeds


def test_cache_returns_the_stored_result(short, tmp_path):
    a = S.run_seeds(short, [3], cache_dir=tmp_path)
    assert any(tmp_path.iterdir())
    b = S.run_seeds(short, [3], cache_dir=tmp_path)
    assert a.seeds == b.seeds


def test_params_validation():
    with pytest.raises(ValueError, match=r"Cell\.preset"):
        S.Cell(preset="cpg")
    with pytest.raises(ValueError, match=r"Cell\.seconds"):
        S.Cell(seconds=4.0)
    with pytest.raises(ValueError, match="run_seeds.seeds"):
        S.run_seeds(S.Cell(), [])


def test_sim_overrides_reach_the_simulator_and_bad_ones_are_named():
    p = S.Cell(sim_overrides=(("foot_friction", 1.0), ("foot_stiffness_n_m", 2e4),
                                       ("foot_damping_n_s_m", 600.0)))
    sp = p.sim_params()
    assert sp.foot_friction == 1.0 and sp.foot_stiffness_n_m == 2e4 and sp.actuation.mode == "spring"
    assert S.Cell().sim_params().foot_stiffness_n_m == 0.0
    with pytest.raises(ValueError, match=r"Cell\.sim_overrides.*'grip'"):
        S.Cell(sim_overrides=(("grip", 1.0),))
    with pytest.raises(ValueError, match=r"Cell\.sim_overrides.*SimParams\.foot_friction"):
        S.Cell(sim_overrides=(("foot_friction", -1.0),))
    with pytest.raises(ValueError, match=r"Cell\.sim_overrides"):
        S.Cell(sim_overrides=[("foot_friction", 1.0)])


@pytest.mark.slow
def test_terrain_and_masses_reach_the_simulator():
    from medaextra.sim.terrain import Plane, Rough, Slope

    assert isinstance(S.Cell().sim_params().terrain, Plane)
    assert S.Cell(terrain="slope").sim_params().terrain == Slope()
    assert S.Cell(terrain="rough", masses="insect").sim_params().terrain == Rough()
    assert S.Cell(masses="insect").sim_params().masses == "insect"
    with pytest.raises(ValueError, match=r"Cell\.terrain"):
        S.Cell(terrain="ice")
    with pytest.raises(ValueError, match=r"Cell\.masses"):
        S.Cell(masses="lead")
    rough = S.run_seed(S.Cell(seconds=6.0, terrain="rough"), 1)
    level = S.run_seed(S.Cell(seconds=6.0), 1)
    assert len(rough.clean_share) == 6 and rough.distance_m != level.distance_m  # the same seed on other ground


def test_unclassified_is_not_a_majority_class():
    seeds = [_fake(i, True, "unclassified") for i in range(1, 10)] + [_fake(10, True, "tripod")]
    agg = aggregate(seeds)
    assert agg["fraction_locked"] == 1.0 and agg["majority_class"] == "tripod" and agg["majority_fraction"] == 0.1
    assert aggregate([_fake(1, True, "unclassified")])["majority_class"] is None


def test_perturbation_validation():
    with pytest.raises(ValueError, match="Perturbation.leg"):
        S.Cell(perturbation=(("knock", "XX", 10.0),))
    with pytest.raises(ValueError, match="Perturbation.kind"):
        S.Cell(perturbation=(("kick", "LF", 10.0),))
    with pytest.raises(ValueError, match="before the end"):
        S.Cell(seconds=20.0, perturbation=(("knock", "LF", 25.0),))
    with pytest.raises(ValueError, match="triples"):
        S.Cell(perturbation=("knock",))


def test_a_disabled_leg_stays_off_the_floor():
    from medaextra.experiments.walk import Perturbation, walk

    p = S.Cell(seconds=8.0)
    cp = p.controller_params()
    rec = walk(cp, seconds=8.0, seed=1, sim=p.sim_params(),
               perturbations=(Perturbation("disable", "RM", 5.0),))
    late = rec.t > 5.5
    assert rec.foot_force[late, 1].max() == 0.0  # RM never touches again
    assert rec.foot_force[late][:, [0, 2, 3, 4, 5]].sum(axis=1).mean() > 0.8 * rec.weight_n  # the others carry it


@pytest.fixture
def not_a_scheduler():
    """Two loopback peers that are not Dask schedulers: a listener that never answers, an HTTP server."""
    import http.server
    import socket
    import threading

    silent = socket.socket()
    silent.bind(("127.0.0.1", 0))
    silent.listen(8)
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    garbage = socket.socket()  # answers with a frame header that claims exabytes
    garbage.bind(("127.0.0.1", 0))
    garbage.listen(8)

    def blurt():
        while True:
            try:
                conn, _ = garbage.accept()
                conn.sendall(b"\xff" * 64)
            except OSError:
                return

    threading.Thread(target=blurt, daemon=True).start()
    yield {"garbage": f"tcp://127.0.0.1:{garbage.getsockname()[1]}", "silent": f"tcp://127.0.0.1:{silent.getsockname()[1]}", "http": f"tcp://127.0.0.1:{httpd.server_address[1]}",
           "http-scheme": f"http://127.0.0.1:{httpd.server_address[1]}"}
    httpd.shutdown()
    silent.close()
    garbage.close()


@pytest.mark.parametrize("peer", ["silent", "http", "http-scheme", "garbage"])
def test_a_peer_that_is_not_a_scheduler_is_a_clear_error_within_the_timeout(not_a_scheduler, peer, monkeypatch):
    import time

    pytest.importorskip("distributed")
    monkeypatch.setattr(S, "run_seed", lambda *a: pytest.fail("no seed may run"))
    start = time.monotonic()
    with pytest.raises(ValueError, match=r"run_seeds\.scheduler = .* is invalid: must be the address of a running "
                                         r"Dask scheduler"):
        S.run_seeds(S.Cell(seconds=6.0), [1], scheduler=not_a_scheduler[peer], timeout_s=2.0)
    assert time.monotonic() - start < 2.0 + 6.0  # the timeout plus the hard deadline's margin, not minutes


@pytest.fixture(scope="module")
def shortest():
    """The shortest cell there is (Cell.seconds must exceed 5 s), on seeds 1 and 2 in this
    process: what every other way of running it must reproduce."""
    p = S.Cell(seconds=5.5)
    with pytest.MonkeyPatch.context() as mp:
        mp.delenv("MEDAEXTRA_DASK", raising=False)
        return p, S.run_seeds(p, [1, 2], jobs=1)


def _as_json(result) -> str:
    return json.dumps([result.to_json(), [s.to_json() for s in result.seeds]])


def _computed(cluster) -> int:
    """Tasks of run_seeds' per-seed function (``_fingerprinted``) that the cluster's scheduler saw finish."""
    return sum(prefix.state_counts["memory"] for name, prefix in cluster.scheduler.task_prefixes.items()
               if "fingerprinted" in name)


@pytest.mark.slow
def test_a_dask_cluster_of_two_workers_gives_the_results_of_one_and_of_two_processes(shortest, dask_cluster,
                                                                                      monkeypatch):
    p, one = shortest
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    two = S.run_seeds(p, [2, 1], jobs=2)
    on_dask = S.run_seeds(p, [1, 2], scheduler=dask_cluster.scheduler_address)
    assert one.seeds[0].to_json() != one.seeds[1].to_json()  # two seeds, two walks
    assert _as_json(one) == _as_json(two) == _as_json(on_dask)
    assert _computed(dask_cluster) >= 2  # the seeds ran there


@pytest.mark.slow
def test_medaextra_dask_sends_the_seeds_to_that_scheduler(shortest, dask_cluster, monkeypatch, tmp_path):
    from medaextra.experiments import cluster

    p, one = shortest
    monkeypatch.setenv("MEDAEXTRA_DASK", dask_cluster.scheduler_address)
    monkeypatch.setattr(cluster, "run_parallel", lambda *a, **k: pytest.fail("the seeds ran on worker processes"))
    before = _computed(dask_cluster)
    on_dask = S.run_seeds(p, [1, 2], cache_dir=tmp_path)  # no scheduler named: the variable's
    assert _as_json(on_dask) == _as_json(one)
    assert _computed(dask_cluster) == before + 2
    assert S.run_seeds(p, [1, 2], cache_dir=tmp_path).seeds == one.seeds  # cached: the workers run this code


def test_jobs_default_to_medaextra_jobs_else_the_cores(monkeypatch, pool_sizes):
    sizes, PoolStarted = pool_sizes
    p = S.Cell(seconds=6.0)
    with pytest.raises(PoolStarted):
        S.run_seeds(p, [1, 2, 3, 4, 5])
    monkeypatch.setenv("MEDAEXTRA_JOBS", "3")
    with pytest.raises(PoolStarted):
        S.run_seeds(p, [1, 2, 3, 4, 5])
    with pytest.raises(PoolStarted):
        S.run_seeds(p, [1, 2, 3, 4, 5], jobs=2)  # an explicit number wins
    assert sizes == [4, 3, 2]


@pytest.mark.parametrize("jobs", [0, -1, 2.5, True, "2"])
def test_bad_jobs_are_named(jobs, monkeypatch):
    monkeypatch.setattr(S, "run_seed", lambda *a: pytest.fail("no seed may run"))
    with pytest.raises(ValueError, match=r"run_seeds\.jobs = .* is invalid"):
        S.run_seeds(S.Cell(seconds=6.0), [1, 2], jobs=jobs)


@pytest.mark.parametrize("raw", ["abc", "0", "-1", "2.5", "2000"])
def test_a_bad_medaextra_jobs_is_named(raw, monkeypatch):
    monkeypatch.setattr(S, "run_seed", lambda *a: pytest.fail("no seed may run"))
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    monkeypatch.setenv("MEDAEXTRA_JOBS", raw)
    with pytest.raises(ValueError, match=f"MEDAEXTRA_JOBS='{re.escape(raw)}' is invalid"):
        S.run_seeds(S.Cell(seconds=6.0), [1, 2])


def test_a_bad_or_unreachable_medaextra_dask_is_named(monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(S, "run_seed", lambda *a: pytest.fail("no seed may run"))
    monkeypatch.setenv("MEDAEXTRA_DASK", "http://host:8786")
    with pytest.raises(ValueError, match=r"MEDAEXTRA_DASK='http://host:8786' is invalid"):
        S.run_seeds(S.Cell(seconds=6.0), [1])
    monkeypatch.setenv("MEDAEXTRA_DASK", "tcp://127.0.0.1:1")  # nothing listens there
    with pytest.raises(ValueError, match=r"run_seeds\.scheduler = 'tcp://127\.0\.0\.1:1' is invalid: .* "
                                         r"\(the scheduler that MEDAEXTRA_DASK names; unset it"):
        S.run_seeds(S.Cell(seconds=6.0), [1], timeout_s=1.0)


def test_a_cells_alpha_left_out_is_its_presets_own_and_one_key():
    from medaextra.control.controller import ADAPTIVE
    from medaextra.control.presets import EMERGENT_ALPHA, SELFORG_ALPHA

    assert S.Cell().controller_params().alpha == SELFORG_ALPHA
    assert S.Cell(preset="emergent").controller_params().alpha == EMERGENT_ALPHA
    assert S.Cell(alpha=ADAPTIVE).controller_params().adaptive
    assert S.Cell(preset="corrected").resolved_alpha == ADAPTIVE
    # left out or named, the preset's own alpha is one experiment with one cache key
    assert S.canonical_params(S.Cell()) == S.canonical_params(S.Cell(alpha=SELFORG_ALPHA))
    assert S.canonical_params(S.Cell()) != S.canonical_params(S.Cell(alpha=ADAPTIVE))
    # the key is what a seed depends on: a preset and its base preset with the same changes are one key;
    # a change of either half, the length, a perturbation or the footfall reading is another
    from medaextra.experiments.coordination import mechanism_cell

    coordinated = S.Cell(preset="coordinated", seconds=15.0)
    assert S.canonical_params(coordinated) == S.canonical_params(mechanism_cell("Cruse's rules", seconds=15.0))
    others = [replace(coordinated, seconds=16.0), replace(coordinated, terrain="slope"),
              replace(coordinated, sim_overrides=(("foot_friction", 1.0),)), replace(coordinated, mi=0.05),
              replace(coordinated, perturbation=(("knock", "LF", 7.0),)),
              replace(coordinated, footfalls=replace(coordinated.footfalls, min_swing_s=0.08))]
    keys = [json.dumps(S.canonical_params(c), sort_keys=True) for c in [coordinated, *others]]
    assert len(set(keys)) == len(keys)
    with pytest.raises(ValueError, match=r"Cell\.alpha"):
        S.Cell(alpha="sometimes")


def test_dotted_sim_overrides_reach_into_the_actuation():
    p = S.Cell(sim_overrides=(("actuation.spring_nm_per_rad", 100.0), ("foot_friction", 0.8))).sim_params()
    assert p.actuation.spring_nm_per_rad == 100.0 and p.actuation.mode == "spring" and p.foot_friction == 0.8
    with pytest.raises(ValueError, match="actuation.stiffness"):
        S.Cell(sim_overrides=(("actuation.stiffness", 1.0),))
    with pytest.raises(ValueError, match=r"Cell\.sim_overrides"):
        S.Cell(sim_overrides=(("actuation", 1.0),))
