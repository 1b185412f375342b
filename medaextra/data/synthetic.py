"""A synthetic stand-in for the Kiel tracker files, generated from a parametric step model.

The real recordings may not be redistributed, so ``data/kiel/synthetic/`` holds six files in exactly
their format and with their quirks (§1.1-1.2): CRLF, header ``x,y``, 960 rows at
50 fps, constant keyframe values before tracking starts and a held last value after it stops,
sub-pixel values in 1/256 px steps while tracking, the lateral camera at ~1.3x the dorsal scale, one
swing per leg with hind -> mid -> fore onsets ~124 frames apart, and the fore foot's late, high
"searching" lift with an x overshoot.

The step model (per right leg, in mm, in the world frame of the fixed cameras): the foot stands
still, swings once and stands still again. During the swing (duration ``swing_frames``)

* x follows a minimum-jerk profile over ``stride_mm`` plus an optional late overshoot bump;
* z (up) is ``lift_mm * bump(s; peak_s)`` and y (toward the dorsal image top) is
  ``excursion_mm * bump(s; excursion_peak_s)``, where ``bump(s; p) = sin(pi * s**k)`` with
  ``k = ln(0.5)/ln(p)`` peaks at ``s = p``;
* the touch-down height may differ from the lift-off height (``land_dz_mm``).

Positions are converted to pixels with the dorsal scale and each leg's lateral scale, jittered
by Gaussian tracking noise and quantised to 1/256 px. Default parameters come from the per-file
statistics and swing timings in §1.1-1.2 at the assumed 10 px/mm of :class:`medaextra.data.tracks.Calibration`.
"""

from __future__ import annotations

import hashlib
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from medaextra.data.kiel import KIEL_FRAMES, KIEL_MAPPING, SYNTHETIC_MARK
from medaextra.data.manifest import update_manifest
from medaextra.data.tracks import Calibration
from medaextra.paths import DATA_DIR, SYNTHETIC_DIR, OutputError, check_output
from medaextra.validation import (
    check_choice,
    check_finite,
    check_finite_tuple,
    check_in_range,
    check_int,
    check_non_negative,
    check_positive,
    invalid,
)


@dataclass(frozen=True, kw_only=True)
class SyntheticStep:
    """Parameters of one leg's recorded step (right leg, world frame).

    Attributes
    ----------
    leg : str
    swing_onset, swing_frames : int
        First frame of the swing and its duration, frames.
    stride_mm, lift_mm, excursion_mm : float
        Net forward travel, peak lift, peak excursion toward the dorsal image top, mm.
    lift_peak_s, excursion_peak_s : float
        Where in the swing (0..1) lift and excursion peak.
    overshoot_mm, overshoot_peak_s : float
        A forward overshoot bump that vanishes at touch-down (fore leg's searching movement).
    land_dz_mm : float
        Touch-down height minus lift-off height, mm.
    dorsal_start_px, lateral_start_px : (float, float)
        Keyframe (column, row) in each image before tracking starts.
    lateral_px_per_mm : float
        Lateral camera scale for this leg (the dorsal one is shared).
    track_dorsal, track_lateral : (int, int)
        First and last tracked frame in each file.
    """
    leg: str
    swing_onset: int
    swing_frames: int
    stride_mm: float
    lift_mm: float
    excursion_mm: float
    lift_peak_s: float
    excursion_peak_s: float
    overshoot_mm: float = 0.0
    overshoot_peak_s: float = 0.85
    land_dz_mm: float = 0.0
    dorsal_start_px: tuple[float, float]
    lateral_start_px: tuple[float, float]
    lateral_px_per_mm: float
    track_dorsal: tuple[int, int]
    track_lateral: tuple[int, int]

    def __post_init__(self) -> None:
        check_choice("SyntheticStep", "leg", self.leg, ("RF", "RM", "RH"))
        owner = f"SyntheticStep({self.leg})"
        check_int(owner, "swing_onset", self.swing_onset, 2, KIEL_FRAMES - 12)
        check_int(owner, "swing_frames", self.swing_frames, 10, KIEL_FRAMES)
        check_finite(owner, "land_dz_mm", self.land_dz_mm)
        for name in ("dorsal_start_px", "lateral_start_px"):
            check_finite_tuple(owner, name, getattr(self, name), 2)
        for name in ("stride_mm", "lift_mm", "lateral_px_per_mm"):
            check_positive(owner, name, getattr(self, name))
        check_non_negative(owner, "excursion_mm", self.excursion_mm)
        check_non_negative(owner, "overshoot_mm", self.overshoot_mm)
        for name in ("lift_peak_s", "excursion_peak_s", "overshoot_peak_s"):
            check_in_range(owner, name, getattr(self, name), 0.05, 0.95)
        for name in ("track_dorsal", "track_lateral"):
            interval = getattr(self, name)
            if (not isinstance(interval, tuple) or len(interval) != 2
                    or not all(isinstance(v, int) and not isinstance(v, bool) for v in interval)):
                raise invalid(owner, name, interval, "a (first, last) pair of frame numbers")
            a, b = interval
            if not (1 <= a < self.swing_onset and self.swing_onset + self.swing_frames < b < KIEL_FRAMES):
                raise invalid(owner, name, (a, b), "a tracked interval that contains the whole swing (frames "
                              f"swing_onset = {self.swing_onset} to + swing_frames = {self.swing_frames}, "
                              f"inside 1 .. {KIEL_FRAMES - 1})")


