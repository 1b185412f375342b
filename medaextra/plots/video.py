"""Videos of the robot walking: side-tracking pictures (:class:`medaextra.sim.render.Frames`) beside a
live gait diagram of the measured foot contacts, encoded with imageio-ffmpeg (its wheel ships the
encoder), deterministically (one encoder thread).

:func:`record` streams: each picture is composed and handed to the encoder as it is taken, so a video
of any length needs the memory of one picture (and 14 bytes per tick of contact history).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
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


@contextmanager
def video_writer(path: Path | str, fps: float, overwrite: bool = True) -> Iterator[Callable[[np.ndarray], None]]:
    """A streaming encoder: yields ``send(picture)``; each (height, width, 3) uint8 picture (all alike)
    goes to ffmpeg at once, H.264 in ``.mp4`` or VP9 in ``.webm`` by the suffix, at ``fps`` frames per
    second. Atomic: the file appears when the block ends with at least one picture; on any error (or
    none sent) the target is untouched."""
    import imageio_ffmpeg

    path = Path(path)
    if path.suffix.lower() not in CODECS:
        raise invalid("encode", "path", str(path), f"a file ending in {' or '.join(CODECS)}")
    codec, container, options = CODECS[path.suffix.lower()]
    state: dict = {"writer": None, "shape": None}
    with atomic_target(path, overwrite) as tmp:
        def send(picture: np.ndarray) -> None:
            if state["writer"] is None:
                if picture.ndim != 3 or picture.shape[2] != 3 or picture.dtype != np.uint8:
                    raise invalid("encode", "frames", picture.shape, "pictures of shape (height, width, 3), uint8")
                h, w = picture.shape[:2]
                writer = imageio_ffmpeg.write_frames(str(tmp), (w, h), fps=fps, codec=codec, pix_fmt_out="yuv420p",
                                                     macro_block_size=1, ffmpeg_log_level="error",
                                                     output_params=["-f", container, "-threads", "1", *options])
                writer.send(None)
                state["writer"], state["shape"] = writer, picture.shape
            elif picture.shape != state["shape"] or picture.dtype != np.uint8:
                h, w = state["shape"][:2]
                raise invalid("encode", "frames", "mixed", f"pictures of one shape ({h}, {w}, 3), uint8")
            state["writer"].send(np.ascontiguousarray(picture))

        try:
            yield send
            if state["writer"] is None:
                raise invalid("encode", "frames", 0, "at least one picture")
        finally:
            if state["writer"] is not None:
                state["writer"].close()


def encode(frames: list[np.ndarray], path: Path | str, fps: float, overwrite: bool = True) -> Path:
    """Write ``frames`` (each (height, width, 3) uint8, all alike) as a video at ``fps`` frames per
    second (:func:`video_writer`). Atomic: on any error the target is untouched."""
    if not frames:
        raise invalid("encode", "frames", 0, "at least one picture")
    h, w = frames[0].shape[:2]
    if any(f.shape != frames[0].shape or f.dtype != np.uint8 for f in frames):
        raise invalid("encode", "frames", "mixed", f"pictures of one shape ({h}, {w}, 3), uint8")
    with video_writer(path, fps, overwrite) as send:
        for f in frames:
            send(f)
    return Path(path)


class GaitVideo:
    """A rollout hook streaming a video: the :class:`~medaextra.sim.render.Frames` pictures, each beside
    the live gait diagram of the contacts so far, sent to ``send`` as they are taken.

    ``contact_of(sim, policy, obs)`` gives one tick's contacts (6,) (the policy is the one seen in
    ``before``); the history kept is 14 bytes per tick.
    """

    def __init__(self, dt: float, send, contact_of, fps: float = 20.0, windows=((0.0, float("inf")),),
                 width: int = 384, height: int = 224, title: str = ""):
        self.frames = Frames(dt, fps=fps, windows=windows, width=width, height=height, sink=self._picture)
        self.send, self.contact_of, self.title = send, contact_of, title
        self.t = np.empty(1024)
        self.contact = np.empty((1024, 6), bool)
        self.n = 0
        self.policy = None

    def before(self, k, t, sim, policy) -> None:
        self.policy = policy

    def after(self, k, t, sim, obs) -> None:
        if self.n == len(self.t):
            self.t = np.concatenate([self.t, np.empty_like(self.t)])
            self.contact = np.concatenate([self.contact, np.empty_like(self.contact)])
        self.t[self.n] = t
        self.contact[self.n] = np.asarray(self.contact_of(sim, self.policy, obs), float) > 0.5
        self.n += 1
        self.frames.after(k, t, sim, obs)

    def _picture(self, picture: np.ndarray, now: float) -> None:
        panel = gait_panel(self.t[:self.n], self.contact[:self.n], now, picture.shape[0], title=self.title)
        self.send(np.concatenate([picture, panel], axis=1))


def record(params, path: Path | str, seconds: float, seed: int = 0, sim=None, windows=((0.0, float("inf")),),
           fps: float = 20.0, width: int = 384, height: int = 224, title: str = "", overwrite: bool = True,
           progress: bool = False, **walk_kwargs):
    """Walk (:func:`medaextra.experiments.walk.walk`) and write the video of the ``windows``: the
    side-tracking pictures beside the live gait diagram of the controller's measured contacts. Returns
    the trace and the path."""
    sp = sim or SimParams()
    with video_writer(path, fps, overwrite) as send:
        hook = GaitVideo(sp.control_dt_s, send, lambda sim, policy, obs: policy.signals()["contact"], fps=fps,
                         windows=windows, width=width, height=height, title=title)
        trace = walk(params, seconds=seconds, seed=seed, sim=sp, hooks=(hook,), progress=progress, **walk_kwargs)
    return trace, Path(path)


def record_open_loop(traj, period_s: float, path: Path | str, seconds: float, sim=None, fps: float = 20.0,
                     width: int = 384, height: int = 224, title: str = "", overwrite: bool = True, **kwargs):
    """The same for an imposed open-loop gait (:func:`medaextra.experiments.walk.open_loop_walk`), its
    gait diagram from the raw foot contacts."""
    sp = sim or SimParams()
    with video_writer(path, fps, overwrite) as send:
        hook = GaitVideo(sp.control_dt_s, send, lambda sim, policy, obs: obs.foot_force > sim.contact_threshold_n,
                         fps=fps, width=width, height=height, title=title)
        trace = open_loop_walk(traj, period_s, seconds, params=sp, hooks=(hook,), **kwargs)
    return trace, Path(path)
