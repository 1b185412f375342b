"""Videos: the live gait diagram, the composed pictures, the encoded file (decoded back), the walk video."""

import numpy as np
import pytest

from medaextra.paths import OutputError
from medaextra.plots import video as V
from medaextra.plots.style import LEG_COLOURS


def _contact():
    t = np.arange(0, 4.0, 0.01)
    contact = np.zeros((len(t), 6))
    contact[:, 0] = (t % 1.0) < 0.5  # RF down in the first half of every second
    return t, contact


def test_gait_panel_paints_stance_in_the_leg_colour_up_to_now():
    t, contact = _contact()
    panel = V.gait_panel(t, contact, now=3.0, height=160, width=256, window_s=2.0)
    assert panel.shape == (160, 256, 3)
    rows = (160 - 22 - 4) // 6
    y = 22 + rows // 2  # middle of the RF row
    rf = V._rgb(LEG_COLOURS["RF"])
    x_down, x_up = 28 + int(0.25 / 2.0 * (256 - 32)), 28 + int(0.75 / 2.0 * (256 - 32))  # 1.25 s (down), 1.75 s (up)
    assert np.array_equal(panel[y, x_down], rf) and not np.array_equal(panel[y, x_up], rf)
    lm_row = 22 + 4 * rows + rows // 2
    assert not np.any(np.all(panel[lm_row, 28:] == V._rgb(LEG_COLOURS["LM"]), axis=1))  # LM never down
    early = V.gait_panel(t, contact, now=0.5, height=160, width=256, window_s=2.0)
    assert np.all(early[y, 30:100] == 255)  # before the record starts: nothing painted


def test_encode_writes_a_decodable_deterministic_video_atomically(tmp_path):
    import imageio_ffmpeg

    frames = [np.full((48, 64, 3), 10 * k, np.uint8) for k in range(12)]
    a, b = tmp_path / "a.mp4", tmp_path / "b.mp4"
    V.encode(frames, a, fps=10)
    V.encode(frames, b, fps=10)
    assert a.read_bytes() == b.read_bytes()  # deterministic
    reader = imageio_ffmpeg.read_frames(str(a))
    meta = next(reader)
    assert tuple(meta["size"]) == (64, 48) and sum(1 for _ in reader) == 12
    webm = V.encode(frames, tmp_path / "c.webm", fps=10)
    assert webm.stat().st_size > 0
    with pytest.raises(ValueError, match="encode.path"):
        V.encode(frames, tmp_path / "c.gif", fps=10)
    with pytest.raises(ValueError, match="encode.frames"):
        V.encode(frames[:1] + [np.zeros((8, 8, 3), np.uint8)], tmp_path / "d.mp4", fps=10)
    assert not (tmp_path / "d.mp4").exists()
    with pytest.raises(OutputError, match="already exists"):
        V.encode(frames, a, fps=10, overwrite=False)  # an existing file is kept
    assert a.read_bytes() == b.read_bytes()
    from medaextra.notebook import video_html

    html = video_html(a)
    assert html.startswith("<video") and "data:video/mp4;base64," in html


def test_record_a_short_walk(tmp_path):
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import sim_for

    trace, path = V.record(preset("emergent"), tmp_path / "w.mp4", seconds=1.5, seed=1, sim=sim_for("emergent"),
                           windows=((1.0, 1.5),), fps=10, width=96, height=64, title="test")
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    assert tuple(meta["size"]) == (96 + V.PANEL_WIDTH, 64) and sum(1 for _ in reader) == 6  # 1.0 .. 1.5 s at 10 fps
    assert trace.t[-1] == pytest.approx(1.5, abs=0.011)


def test_a_streamed_video_has_the_bytes_of_the_one_composed_at_the_end(tmp_path):
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import sim_for, walk
    from medaextra.sim.render import Frames

    sp = sim_for("emergent")
    hook = Frames(sp.control_dt_s, fps=25, windows=((0.5, 1.2),), width=64, height=48)
    trace = walk(preset("emergent"), seconds=1.2, seed=2, sim=sp, hooks=(hook,))
    held = V.encode(V.compose(hook.frames, hook.times, trace.t, trace["contact"], title="x"), tmp_path / "a.mp4", 25)
    _, streamed = V.record(preset("emergent"), tmp_path / "b.mp4", seconds=1.2, seed=2, sim=sp,
                           windows=((0.5, 1.2),), fps=25, width=64, height=48, title="x")
    assert held.read_bytes() == streamed.read_bytes()
    with pytest.raises(ValueError, match="encode.frames"):  # nothing to show: no file
        V.record(preset("emergent"), tmp_path / "c.mp4", seconds=0.2, seed=2, sim=sp, windows=((5.0, 6.0),))
    assert not (tmp_path / "c.mp4").exists()
