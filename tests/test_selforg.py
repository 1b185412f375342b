import json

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
    return S.SelforgParams(seconds=6.0)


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
    with pytest.raises(ValueError, match=r"SelforgParams\.preset"):
        S.SelforgParams(preset="cpg")
    with pytest.raises(ValueError, match=r"SelforgParams\.seconds"):
        S.SelforgParams(seconds=4.0)
    with pytest.raises(ValueError, match="run_seeds.seeds"):
        S.run_seeds(S.SelforgParams(), [])


def test_sim_overrides_reach_the_simulator_and_bad_ones_are_named():
    p = S.SelforgParams(sim_overrides=(("foot_friction", 1.0), ("foot_stiffness_n_m", 2e4),
                                       ("foot_damping_n_s_m", 600.0)))
    sp = p.sim_params()
    assert sp.foot_friction == 1.0 and sp.foot_stiffness_n_m == 2e4 and sp.actuation.mode == "spring"
    assert S.SelforgParams().sim_params().foot_stiffness_n_m == 0.0
    with pytest.raises(ValueError, match=r"SelforgParams\.sim_overrides.*'grip'"):
        S.SelforgParams(sim_overrides=(("grip", 1.0),))
    with pytest.raises(ValueError, match=r"SelforgParams\.sim_overrides.*SimParams\.foot_friction"):
        S.SelforgParams(sim_overrides=(("foot_friction", -1.0),))
    with pytest.raises(ValueError, match=r"SelforgParams\.sim_overrides"):
        S.SelforgParams(sim_overrides=[("foot_friction", 1.0)])


@pytest.mark.slow
def test_terrain_and_masses_reach_the_simulator():
    from medaextra.sim.terrain import Plane, Rough, Slope

    assert isinstance(S.SelforgParams().sim_params().terrain, Plane)
    assert S.SelforgParams(terrain="slope").sim_params().terrain == Slope()
    assert S.SelforgParams(terrain="rough", masses="insect").sim_params().terrain == Rough()
    assert S.SelforgParams(masses="insect").sim_params().masses == "insect"
    with pytest.raises(ValueError, match=r"SelforgParams\.terrain"):
        S.SelforgParams(terrain="ice")
    with pytest.raises(ValueError, match=r"SelforgParams\.masses"):
        S.SelforgParams(masses="lead")
    rough = S.run_seed(S.SelforgParams(seconds=6.0, terrain="rough"), 1)
    level = S.run_seed(S.SelforgParams(seconds=6.0), 1)
    assert len(rough.clean_share) == 6 and rough.distance_m != level.distance_m  # the same seed on other ground


def test_unclassified_is_not_a_majority_class():
    seeds = [_fake(i, True, "unclassified") for i in range(1, 10)] + [_fake(10, True, "tripod")]
    agg = aggregate(seeds)
    assert agg["fraction_locked"] == 1.0 and agg["majority_class"] == "tripod" and agg["majority_fraction"] == 0.1
    assert aggregate([_fake(1, True, "unclassified")])["majority_class"] is None


def test_perturbation_validation():
    with pytest.raises(ValueError, match="Perturbation.leg"):
        S.SelforgParams(perturbation=(("knock", "XX", 10.0),))
    with pytest.raises(ValueError, match="Perturbation.kind"):
        S.SelforgParams(perturbation=(("kick", "LF", 10.0),))
    with pytest.raises(ValueError, match="before the end"):
        S.SelforgParams(seconds=20.0, perturbation=(("knock", "LF", 25.0),))
    with pytest.raises(ValueError, match="triples"):
        S.SelforgParams(perturbation=("knock",))


def test_a_disabled_leg_stays_off_the_floor():
    from medaextra.experiments.walk import Perturbation, walk

    p = S.SelforgParams(seconds=8.0)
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
        S.run_seeds(S.SelforgParams(seconds=6.0), [1], scheduler=not_a_scheduler[peer], timeout_s=2.0)
    assert time.monotonic() - start < 2.0 + 6.0  # the timeout plus the hard deadline's margin, not minutes
