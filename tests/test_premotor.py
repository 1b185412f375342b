import numpy as np
import pytest

from medaextra.body.trajectories import metric_trajectories, thesis_trajectories
from medaextra.control import networks as N
from medaextra.control import premotor as PM
from medaextra.data.footloops import analyse_recording


@pytest.fixture(scope="module")
def recording():
    return analyse_recording()


@pytest.fixture(scope="module")
def thesis_training(recording):
    return N.preset_training("thesis", recording)


def test_thesis_preset_uses_window_8_and_both_methods_fit(thesis_training):
    tr = thesis_training
    assert tr.window == 8 and tr.delta.metadata["centers"] == "thesis"
    assert np.all(tr.rmse_closed <= tr.rmse_delta + 1e-12)
    assert tr.rmse_delta[:, :3].max() < 0.01  # joints within 0.01 rad RMS
    out = tr.delta.predict(tr.inputs[:, 5])  # the sixth training sample of every leg
    np.testing.assert_allclose(out, tr.targets[5], atol=0.05)


@pytest.mark.slow
def test_best_window_is_the_computed_minimum(recording):
    traj, _ = thesis_trajectories(recording.thesis_loops)
    scan = PM.window_sweep(PM.training_targets(traj))
    tr = PM.train(traj, window="best")
    assert tr.window == int(np.argmin(scan.score()))
    np.testing.assert_allclose(tr.window_scores, scan.score())
    assert scan.score().shape == (60,) and scan.score("joints").shape == (60,)


def test_corrected_preset_centres_span_one_period(recording):
    tr = N.preset_training("corrected", recording)
    assert tr.window is None and tr.delta.metadata["centers"] == "uniform"
    assert np.all(tr.rmse_closed <= tr.rmse_delta + 1e-12)
    with pytest.raises(ValueError, match="windows belong to the thesis centres"):
        PM.train(metric_trajectories(recording.loops), centers="uniform", window=3)


def test_predict_is_vectorized_over_ticks(thesis_training):
    net = thesis_training.closed
    o = np.tile(thesis_training.inputs[:, :3].transpose(1, 0, 2), (2, 1, 1, 1))  # (2, 3, 6, 2)
    out = net.predict(o)
    assert out.shape == (2, 3, 6, 4)
    np.testing.assert_allclose(out[1, 2], net.predict(thesis_training.inputs[:, 2]))


def test_save_load_round_trip(tmp_path, thesis_training):
    net = thesis_training.delta
    path = PM.save(net, tmp_path / "n.npz")
    back = PM.load(path)
    np.testing.assert_array_equal(back.weights, net.weights)
    np.testing.assert_array_equal(back.centers, net.centers)
    assert back.params == net.params and back.metadata == net.metadata
    assert [p.name for p in tmp_path.iterdir()] == ["n.npz"]  # no temporary left behind
    again = PM.save(net, tmp_path / "m.npz")
    assert again.read_bytes() == path.read_bytes()  # byte-reproducible


def test_bad_files_are_named(tmp_path, thesis_training):
    with pytest.raises(FileNotFoundError, match="no such file"):
        PM.load(tmp_path / "absent.npz")
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="junk.npz: not a readable premotor network file"):
        PM.load(junk)
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ValueError, match="other.npz: not a premotor network file .missing centers"):
        PM.load(tmp_path / "other.npz")
    with pytest.raises(ValueError, match="ending in .npz"):
        PM.save(thesis_training.delta, tmp_path / "n.bin")
    with pytest.raises(ValueError, match=r"PremotorNetwork\.weights"):
        PM.PremotorNetwork(np.zeros((6, 40, 2)), np.zeros((6, 39, 4)))


def test_a_file_from_before_the_online_kernel_choice_loads(tmp_path, thesis_training):
    """Files written with the old ``kernel`` parameter: the trained kernel loads, the other is refused."""
    import json
    import zipfile

    path = PM.save(thesis_training.delta, tmp_path / "n.npz")
    for kernel, ok in (("2sigma2", True), ("sigma", False)):
        old = tmp_path / f"{kernel}.npz"
        with zipfile.ZipFile(path) as src, zipfile.ZipFile(old, "w") as dst:
            for item in src.infolist():
                data = src.read(item)
                if item.filename == "params.npy":
                    params = {**json.loads(np.load(__import__("io").BytesIO(data)).tobytes().decode()), "kernel": kernel}
                    buf = __import__("io").BytesIO()
                    np.save(buf, np.frombuffer(json.dumps(params).encode(), dtype=np.uint8))
                    data = buf.getvalue()
                dst.writestr(item, data)
        if ok:
            assert PM.load(old).params == thesis_training.delta.params
        else:
            with pytest.raises(ValueError, match=r"sigma\.npz: trained with the kernel exp\(-d\^2 / sigma\)"):
                PM.load(old)


def test_online_denominators_and_the_networks_duty():
    assert N.online_denominators("trained") is None
    np.testing.assert_array_equal(N.online_denominators("sigma"), N.THESIS_ONLINE_SIGMA)
    with pytest.raises(ValueError, match="online_denominators.kernel"):
        N.online_denominators("wide")
    duty = N.shipped_network("corrected").duty_factor
    assert duty.shape == (6,) and np.all((duty > 0.3) & (duty < 0.9))


def test_params_and_metadata_are_checked_when_the_network_is_made():
    import dataclasses

    from medaextra.control.networks import network_for
    from medaextra.control.presets import preset

    net = network_for(preset("selforg"))
    for field, value, allowed in (("params", {"sigma": 0.2}, "an RBFParams"),
                                  ("metadata", ["not", "a", "dict"], "a dict"),
                                  ("metadata", {"mi": object()}, "JSON-serialisable"),
                                  ("metadata", {"mi": float("nan")}, "JSON-serialisable"),
                                  ("metadata", {1: "x"}, "string keys")):
        with pytest.raises(ValueError, match=f"PremotorNetwork.{field} = .*{allowed}"):
            dataclasses.replace(net, **{field: value})



def test_duty_is_computed_once_read_only_and_in_stance_is_the_phase_below_it():
    net = N.shipped_network("corrected")
    duty = net.duty_factor
    assert net.duty_factor is duty  # a walk asks every tick: one computation
    labels = net.predict(np.swapaxes(net.centers, 0, 1))[..., 3]
    np.testing.assert_array_equal(duty, (labels > 0.5).mean(axis=0))
    with pytest.raises(ValueError, match="read-only"):
        duty[0] = 0.0
    rng = np.random.default_rng(3)
    o = rng.uniform(-1, 1, (50, 6, 2))
    stance = net.in_stance(o)
    assert stance.shape == (50, 6) and stance.dtype == bool
    np.testing.assert_array_equal(stance, net.phase(o) < duty)
    # at the centres themselves the stance is where the contact label says so, up to the interpolation
    at_centres = net.in_stance(np.swapaxes(net.centers, 0, 1))
    assert np.mean(at_centres == (labels > 0.5)) > 0.9
