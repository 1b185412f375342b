"""Pictures: named views, an RGB image of the scene, refused view names."""

import pytest

from medaextra.sim import render
from medaextra.sim.physics import SimParams
from medaextra.sim.world import Simulator


def test_snapshot_and_views():
    with Simulator(SimParams(mode="held")) as sim:
        img = render.snapshot(sim, width=32, height=24, **render.VIEWS["top"])
    assert img.shape == (24, 32, 3) and img.dtype.name == "uint8" and img.std() > 0
    with pytest.raises(ValueError, match="robot_pictures.views"):
        render.robot_pictures(views=("underneath",))
    with pytest.raises(ValueError, match="Snapshots.view"):
        render.Snapshots((1.0,), 0.01, view="underneath")


def test_frames_hook_takes_pictures_at_its_rate_inside_its_windows():
    from medaextra.sim.rollout import Hold, run

    with Simulator(SimParams(mode="free")) as sim:
        hook = render.Frames(sim.params.control_dt_s, fps=20.0, windows=((0.1, 0.3),), width=64, height=48)
        run(sim, Hold(), 50, hooks=(hook,), record=())
    assert hook.every == 5 and len(hook.frames) == len(hook.times) == 5  # 0.10, 0.15, ..., 0.30 s
    assert all(0.1 - 1e-9 <= t <= 0.3 + 1e-9 for t in hook.times)
    assert hook.frames[0].shape == (48, 64, 3) and hook.frames[0].dtype.name == "uint8"
    assert hook.frames[0].std() > 0  # a picture, not a blank
    with pytest.raises(ValueError, match="Frames.fps"):
        render.Frames(0.01, fps=200.0)
    with pytest.raises(ValueError, match="Frames.width"):
        render.Frames(0.01, width=8)


def test_frames_need_a_rate_that_divides_the_control_rate():
    assert render.frame_rates(0.01) == (1.0, 2.0, 4.0, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0)
    assert render.Frames(0.01, fps=12.5).every == 8
    for fps in (30.0, 60.0, 3.0, 0.7):
        with pytest.raises(ValueError, match="Frames.fps.*divisor of the 100 Hz"):
            render.Frames(0.01, fps=fps)
    pictures = []
    hook = render.Frames(0.01, fps=50.0, width=32, height=32, sink=lambda p, t: pictures.append(t))
    assert hook.sink is not None and hook.frames == []