# §1.1 table (start values, moving frames), §1.2 (swing timing, lift, excursion, strides) at 10 px/mm.
DEFAULT_STEPS: tuple[SyntheticStep, ...] = (
    SyntheticStep(leg="RH", swing_onset=306, swing_frames=123, stride_mm=35.15, lift_mm=17.1,
                  excursion_mm=14.8, lift_peak_s=0.48, excursion_peak_s=0.55, land_dz_mm=-0.4,
                  dorsal_start_px=(398.0, 283.0), lateral_start_px=(263.0, 830.0), lateral_px_per_mm=12.9,
                  track_dorsal=(196, 717), track_lateral=(199, 707)),
    SyntheticStep(leg="RM", swing_onset=437, swing_frames=86, stride_mm=31.24, lift_mm=5.2,
                  excursion_mm=10.9, lift_peak_s=0.53, excursion_peak_s=0.50, land_dz_mm=-0.3,
                  dorsal_start_px=(751.0, 261.25), lateral_start_px=(721.0, 844.0), lateral_px_per_mm=13.7,
                  track_dorsal=(196, 730), track_lateral=(196, 708)),
    SyntheticStep(leg="RF", swing_onset=562, swing_frames=74, stride_mm=28.81, lift_mm=20.0,
                  excursion_mm=12.8, lift_peak_s=0.78, excursion_peak_s=0.57, overshoot_mm=5.8,
                  overshoot_peak_s=0.8, land_dz_mm=0.0,
                  dorsal_start_px=(1108.0, 282.5), lateral_start_px=(1211.0, 848.5), lateral_px_per_mm=12.6,
                  track_dorsal=(198, 720), track_lateral=(196, 726)),
)


DORSAL_PX_PER_MM: float = Calibration().dorsal_px_per_mm  # the synthetic set is drawn at the assumed scale


NOISE_PX: float = 0.35  # tracking jitter, px (sub-pixel, as in the real files)


DEFAULT_SEED: int = 20230827  # date of the Kiel "opening angles" sheet; any fixed seed would do


def _bump(s: np.ndarray, peak: float) -> np.ndarray:
    k = math.log(0.5) / math.log(peak)
    return np.sin(np.pi * np.clip(s, 0.0, 1.0) ** k)


def _min_jerk(s: np.ndarray) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def step_positions(step: SyntheticStep, n_frames: int = KIEL_FRAMES) -> np.ndarray:
    """The model foot position per frame, shape (n_frames, 3), mm (x forward, y to image top, z up)."""
    f = np.arange(n_frames, dtype=float)
    s = (f - step.swing_onset) / step.swing_frames
    inside = (s > 0) & (s < 1)
    x = step.stride_mm * _min_jerk(s) + step.overshoot_mm * np.where(inside, _bump(s, step.overshoot_peak_s), 0.0)
    y = step.excursion_mm * np.where(inside, _bump(s, step.excursion_peak_s), 0.0)
    z = step.lift_mm * np.where(inside, _bump(s, step.lift_peak_s), 0.0) + step.land_dz_mm * _min_jerk(s)
    return np.stack([x, y, z], axis=1)


def _quantise(v: np.ndarray) -> np.ndarray:
    return np.round(v * 256.0) / 256.0


def _trace_px(step: SyntheticStep, view: str, rng: np.random.Generator) -> np.ndarray:
    pos = step_positions(step)
    if view == "dorsal":
        (c0, r0), scale, (a, b) = step.dorsal_start_px, DORSAL_PX_PER_MM, step.track_dorsal
        col, row = c0 + scale * pos[:, 0], r0 - scale * pos[:, 1]
    else:
        (c0, r0), scale, (a, b) = step.lateral_start_px, step.lateral_px_per_mm, step.track_lateral
        col, row = c0 + scale * pos[:, 0], r0 - scale * pos[:, 2]
    xy = np.stack([col, row], axis=1)
    xy[a:b + 1] = _quantise(xy[a:b + 1] + rng.normal(0.0, NOISE_PX, size=(b + 1 - a, 2)))
    xy[:a] = (c0, r0)  # keyframe held before tracking
    xy[b + 1:] = xy[b]  # last tracked value held after tracking
    return xy


