"""Chapters 7 and 8: the thesis and corrected controllers on the floor, open loop, with α fixed at 0.1 and
adaptive (and the thesis's forward model with its intended polarity), one seed drawn, many seeds checked.

The chapters walk each variant (:func:`variants`) once for their figures
(:func:`medaextra.experiments.walk.walk`) and again on many seeds
(:func:`medaextra.experiments.replicates.walk_seeds`, one row per seed), and claim only what the seeds
show. The functions here take those two dicts, ``runs`` ({(preset, label): Trace}) and ``over``
({(preset, label): DataFrame of seed rows}), and return records of the numbers the chapters quote, under
the names their prose uses, beside the values their claims test.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from medaextra.analysis import runs as measure
from medaextra.analysis import stats
from medaextra.analysis.gait import cpg_cycles, phase_coherence
from medaextra.body.robot import RobotGeometry
from medaextra.control import presets
from medaextra.control.controller import ADAPTIVE, ControllerParams
from medaextra.control.forward_model import ForwardModelParams
from medaextra.control.learning import DualRateParams, near_fixed_point
from medaextra.data import reference
from medaextra.legs import LEGS

ALPHAS: dict[str, float | str] = {"open loop": 0.0, "fixed 0.1": 0.1, "adaptive": ADAPTIVE}
"""The feedback strengths the chapters compare: none, fixed at the thesis's 0.1, and the learner's."""
POLARITY: tuple[str, str] = ("thesis, intended polarity", "adaptive")
"""The variant with the thesis's forward model at the polarity its text intends (bug 11)."""
CYCLES_AFTER_S: float = 5.0  # chapter 7: CPG cycles are measured after the walk has settled
LATE_S: float = 10.0  # chapter 7: the late error and α, the walk's last 10 s
AFTER_S: float = 3.0  # chapter 8: contacts are measured after the feedback onset (learning_start_s)


def variants(labels: tuple[str, ...] = tuple(ALPHAS), polarity: bool = True) -> dict[tuple[str, str], ControllerParams]:
    """The controllers of chapters 7 and 8: the thesis and the corrected preset at each of ``labels`` (keys
    of :data:`ALPHAS`), keyed (preset, label), and with ``polarity`` the :data:`POLARITY` variant."""
    out = {(name, label): presets.preset(name, ALPHAS[label]) for name in ("thesis", "corrected") for label in labels}
    if polarity:
        out[POLARITY] = replace(presets.preset("thesis"), forward_model=ForwardModelParams(polarity="intended"))
    return out


def pooled(over: dict, keys, column: str) -> list[float]:
    """The values of ``column`` of every seed of the runs ``keys`` of ``over``, in one list."""
    return [v for key in keys for v in over[key][column]]


def cycle_numbers(runs: dict, over: dict) -> dict:
    """Chapter 7's CPG cycles (thesis Fig 5.6): each drawn run's mean period and cycle-to-cycle standard
    deviation (s, mean over legs, after :data:`CYCLES_AFTER_S`), and the seeds'.

    Returns
    -------
    dict
        ``period_open`` (thesis, open loop), ``jitter_thesis_fixed``, ``jitter_thesis_adaptive``,
        ``periods_thesis_adaptive`` (per segment, the mean of its right and left leg), ``period_corr_fixed``,
        ``period_corr_adaptive``, ``jitter_corr_adaptive``; ``open_jitter`` (the open loop's largest
        deviation, drawn run and seeds); over the seeds: ``jitter_seeds_corr`` and
        ``jitter_seeds_thesis_adaptive`` (medians of the adaptive runs), ``fed_jitter`` (every seed of the
        thesis preset with feedback), ``corrected_periods`` (every seed of the corrected preset with
        feedback), and ``seeds_jitter`` / ``seeds_period`` ({run: one value per seed}).
    """
    cycles = {key: cpg_cycles(r["cpg"], r.t, r.dt, after_s=CYCLES_AFTER_S) for key, r in runs.items()}  # (6, 2)
    jit = {key: df["jitter_s"] for key, df in over.items()}
    ta = cycles[("thesis", "adaptive")][:, 0]
    fed = ("fixed 0.1", "adaptive")
    return {
        "period_open": cycles[("thesis", "open loop")][:, 0].mean(),
        "jitter_thesis_fixed": cycles[("thesis", "fixed 0.1")][:, 1].mean(),
        "jitter_thesis_adaptive": cycles[("thesis", "adaptive")][:, 1].mean(),
        "periods_thesis_adaptive": np.array([(ta[i] + ta[i + 3]) / 2 for i in range(3)]),
        "period_corr_fixed": cycles[("corrected", "fixed 0.1")][:, 0].mean(),
        "period_corr_adaptive": cycles[("corrected", "adaptive")][:, 0].mean(),
        "jitter_corr_adaptive": cycles[("corrected", "adaptive")][:, 1].mean(),
        "open_jitter": max(cycles[("thesis", "open loop")][:, 1].max(), jit[("thesis", "open loop")].max()),
        "jitter_seeds_corr": jit[("corrected", "adaptive")].median(),
        "jitter_seeds_thesis_adaptive": jit[("thesis", "adaptive")].median(),
        "fed_jitter": pooled(over, [("thesis", k) for k in fed], "jitter_s"),
        "corrected_periods": pooled(over, [("corrected", k) for k in fed], "period_s"),
        "seeds_jitter": jit, "seeds_period": {key: df["period_s"] for key, df in over.items()},
    }


