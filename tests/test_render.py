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
