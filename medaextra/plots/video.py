"""Videos of the robot walking: side-tracking pictures (:class:`medaextra.sim.render.Frames`) beside a
live gait diagram of the measured foot contacts, encoded with imageio-ffmpeg (its wheel ships the
encoder), deterministically (one encoder thread).
"""

from __future__ import annotations

import base64
from functools import lru_cache
from pathlib import Path

import numpy as np

from medaextra.experiments.walk import open_loop_walk, walk
from medaextra.legs import LEGS
from medaextra.paths import atomic_target
from medaextra.plots.style import LEG_COLOURS
from medaextra.sim.physics import SimParams
from medaextra.sim.render import Frames
from medaextra.validation import invalid

GAIT_WINDOW_S: float = 3.0  # design choice: the live gait diagram shows the last 3 s (several cycles)
PANEL_WIDTH: int = 256  # pixels of the gait diagram beside each picture
CODECS: dict[str, tuple[str, str, list[str]]] = {
    ".mp4": ("libx264", "mp4", ["-preset", "medium", "-crf", "28", "-movflags", "+faststart"]),
    ".webm": ("libvpx-vp9", "webm", ["-b:v", "0", "-crf", "40"]),
}
"""Encoder, container and options by file suffix."""


@lru_cache(maxsize=512)
def _text(text: str, width: int, height: int, size: float = 9.0) -> np.ndarray:
    """``text`` rendered black on white, shape (height, width, 3) uint8 (matplotlib Agg, cached)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width / 100, height / 100), dpi=100)
    fig.text(0.02, 0.5, text, fontsize=size, va="center", ha="left")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def _rgb(colour: str) -> np.ndarray:
    from matplotlib.colors import to_rgb

    return (np.array(to_rgb(colour)) * 255).astype(np.uint8)


def gait_panel(t: np.ndarray, contact: np.ndarray, now: float, height: int, width: int = PANEL_WIDTH,
               window_s: float = GAIT_WINDOW_S, title: str = "") -> np.ndarray:
    """A gait diagram of ``contact`` (m, 6) at times ``t`` (m,) over the ``window_s`` before ``now``:
    one row per leg (LEGS order, top to bottom), a bar in the leg's colour where the foot is down, time
    running left to right up to ``now`` at the right edge. Shape (height, width, 3) uint8."""
    label_w, head = 28, 22
    panel = np.full((height, width, 3), 255, np.uint8)
    panel[:head] = _text(f"{title}  t = {now:5.1f} s" if title else f"t = {now:5.1f} s", width, head)
    rows = (height - head - 4) // 6
    span = width - label_w - 4
    times = now - window_s + (np.arange(span) + 0.5) / span * window_s
    idx = np.clip(np.searchsorted(t, times), 0, len(t) - 1)
    valid = (times >= t[0]) & (times <= now)
    down = np.asarray(contact, float)[idx] > 0.5  # (span, 6)
    for i, leg in enumerate(LEGS):
        y0 = head + i * rows
        panel[y0:y0 + rows, :label_w] = _text(leg, label_w, rows, size=7.5)
        on = down[:, i] & valid
        band = panel[y0 + 2:y0 + rows - 2, label_w:label_w + span]
        band[:, on] = _rgb(LEG_COLOURS[leg])
        band[:, ~on & valid] = 235
    return panel


def compose(frames: list[np.ndarray], times: list[float], t: np.ndarray, contact: np.ndarray,
            title: str = "") -> list[np.ndarray]:
    """Each picture with the live gait diagram of the measured contacts beside it."""
    out = []
    for frame, now in zip(frames, times):
        panel = gait_panel(t, contact, now, frame.shape[0], title=title)
        out.append(np.concatenate([frame, panel], axis=1))
    return out


def encode(frames: list[np.ndarray], path: Path | str, fps: float, overwrite: bool = True) -> Path:
    """Write ``frames`` (each (height, width, 3) uint8, all alike) as a video at ``fps`` frames per
    second: H.264 in ``.mp4`` or VP9 in ``.webm``, by the suffix. Atomic: on any error the target is
    untouched."""
    import imageio_ffmpeg

    path = Path(path)
    if path.suffix.lower() not in CODECS:
        raise invalid("encode", "path", str(path), f"a file ending in {' or '.join(CODECS)}")
    if not frames:
        raise invalid("encode", "frames", 0, "at least one picture")
    h, w = frames[0].shape[:2]
    if any(f.shape != frames[0].shape or f.dtype != np.uint8 for f in frames):
        raise invalid("encode", "frames", "mixed", f"pictures of one shape ({h}, {w}, 3), uint8")
    codec, container, options = CODECS[path.suffix.lower()]
    with atomic_target(path, overwrite) as tmp:
        writer = imageio_ffmpeg.write_frames(str(tmp), (w, h), fps=fps, codec=codec, pix_fmt_out="yuv420p",
                                             macro_block_size=1, ffmpeg_log_level="error",
                                             output_params=["-f", container, "-threads", "1", *options])
        writer.send(None)
        try:
            for f in frames:
                writer.send(np.ascontiguousarray(f))
        finally:
            writer.close()
    return path


def video_html(path: Path | str, width: int | None = None) -> str:
    """An HTML ``<video>`` element with the file embedded (base64), looping, muted, with controls."""
    path = Path(path)
    kind = "mp4" if path.suffix.lower() == ".mp4" else "webm"
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    size = f' width="{width}"' if width else ""
    return (f'<video controls loop muted autoplay playsinline{size}>'
            f'<source src="data:video/{kind};base64,{data}" type="video/{kind}"></video>')


def record(params, path: Path | str, seconds: float, seed: int = 0, sim=None, windows=((0.0, float("inf")),),
           fps: float = 20.0, width: int = 384, height: int = 224, title: str = "", overwrite: bool = True,
           progress: bool = False, **walk_kwargs):
    """Walk (:func:`medaextra.experiments.walk.walk`) and write the video of the ``windows``: the
    side-tracking pictures beside the live gait diagram of the controller's measured contacts. Returns
    the trace and the path."""
    sp = sim or SimParams()
    hook = Frames(sp.control_dt_s, fps=fps, windows=windows, width=width, height=height)
    trace = walk(params, seconds=seconds, seed=seed, sim=sp, hooks=(hook,), progress=progress, **walk_kwargs)
    frames = compose(hook.frames, hook.times, trace.t, trace["contact"], title=title)
    return trace, encode(frames, path, fps, overwrite=overwrite)


def record_open_loop(traj, period_s: float, path: Path | str, seconds: float, sim=None, fps: float = 20.0,
                     width: int = 384, height: int = 224, title: str = "", overwrite: bool = True, **kwargs):
    """The same for an imposed open-loop gait (:func:`medaextra.experiments.walk.open_loop_walk`), its
    gait diagram from the raw foot contacts."""
    sp = sim or SimParams()
    hook = Frames(sp.control_dt_s, fps=fps, width=width, height=height)
    trace = open_loop_walk(traj, period_s, seconds, params=sp, hooks=(hook,), **kwargs)
    frames = compose(hook.frames, hook.times, trace.t, trace.contact, title=title)
    return trace, encode(frames, path, fps, overwrite=overwrite)
