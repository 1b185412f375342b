"""Chapter 10: does a gait emerge on the body? The cells of the study, the scan's criterion, the
distances to the targets.

A cell is a :class:`~medaextra.experiments.selforg.SelforgParams` of the ``emergent`` preset
(:func:`medaextra.control.presets.preset`) with one or two changes (:func:`cell`); the functions here
take ``{name: SelforgResult}`` dicts, as :mod:`medaextra.experiments.study` does.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from medaextra.analysis.gait import CLASS_DISTANCE_MAX, mirror_phases, phase_distance
from medaextra.body.trajectories import straight_line_trajectories
from medaextra.control.presets import EMERGENT_ALPHA, EMERGENT_NEIGHBOUR_RATIO, neighbour_gain_for, preset
from medaextra.experiments.results import CLEAN_TARGET, SelforgResult
from medaextra.experiments.selforg import SelforgParams
from medaextra.experiments.walk import open_loop_walk, sim_for
from medaextra.validation import check_in_range

SECONDS: float = 30.0  # chapter 10: simulated time per seed (27 s, about 60 cycles at MI 0.1, after the onset)
ONSET_S: float = 3.0  # feedback starts (ControllerParams.learning_start_s)
SCAN_ALPHAS: tuple[float, ...] = (0.015, 0.03, 0.06)  # own-load gain: half, once and twice chapter 9's alpha
SCAN_RATIOS: tuple[float, ...] = (0.0, 1.0 / 3.0, 1.0)  # neighbour gain over own-load gain, g / alpha
CLASS_MIS: tuple[float, ...] = (0.05, 0.1, 0.15)  # stance share 0.71, 0.56, 0.44 with the 0.2-s swing
POSTERIOR_WEIGHTS: tuple[float, float, float] = (0.1, 0.7, 0.2)  # the default weights, front and back swapped

# the targets (issue of the emergence study): shares of seeds unless said otherwise
TARGET_CLASS_SHARE: float = 0.9
TARGET_CONVERGENCE_CYCLES: float = 5.0
TARGET_CONTROL_SHARE: float = 0.5  # the alpha = 0 control must stay below this
TARGET_SPEED_CLASS_SHARE: float = 0.8
TARGET_STRAIGHT_SHARE: float = 0.8
TARGET_SPEED_BL_S: float = 0.5
TARGET_COT_RATIO: float = 1.5
TARGET_DUTY_ERROR: float = 0.05
TARGET_KNOCK_CYCLES: float = 5.0
TARGET_DISABLE_CYCLES: float = 10.0
TARGET_ROBUST_SHARE: float = 0.8


def cell(alpha: float | None = EMERGENT_ALPHA, ratio: float = EMERGENT_NEIGHBOUR_RATIO, mi: float | None = None,
         seconds: float = SECONDS, overrides: tuple = (), **changes) -> SelforgParams:
    """An ``emergent`` cell: own-load gain ``alpha`` (None: the error-budget gain; 0: the uncoupled
    control) and neighbour gain ``g = ratio x alpha`` (``ratio x EMERGENT_ALPHA`` when adaptive; not set
    for the control, whose neighbour gain is 0), at ``mi`` (None: the preset's); further
    :class:`SelforgParams` ``changes`` and ControllerParams ``overrides``."""
    check_in_range("cell", "ratio", ratio, 0.0, 100.0)
    gain = () if alpha == 0 else (("feedback.neighbour_gain",
                                   neighbour_gain_for(EMERGENT_ALPHA if alpha is None else alpha, ratio)),)
    return SelforgParams(preset="emergent", alpha=alpha, mi=mi, seconds=seconds, overrides=gain + tuple(overrides),
                         **changes)


def scan_cells(seconds: float = SECONDS, mi: float | None = None) -> dict[tuple[float, float], SelforgParams]:
    """The (alpha, ratio) grid of :data:`SCAN_ALPHAS` x :data:`SCAN_RATIOS`."""
    return {(a, r): cell(alpha=a, ratio=r, mi=mi, seconds=seconds) for a in SCAN_ALPHAS for r in SCAN_RATIOS}


def score(result: SelforgResult) -> float:
    """The scan's criterion: the share of seeds locked on the largest shared pattern of measured
    footfalls, 0 for a cell in which a seed fell."""
    return 0.0 if any(s.fell for s in result.seeds) else result.locked_in_cluster("measured")


def choose(results: dict) -> tuple:
    """The key of the best cell by :func:`score`; ties go to the faster cell (mean speed)."""
    return max(results, key=lambda k: (round(score(results[k]), 9), results[k].aggregate["mean_speed_bl_s"] or 0.0))


def heat(results: dict, measure) -> pd.DataFrame:
    """``measure(result)`` of every (alpha, ratio) cell as a table: alpha down, ratio across."""
    alphas = sorted({k[0] for k in results})
    ratios = sorted({k[1] for k in results})
    return pd.DataFrame([[measure(results[(a, r)]) for r in ratios] for a in alphas],
                        index=pd.Index(alphas, name="alpha"), columns=pd.Index([round(r, 3) for r in ratios],
                                                                               name="g / alpha"))


def mean_error(result: SelforgResult) -> float:
    """Mean contact-prediction error |G - c| over seeds, legs and ticks after the onset."""
    return float(np.mean([s.error_rate for s in result.seeds if s.error_rate is not None]))


def measured_duty(result: SelforgResult) -> np.ndarray:
    """Mean measured stance share per leg over the seeds, shape (6,)."""
    return np.mean([s.contact_duty_factor for s in result.seeds], axis=0)


def class_share(result: SelforgResult) -> tuple[str | None, float]:
    """The most common canonical class among the locked seeds (measured) and its share of all seeds."""
    a = result.agreement("measured")
    return a.majority_class, a.majority_fraction


@dataclass(frozen=True)
class OpenLoop:
    """The imposed open-loop tripod on the same robot: speed (BL/s), cost of transport, whether it fell."""

    speed_bl_s: float
    cost_of_transport: float | None
    fell: bool


def open_loop_tripod(seconds: float = SECONDS, mi: float | None = None) -> OpenLoop:
    """The emergent preset's step cycle (its stance share and CPG period at ``mi``) replayed open loop
    in a tripod, on the preset's simulator."""
    p = preset("emergent") if mi is None else replace(preset("emergent"), mi=mi)
    trace = open_loop_walk(straight_line_trajectories(duty=p.stance_duty), period_s=p.period_s, seconds=seconds,
                           params=sim_for("emergent"))
    m = trace.metrics()
    return OpenLoop(speed_bl_s=float(trace.speed_bl_s), cost_of_transport=m["cost_of_transport"], fell=bool(m["fell"]))


def target(name: str, measured: float | None, required: float, larger_is_better: bool = True) -> dict:
    """One row of the target table: the measured value, the requirement, whether it is met and the
    distance (how far the measured value falls short; 0 when met)."""
    need = ("≥ " if larger_is_better else "≤ ") + f"{required:g}"
    if measured is None or not np.isfinite(measured):
        return {"target": name, "measured": None, "required": need, "met": False, "distance": None}
    short = (required - measured) if larger_is_better else (measured - required)
    return {"target": name, "measured": float(measured), "required": need, "met": bool(short <= 0),
            "distance": float(max(short, 0.0))}


def clean_targets(result: SelforgResult) -> list[dict]:
    """Clean footfalls of a cell: the worst leg's share of one-swing cycles, the largest duty error."""
    fs = result.footfall_summary()
    return [target("clean footfalls: worst leg's share of one-swing cycles", min(fs["clean_share"]), CLEAN_TARGET),
            target("measured minus commanded duty: largest |error|", float(np.max(np.abs(fs["duty_error"]))),
                   TARGET_DUTY_ERROR, larger_is_better=False)]


def median_recovery(result: SelforgResult, key: str) -> float | None:
    """Median cycles to return (``returned_cycles``) or relock (``relocked_cycles``) on the measured
    footfalls, over the seeds that did; None if none did."""
    v = [s.measured.recovery[key] for s in result.seeds if s.measured.recovery and s.measured.recovery[key] is not None]
    return float(np.median(v)) if v else None


def keeps_pattern(result: SelforgResult, reference: np.ndarray | None, tolerance: float = CLASS_DISTANCE_MAX) -> float:
    """Share of seeds locked on measured footfalls within ``tolerance`` cycles of a ``reference`` phase
    vector (6,), mirror images allowed: the robustness cells keep the gait when this stays high."""
    if reference is None:
        return 0.0
    hits = 0
    for s in result.seeds:
        v = s.measured
        if v.locked and v.pattern is not None and np.all(np.isfinite(v.pattern)):
            d = min(phase_distance(v.pattern, reference), phase_distance(mirror_phases(v.pattern), reference))
            hits += d <= tolerance
    return hits / len(result.seeds)