def alpha_numbers(runs: dict, over: dict, learner: DualRateParams | None = None) -> dict:
    """Chapter 7's feedback strength (thesis Fig 5.7) and prediction error, of the drawn adaptive runs and
    over the seeds.

    Returns
    -------
    dict
        ``alpha_thesis_final``, ``alpha_corrected_final``, ``alpha_polarity_final``, ``alpha_original_final``
        (each leg's last α; the original's from appendix §5); ``fixed_point_per_error``; ``error_thesis``,
        ``error_polarity``, ``error_corrected`` (the mean error over the last :data:`LATE_S`); over the seeds:
        ``polarity_ratio`` (the median of each seed's late error with the intended polarity over the
        thesis's) and its bootstrap ``polarity_interval``, ``near`` (per seed: α with the intended polarity
        near the learner's fixed point for its error, :func:`~medaextra.control.learning.near_fixed_point`),
        ``alpha_segments`` (the thesis preset's late α per leg pair, one row per seed) and
        ``alpha_seeds_by_segment`` (its medians), ``alpha_seeds_max`` (the largest late α of any seed and
        leg); the right fore leg's FTi target after 1 s: ``fore_fti_min`` (deg, drawn run), ``fti_limit``
        (its lower joint limit, deg), ``fore_fti_clipped`` (the share of ticks below it) and
        ``fore_fti_seeds`` (each seed's lowest, deg).
    """
    learner = learner or DualRateParams()
    ad_t, ad_c, ad_p = (runs[(name, "adaptive")] for name in ("thesis", "corrected", POLARITY[0]))
    s_t, s_p = over[("thesis", "adaptive")], over[POLARITY]
    ratio = s_p["error_late"] / s_t["error_late"]
    segments = s_t[["alpha_fore", "alpha_mid", "alpha_hind"]]
    fore_fti = ad_t["network_targets"][ad_t.t > 1.0, 0, 2]
    fti_limit = np.degrees(RobotGeometry().fti_limits_rad[0][0])
    return {
        "alpha_thesis_final": ad_t["alpha"][-1], "alpha_corrected_final": ad_c["alpha"][-1],
        "alpha_polarity_final": ad_p["alpha"][-1],
        "alpha_original_final": [v[-1] for v in reference.ORIGINAL_ALPHA.values()],
        "fixed_point_per_error": learner.fixed_point(1.0),
        **{f"error_{name}": measure.late_mean(r, "error", LATE_S)
           for name, r in (("thesis", ad_t), ("polarity", ad_p), ("corrected", ad_c))},
        "polarity_ratio": ratio.median(), "polarity_interval": stats.bootstrap_interval(ratio),
        "near": near_fixed_point(s_p[[f"alpha_{leg}" for leg in LEGS]].mean(axis=1), s_p["error_late"], learner),
        "alpha_segments": segments, "alpha_seeds_by_segment": segments.median().to_numpy(),
        "alpha_seeds_max": s_t[[f"alpha_{leg}" for leg in LEGS]].to_numpy().max(),
        "fore_fti_min": np.degrees(fore_fti.min()), "fti_limit": fti_limit,
        "fore_fti_clipped": float((fore_fti < np.radians(fti_limit)).mean()), "fore_fti_seeds": s_t["fore_fti_min_deg"],
    }


def contact_numbers(runs: dict, over: dict, seconds: float, cycle_s: float) -> dict:
    """Chapter 8's contacts (thesis Fig 5.8), after :data:`AFTER_S`: of the drawn runs (fixed and adaptive α)
    per preset and over the seeds.

    Returns
    -------
    dict
        Per preset (``thesis``, ``corr``): ``td_per_cycle_<preset>`` (touch-downs per leg and CPG cycle of
        ``cycle_s``, mean of the two runs), ``contact_<preset>`` (share of the time in contact, the same);
        ``agree_thesis`` (the thesis runs' share of ticks where the measured contact is the commanded
        stance); ``coh_thesis``, ``coh_corr_adaptive``, ``coh_corr_fixed`` (each leg's CPG phase coherence
        with RF over the last third, :func:`~medaextra.analysis.gait.phase_coherence`, five legs); over the
        seeds: ``thesis_seeds`` and ``corr_seeds`` (the seed rows of both runs of a preset) and
        ``coh_seeds_thesis`` (the adaptive thesis runs' largest coherence of any seed).
    """
    n_cycles = (seconds - AFTER_S) / cycle_s
    out = {}
    for name, key in (("thesis", "thesis"), ("corr", "corrected")):
        pair = [runs[(key, label)] for label in ("fixed 0.1", "adaptive")]
        out[f"td_per_cycle_{name}"] = np.mean([measure.touchdowns_per_cycle(r, AFTER_S, n_cycles) for r in pair])
        out[f"contact_{name}"] = float(np.mean([measure.contact_share(r, AFTER_S) for r in pair]))
        out[f"{name}_seeds"] = pd.concat([over[(key, label)] for label in ("fixed 0.1", "adaptive")])
    out["agree_thesis"] = np.mean([measure.stance_agreement(runs[("thesis", label)], AFTER_S)
                                   for label in ("fixed 0.1", "adaptive")])
    last = (2 * seconds / 3, seconds)
    for name, key in (("coh_thesis", ("thesis", "adaptive")), ("coh_corr_adaptive", ("corrected", "adaptive")),
                      ("coh_corr_fixed", ("corrected", "fixed 0.1"))):
        out[name] = phase_coherence(runs[key]["cpg"], runs[key].t, *last)[0][1:]
    out["coh_seeds_thesis"] = over[("thesis", "adaptive")]["coherence_max"].max()
    return out


