"""Kiel foot traces: the tracker file format and loading a recording (real or the synthetic stand-in).

The Kiel recordings (§1 of the book's appendix on the original) are six 2-D video trackers of the right legs of a
walking *Medauroidea extradentata*: a lateral (x-z) and a dorsal (x-y) camera per leg. Each file is
CSV text, header ``x,y``, one row per video frame (960 frames at 50 fps), pixel coordinates in the
image (origin top-left, image rows grow downward). The tracker holds a constant value before and
after the tracked interval, and each trace contains exactly one swing of one leg.

Pipeline (one direction):

:func:`load_trackers` ``(folder)`` -> :class:`TrackerSet` (px, frames) ->
:func:`medaextra.data.tracks.clean` (idle trimmed, image rows turned into "up"/"out", tracking jumps
removed, all reported) -> :func:`medaextra.data.tracks.calibrate` (lateral camera co-registered to the
dorsal one, px -> mm) -> :func:`medaextra.data.steps.analyse_step` (lift-off, touch-down, swing
duration, stride, lift height, lateral excursion).

Bad input raises :class:`TraceError` naming the file (and line); suspicious but usable input
gives a :class:`TraceWarning`.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from medaextra.paths import SYNTHETIC_DIR
from medaextra.settings import KIEL_DIR_ENV
from medaextra.validation import check_positive

VIEWS: tuple[str, ...] = ("lateral", "dorsal")


TRACE_LEGS: tuple[str, ...] = ("RF", "RM", "RH")
"""The Kiel recordings show right legs only; left legs come from mirroring."""


KIEL_MAPPING: dict[str, tuple[str, str]] = {  # §1.1 (the recording's readme)
    "Tracker1.txt": ("RH", "lateral"),
    "Tracker2.txt": ("RM", "lateral"),
    "Tracker3.txt": ("RF", "lateral"),
    "Tracker4.txt": ("RH", "dorsal"),
    "Tracker5.txt": ("RM", "dorsal"),
    "Tracker6.txt": ("RF", "dorsal"),
}
"""Default file -> (leg, view) mapping of the Kiel recording."""


KIEL_FRAMES: int = 960  # §1.1: 960 data rows


KIEL_FPS: float = 50.0  # §1.1: footage 960 frames at 50 fps


KIEL_IMAGE_PX: tuple[int, int] = (1920, 1080)  # §1.1: MPEG/AVC 1920x1080


class TraceError(ValueError):
    """Tracker input that cannot be used; the message names the file (and line)."""


class TraceWarning(UserWarning):
    """Tracker input that is suspicious but usable."""


@dataclass(frozen=True)
class Trace:
    """One tracker file: pixel coordinates per video frame.

    Attributes
    ----------
    leg, view : str
        ``RF/RM/RH`` and ``lateral`` (x-z camera) or ``dorsal`` (x-y camera).
    x, y : array, shape (n_frames,), px
        Image column and image row (row grows downward).
    path : Path
    """
    leg: str
    view: str
    x: np.ndarray
    y: np.ndarray
    path: Path

    @property
    def n_frames(self) -> int:
        return len(self.x)


@dataclass(frozen=True)
class TrackerSet:
    """The traces of one recording, keyed by (leg, view), with where they came from."""
    traces: dict[tuple[str, str], Trace]
    folder: Path
    source: str
    fps: float = KIEL_FPS

    @property
    def legs(self) -> tuple[str, ...]:
        return tuple(leg for leg in TRACE_LEGS if (leg, "dorsal") in self.traces)

    def __getitem__(self, key: tuple[str, str]) -> Trace:
        return self.traces[key]


def read_tracker_file(path: Path | str, leg: str = "?", view: str = "?") -> Trace:
    """Read one Kiel tracker file (CRLF or LF, header ``x,y``, two float columns in px).

    Raises
    ------
    TraceError
        Missing file, wrong header, a row that is not two finite numbers (file and line named),
        no data rows, or a trace that never moves (tracking failed).
    """
    path = Path(path)
    try:
        if not path.is_file():
            raise TraceError(f"{path}: tracker file not found")
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise TraceError(f"{path}: not a text file ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise TraceError(f"{path}: cannot read the tracker file ({exc.strerror or exc})") from None
    lines = text.splitlines()
    if not lines or lines[0].strip().replace(" ", "").lower() != "x,y":
        head = lines[0] if lines else ""
        raise TraceError(f"{path}:1: header is {head!r}, expected 'x,y'")
    crlf = text.count("\r\n")
    if 0 < crlf < text.count("\n"):
        warnings.warn(f"{path}: mixed CRLF and LF line endings", TraceWarning, stacklevel=2)
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            if any(l.strip() for l in lines[number:]):
                raise TraceError(f"{path}:{number}: empty row inside the data")
            break
        parts = line.split(",")
        if len(parts) != 2:
            raise TraceError(f"{path}:{number}: expected 2 values 'x,y', got {line.strip()!r}")
        try:
            x, y = float(parts[0]), float(parts[1])
        except ValueError:
            raise TraceError(f"{path}:{number}: non-numeric value in {line.strip()!r}") from None
        if not (np.isfinite(x) and np.isfinite(y)):
            raise TraceError(f"{path}:{number}: NaN or infinite value in {line.strip()!r}")
        rows.append((x, y))
    if not rows:
        raise TraceError(f"{path}: no data rows after the header")
    if not text.endswith(("\n", "\r")) and len(rows) > 1 and rows[-1] != rows[-2]:
        # the tracker holds its last value after it stops, so a complete last row repeats the one before
        raise TraceError(f"{path}:{len(rows) + 1}: the last row {lines[len(rows)].strip()!r} has no line break "
                         "and differs from the row before: the file looks truncated")
    data = np.array(rows)
    if np.ptp(data[:, 0]) == 0 and np.ptp(data[:, 1]) == 0:
        raise TraceError(f"{path}: the foot never moves ({len(rows)} identical rows): tracking failed")
    if len(rows) != KIEL_FRAMES:
        warnings.warn(f"{path}: {len(rows)} frames, the Kiel recording has {KIEL_FRAMES}", TraceWarning,
                      stacklevel=2)
    w, h = KIEL_IMAGE_PX
    if data[:, 0].min() < 0 or data[:, 0].max() > w or data[:, 1].min() < 0 or data[:, 1].max() > h:
        warnings.warn(f"{path}: coordinates outside the {w}x{h} image", TraceWarning, stacklevel=2)
    return Trace(leg=leg, view=view, x=data[:, 0].copy(), y=data[:, 1].copy(), path=path)


def default_kiel_dir() -> tuple[Path, str]:
    """The folder the book and CLI read, and its label.

    ``$MEDAEXTRA_KIEL_DIR`` if set (real recordings), otherwise the shipped synthetic stand-in.
    """
    env = os.environ.get(KIEL_DIR_ENV, "").strip()
    if env:
        folder = Path(env).expanduser()
        if not folder.is_dir():
            raise TraceError(f"{KIEL_DIR_ENV}={env!r}: no such folder")
        return folder, f"real Kiel recording ({folder})"
    return SYNTHETIC_DIR, "synthetic stand-in (data/kiel/synthetic)"


def load_trackers(folder: Path | str | None = None,
                  mapping: dict[str, tuple[str, str]] | None = None,
                  fps: float = KIEL_FPS) -> TrackerSet:
    """Load a folder of tracker files.

    Parameters
    ----------
    folder : path, optional
        Default: :func:`default_kiel_dir`.
    mapping : dict, optional
        File name -> (leg, view); default :data:`KIEL_MAPPING`. Every leg needs both views.
    fps : float
        Video frame rate, frames/s.

    Raises
    ------
    TraceError
        Missing files, bad files (see :func:`read_tracker_file`), a bad mapping, a mapping that names
        one file twice (by two names of it), two files with identical traces (a copy: both named),
        or two views of one leg with different numbers of frames (both files named).
    """
    check_positive("load_trackers", "fps", fps)
    if mapping is not None and (not isinstance(mapping, dict) or not mapping):
        raise TraceError(f"mapping {mapping!r}: must name at least one leg's lateral and dorsal files, "
                         "e.g. {'Tracker1.txt': ('RH', 'lateral'), 'Tracker4.txt': ('RH', 'dorsal')}")
    if folder is None:
        folder, source = default_kiel_dir()
    else:
        folder = Path(folder)
        if folder.resolve() == SYNTHETIC_DIR.resolve():
            source = "synthetic stand-in (data/kiel/synthetic)"  # the same label wherever the clone lives
        else:
            source = f"synthetic stand-in ({folder})" if is_synthetic(folder) else f"recording in {folder}"
    if not folder.is_dir():
        raise TraceError(f"{folder}: tracker folder not found")
    if not os.access(folder, os.R_OK | os.X_OK):
        raise TraceError(f"{folder}: the tracker folder cannot be read (permission denied)")
    mapping = dict(KIEL_MAPPING if mapping is None else mapping)
    seen = {}
    for name, target in mapping.items():
        if not isinstance(name, str) or not isinstance(target, tuple) or len(target) != 2:
            raise TraceError(f"mapping {name!r} -> {target!r}: must be file name -> (leg, view)")
        leg, view = target
        if leg not in TRACE_LEGS or view not in VIEWS:
            raise TraceError(f"mapping {name!r} -> ({leg!r}, {view!r}): leg must be RF/RM/RH, view lateral/dorsal")
        if (leg, view) in seen:
            raise TraceError(f"mapping: {name!r} and {seen[(leg, view)]!r} are both {leg} {view}")
        seen[(leg, view)] = name
    for leg in {leg for leg, _ in seen}:
        for view in VIEWS:
            if (leg, view) not in seen:
                raise TraceError(f"mapping: {leg} has no {view} file")
    missing = [name for name in mapping if not (folder / name).is_file()]
    if missing:
        raise TraceError(f"{folder}: missing tracker file(s) {', '.join(missing)}")
    same = {}
    for name in mapping:  # two names of one file (a link, "./", "a/../"): one recording used twice
        real = (folder / name).resolve()
        if real in same:
            raise TraceError(f"mapping: {same[real]!r} and {name!r} are the same file ({real}); every leg and view "
                             "needs its own tracker file")
        same[real] = name
    traces = {(leg, view): read_tracker_file(folder / name, leg, view) for name, (leg, view) in mapping.items()}
    _check_distinct(traces)
    for leg in {leg for leg, _ in traces}:
        a, b = traces[(leg, "lateral")], traces[(leg, "dorsal")]
        if a.n_frames != b.n_frames:
            raise TraceError(f"{leg}: {a.path.name} has {a.n_frames} frames but {b.path.name} has "
                             f"{b.n_frames}; the two views of one leg must be frame-synchronous")
    return TrackerSet(traces=traces, folder=folder, source=source, fps=fps)


def _check_distinct(traces: dict[tuple[str, str], Trace]) -> None:
    """Raise when two traces hold the same coordinates, frame for frame: two cameras or two legs never
    track identical pixels, so one of the files is a copy of the other (the legs would be identical)."""
    seen: dict[bytes, Trace] = {}
    for trace in traces.values():
        key = np.stack([trace.x, trace.y]).tobytes()
        if key in seen:
            first = seen[key]
            raise TraceError(f"{first.path} ({first.leg} {first.view}) and {trace.path} ({trace.leg} {trace.view}) "
                             "hold identical traces: one is a copy of the other; every leg and view needs its own "
                             "recording")
        seen[key] = trace


SYNTHETIC_MARK = "# SYNTHETIC Kiel-format foot traces"


def is_synthetic(folder: Path | str) -> bool:
    """Whether ``folder`` holds this generator's stand-in (its README carries the mark)."""
    readme = Path(folder) / "README.md"
    return readme.is_file() and readme.read_text(errors="replace").startswith(SYNTHETIC_MARK)