def _format(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else repr(float(v))


def synthetic_files(steps: tuple[SyntheticStep, ...] = DEFAULT_STEPS, seed: int = DEFAULT_SEED) -> dict[str, bytes]:
    """File name -> exact bytes of the six tracker files (deterministic in ``seed``)."""
    by_leg = {s.leg: s for s in steps}
    streams = np.random.SeedSequence(seed).spawn(len(KIEL_MAPPING))
    out = {}
    for (name, (leg, view)), stream in zip(sorted(KIEL_MAPPING.items()), streams):
        xy = _trace_px(by_leg[leg], view, np.random.default_rng(stream))
        lines = ["x,y"] + [f"{_format(c)},{_format(r)}" for c, r in xy]
        out[name] = ("\r\n".join(lines) + "\r\n").encode("ascii")
    return out


def readme_text(seed: int) -> str:
    return (f"{SYNTHETIC_MARK}\n\n"
            "These six files are NOT a recording. They are generated by `medaextra.data.synthetic` from a\n"
            "parametric step model in the format of the Kiel University tracker files (header `x,y`,\n"
            "CRLF, 960 frames at 50 fps, pixel coordinates), so the book can run without the original\n"
            "data, which may not be redistributed.\n\n"
            f"Regenerate bit-identically with `python -m medaextra traces synthesize` (seed {seed}).\n"
            "To use real recordings instead, set MEDAEXTRA_KIEL_DIR to their folder.\n")


def write_synthetic_set(folder: Path | str = SYNTHETIC_DIR, seed: int = DEFAULT_SEED,
                        overwrite: bool = False) -> dict[str, str]:
    """Write the stand-in (six tracker files and a README) into ``folder``; return sha256 per file.

    ``folder`` is created if its parent exists (never a whole missing path). A file already there
    with other content (real recordings, say) is only replaced with ``overwrite``; identical files
    are left as they are. Everything is checked first, then the files are written to a temporary
    folder and moved into place only when all are written.

    Raises
    ------
    medaextra.paths.OutputError
        ``folder`` is a file or its parent does not exist; a target is not a regular file; a target
        holds other content and ``overwrite`` is False.
    """
    check_int("write_synthetic_set", "seed", seed, 0)
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: is a file, not a folder")
    if not folder.exists() and not folder.parent.is_dir():
        raise OutputError(f"{folder.parent}: no such directory (only the last folder of the path is created)")
    files = synthetic_files(seed=seed)
    files["README.md"] = readme_text(seed).encode("ascii")
    if folder.is_dir():
        differ = []
        for name, data in files.items():
            target = check_output(folder / name)  # never a directory, link, device or FIFO
            if target.exists() and target.read_bytes() != data:
                differ.append(name)
        if differ and not overwrite:
            raise OutputError(f"{folder}: {', '.join(differ)} already exist with other content; not replaced "
                              "(overwrite them with --force)")
    else:
        folder.mkdir()
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        for name, data in files.items():
            (Path(tmp) / name).write_bytes(data)
        for name in files:
            (Path(tmp) / name).replace(folder / name)
    return {name: hashlib.sha256(data).hexdigest() for name, data in files.items()}


def shipped_differences(seed: int = DEFAULT_SEED) -> list[str]:
    """Names of the shipped stand-in's files (``data/kiel/synthetic``) that :func:`regenerate_shipped`
    with ``seed`` would change or add; empty when it would rewrite them byte for byte."""
    files = synthetic_files(seed=seed)
    files["README.md"] = readme_text(seed).encode("ascii")
    return [name for name, data in sorted(files.items())
            if not (SYNTHETIC_DIR / name).is_file() or (SYNTHETIC_DIR / name).read_bytes() != data]


def regenerate_shipped(seed: int = DEFAULT_SEED) -> list[dict[str, str]]:
    """Rewrite ``data/kiel/synthetic`` and its manifest rows; return those rows."""
    hashes = write_synthetic_set(SYNTHETIC_DIR, seed, overwrite=True)  # the shipped stand-in itself
    rel = SYNTHETIC_DIR.relative_to(DATA_DIR.parent)
    rows = []
    for name, digest in sorted(hashes.items()):
        tracker = name != "README.md"
        rows.append({
            "file": f"{rel.as_posix()}/{name}",
            "origin": f"SYNTHETIC: medaextra.data.synthetic step model, seed {seed}"
                      + (f"; Kiel format, {KIEL_MAPPING[name][0]} {KIEL_MAPPING[name][1]} view" if tracker else ""),
            "units": "px (image column, image row) per video frame at 50 fps" if tracker else "text",
            "sha256": digest,
            "regenerate": "python -m medaextra traces synthesize",
        })
    update_manifest(rows)
    return rows