def path_numbers(runs: dict, over: dict) -> dict:
    """Chapter 8's distances and headings: of the drawn adaptive runs and over the seeds (medians of
    absolute values).

    Returns
    -------
    dict
        ``thesis_speed_bl``, ``thesis_distance``, ``corr_distance``, ``corr_heading`` (drawn adaptive runs);
        ``thesis_speed_seeds``, ``thesis_distance_seeds``, ``corr_distance_seeds``, ``corr_rate_seeds``,
        ``corr_fixed_distance_seeds``, ``corr_fixed_rate_seeds``, ``thesis_fixed_distance_seeds`` (seed
        medians; rate: |heading change| per second after the onset, deg/s), ``thesis_speed_interval`` (the
        bootstrap interval of the thesis adaptive runs' median speed); ``fixed_distance_ratio`` (the corrected
        preset's median distance at alpha 0.1 over the thesis preset's); ``farther`` ({run label: whether the
        corrected preset's distances lie above the thesis preset's by more than the seeds' spread,
        :func:`medaextra.analysis.stats.separated`}); both runs of a preset pooled: ``both`` ({preset: seed rows}) and
        ``corr_rate_both`` (the corrected preset's median rate); ``straight`` (per walk of every run and
        seed: turning by less than 1 deg/s and advancing at least 0.1 BL/s) and ``n_walks``.
    """
    m = {key: r.metrics() for key, r in runs.items()}
    out = {"thesis_speed_bl": m[("thesis", "adaptive")]["speed_bl_s"],
           "thesis_distance": m[("thesis", "adaptive")]["distance_m"],
           "corr_distance": m[("corrected", "adaptive")]["distance_m"],
           "corr_heading": m[("corrected", "adaptive")]["heading_change_deg"],
           "thesis_speed_seeds": float(over[("thesis", "adaptive")]["speed_bl_s"].map(abs).median()),
           "thesis_distance_seeds": float(over[("thesis", "adaptive")]["distance_m"].map(abs).median()),
           "thesis_speed_interval": stats.bootstrap_interval(over[("thesis", "adaptive")]["speed_bl_s"].map(abs))}
    for name, label in (("corr", "adaptive"), ("corr_fixed", "fixed 0.1")):
        out[f"{name}_distance_seeds"] = float(over[("corrected", label)]["distance_m"].map(abs).median())
        out[f"{name}_rate_seeds"] = float(over[("corrected", label)]["heading_rate_deg_s"].median())  # >= 0
    out["thesis_fixed_distance_seeds"] = float(over[("thesis", "fixed 0.1")]["distance_m"].map(abs).median())
    out["fixed_distance_ratio"] = out["corr_fixed_distance_seeds"] / max(out["thesis_fixed_distance_seeds"], 1e-9)
    out["farther"] = {label: stats.separated(over[("thesis", label)]["distance_m"].map(abs),
                                             over[("corrected", label)]["distance_m"].map(abs))
                      for label in ("fixed 0.1", "adaptive")}
    walks = pd.concat(over.values())
    out["straight"] = (walks["heading_rate_deg_s"] < 1.0) & (walks["speed_bl_s"] >= 0.1)
    out["n_walks"] = len(out["straight"])
    out["both"] = {name: pd.concat([over[(name, k)] for k in ("fixed 0.1", "adaptive")]) for name in ("thesis", "corrected")}
    out["corr_rate_both"] = float(out["both"]["corrected"]["heading_rate_deg_s"].median())
    return out


def distance_verdict(farther: bool, thesis_m: float) -> str:
    """How the corrected preset's median distance with the learner compares with the thesis preset's
    (``thesis_m``, m), as the words that follow it in chapter 8: above it by more than the seeds' spread,
    or not apart from it (``farther``: :func:`path_numbers`' ``farther["adaptive"]``)."""
    if farther:
        return f"lies above the thesis preset's {thesis_m:.1f} m by more than the seeds' spread"
    return f"is not apart from the thesis preset's {thesis_m:.1f} m over these seeds"
