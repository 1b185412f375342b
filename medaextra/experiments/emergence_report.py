"""Chapter 10's numbers and sentences: what the chapter glues from its cells (the cells, the scan's
criterion and the targets are :mod:`medaextra.experiments.emergence`).

Each ``*_glue`` function returns ``{name: (value, format)}`` (or ``{name: text}``) for
:func:`medaextra.notebook.glue_all`. A sentence that depends on a comparison over seeds is chosen from the
numbers (a 90 % Wilson interval of each share, :func:`~medaextra.analysis.stats.shares_separated`), so
that the text is true in both the fast and the full mode. The chapter keeps its claims.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from medaextra.analysis.gait import CLASS_DISTANCE_MAX
from medaextra.analysis.stats import shares_separated, wilson_interval
from medaextra.control.learning import BudgetParams
from medaextra.experiments.emergence import (
    CLASS_MIS,
    SCAN_ALPHAS,
    TARGET_CLASS_SHARE,
    TARGET_ROBUST_SHARE,
    TARGET_SPEED_CLASS_SHARE,
    OpenLoop,
    adaptive_row,
    antiphase_text,
    cell,
    median_recovery,
    mean_error,
    measured_duty,
    no_neighbour_text,
    score,
    settle_text,
    tripod_offsets,
)
from medaextra.experiments.results import SelforgResult
from medaextra.legs import LEGS
from medaextra.sim.trace import FALL_TILT_DEG


def scores_above(scan: dict, key: tuple) -> list:
    """The cells of ``scan`` whose :func:`~medaextra.experiments.emergence.score` exceeds cell ``key``'s by
    more than chance over their seeds."""
    n, here = len(scan[key].seeds), score(scan[key])
    return [k for k, r in scan.items() if shares_separated(here, n, score(r), len(r.seeds))]


def closest_template(scan: dict) -> float:
    """The smallest median distance (cycles) of any cell's measured pattern to a canonical template."""
    return min(r.median_class_distance("measured") for r in scan.values())


def scan_glue(scan: dict, top: tuple, best: tuple) -> dict:
    """The scan: its top cell (``top``: alpha, ratio), score, shared share and speed; the operating point's
    (``best``) score, whether it is the top cell or among the best; the closest distance to a template; the
    number of cells."""
    n = len(scan[best].seeds)
    return {"top_alpha": (top[0], "g"), "top_ratio": (top[1], ".2f"), "top_score": (score(scan[top]), ".2f"),
            "top_cluster": (scan[top].agreement("measured").cluster_fraction, ".2f"),
            "top_speed": (scan[top].aggregate["mean_speed_bl_s"], ".2f"), "here_score": (score(scan[best]), ".2f"),
            "min_dist": (closest_template(scan), ".2f"), "n_cells": (len(scan), "d"),
            "here_verdict": "it is that cell" if top == best else "no cell of the scan scores higher by more than "
            f"chance over {n} seeds (the 90 % Wilson intervals of the two shares overlap), so it is among the best, "
            "not the best"}


def weights_glue(weights: SelforgResult, here: SelforgResult) -> dict:
    """The cell with the neighbour weights swapped front for back against the operating point ``here``:
    score, shared share, speed, heading, and whether it scores higher, lower or within chance."""
    n, s_here, s_w = len(here.seeds), score(here), score(weights)
    return {"w_score": (s_w, ".2f"), "w_cluster": (weights.agreement("measured").cluster_fraction, ".2f"),
            "w_speed": (weights.aggregate["mean_speed_bl_s"], ".2f"), "w_heading": (weights.mean_heading_deg(), ".0f"),
            "here_heading": (here.mean_heading_deg(), ".0f"),
            "w_verdict": "scores higher, by more than chance, than" if shares_separated(s_here, n, s_w, n)
            else "scores lower, by more than chance, than" if shares_separated(s_w, n, s_here, n)
            else "scores within chance of"}


def coupled(em: dict, control: dict, mi: float) -> bool:
    """At ``mi``, do more seeds lock on a shared pattern with coupling (``em``) than in the uncoupled
    ``control``, by more than chance?"""
    return shares_separated(score(control[mi]), len(control[mi].seeds), score(em[mi]), len(em[mi].seeds))


def control_glue(em: dict, control: dict, mi: float) -> dict:
    """The coupled cells against the uncoupled control at each of ``CLASS_MIS``: scores, the control's
    largest shared share, the MIs, and the sentence on the coupling's effect at the operating point ``mi``."""
    n = len(control[mi].seeds)
    verdict = ("What locks with coupling is the coupling's doing: at the operating point the two shares differ by "
               f"more than chance over {n} seeds." if coupled(em, control, mi) else f"Over {n} seeds the two shares "
               "at the operating point do not differ by more than chance.")
    return {"ctrl_max_cluster": (max(control[m].agreement("measured").cluster_fraction for m in CLASS_MIS), ".2f"),
            **{f"em_score_{k}": (score(em[m]), ".2f") for k, m in enumerate(CLASS_MIS)},
            **{f"ctrl_score_{k}": (score(control[m]), ".2f") for k, m in enumerate(CLASS_MIS)},
            **{f"mi_{k}": (m, "g") for k, m in enumerate(CLASS_MIS)}, "coupling_verdict": verdict}


def duties(em: dict) -> tuple[np.ndarray, np.ndarray]:
    """Per MI of ``CLASS_MIS`` and leg: the measured and the commanded stance share, mean over the seeds,
    each shape (3, 6)."""
    measured = np.array([measured_duty(em[mi]) for mi in CLASS_MIS])
    commanded = np.array([np.mean([s.commanded_duty_factor for s in em[mi].seeds], axis=0) for mi in CLASS_MIS])
    return measured, commanded


def class_count(classes: dict, share: float) -> int:
    """How many canonical classes hold at least ``share`` of the seeds at some MI (``classes``: MI ->
    (class or None, share), :func:`~medaextra.experiments.emergence.class_share`)."""
    return len({c for c, f in classes.values() if c and f >= share})


def duty_glue(classes: dict, measured: np.ndarray, commanded: np.ndarray) -> dict:
    """Stance shares per MI (``measured``, ``commanded``: :func:`duties`; the mean over the legs), the
    majority class per MI (``classes``) and the number of classes that hold the target share somewhere
    (:func:`class_count` at :data:`~medaextra.experiments.emergence.TARGET_SPEED_CLASS_SHARE`)."""
    n_classes = class_count(classes, TARGET_SPEED_CLASS_SHARE)
    return {**{f"duty_{k}": (v, ".2f") for k, v in enumerate(measured.mean(axis=1))},
            **{f"cduty_{k}": (v, ".2f") for k, v in enumerate(commanded.mean(axis=1))},
            "classes": "; ".join(f"MI {mi:g}: {c or 'none'} in {f:.0%}" for mi, (c, f) in classes.items()),
            "n_classes": (n_classes, "d")}


def early_falls(robust: dict) -> dict:
    """Per robustness cell: the seeds without a measured stance share (they fell before the feedback
    started; the seed lists it in ``undefined``)."""
    return {k: sum("contact_duty_factor" in s.undefined for s in r.seeds) for k, r in robust.items()}


def only_fallen_undefined(robust: dict) -> bool:
    """In every robustness cell, do at most as many seeds lack a measured stance share as fell
    (:func:`early_falls`)?"""
    early = early_falls(robust)
    return all(early[k] <= r.aggregate["falls"] for k, r in robust.items())


def robust_glue(robust: dict, table: pd.DataFrame, n_seeds: int, at_s: float, knock: float | None,
                relock: float | None) -> dict:
    """The robustness cells (``table`` their :func:`~medaextra.experiments.emergence.robustness_table`;
    ``knock``, ``relock`` the median cycles to return after the knock and to relock with RM disabled, None
    when the median seed does not): the insect masses' falls and early falls, the two sentences, the
    conditions that keep the pattern in the target share, and those with falls (of ``n_seeds``)."""
    rows = table.to_dict("index")
    kept = [k for k, r in rows.items() if k != "level floor (reference)" and r["keeps the pattern"] >= TARGET_ROBUST_SHARE]
    fell = [k for k, r in rows.items() if r["falls"]]
    return {"insect_fell": (robust["insect masses"].aggregate["falls"], "d"),
            "insect_early": (early_falls(robust)["insect masses"], "d"),
            "knock_sentence": "After the knock the median seed does not return to its pattern within the run"
            if knock is None else f"After the knock the median seed returns to its pattern in {knock:.0f} cycles",
            "relock_sentence": "with RM disabled the median seed does not relock within the run" if relock is None
            else f"with RM disabled it relocks in {relock:.0f} cycles", "knock_at": (at_s, ".0f"),
            "kept": ", ".join(kept) if kept else "none of them",
            "fell": ", ".join(f"{k} ({rows[k]['falls']} of {n_seeds})" for k in fell) if fell else "none"}


def median_cot(result: SelforgResult) -> float | None:
    """The median cost of transport over the seeds (None if no seed has one). The median, not the mean: a
    seed that barely advances has a very large cost, and such seeds move the mean from one machine to
    another (a 20-seed cell: mean-based ratio 2.89 on one build, 5.54 under ``MEDAEXTRA_PERTURB=3e-9``)."""
    cot = [s.cost_of_transport for s in result.seeds if s.cost_of_transport is not None]
    return float(np.median(cot)) if cot else None


def cot_ratio(here: SelforgResult, open_loop: OpenLoop) -> float | None:
    """The operating point's median cost of transport over the open-loop tripod's (None without both)."""
    cot = median_cot(here)
    return cot / open_loop.cost_of_transport if cot is not None and open_loop.cost_of_transport else None


def cot_glue(here: SelforgResult, open_loop: OpenLoop) -> dict:
    """Speed, heading, straight share and median cost of transport at the operating point, against the
    open-loop tripod's speed, cost and largest tilt."""
    return {"ol_speed": (open_loop.speed_bl_s, ".2f"), "ol_cot": (open_loop.cost_of_transport, ".2f"),
            "cot": (median_cot(here), ".2f"), "cot_ratio": (cot_ratio(here, open_loop), ".2f"),
            "fall_tilt": (FALL_TILT_DEG, ".0f"), "straight": (here.straight_fraction(), ".0%"),
            "heading": (here.mean_heading_deg(), ".0f"), "speed": (here.aggregate["mean_speed_bl_s"], ".2f"),
            "ol_tilt": (open_loop.max_tilt_deg, ".0f")}


def error_curves(cells: dict) -> dict:
    """The mean contact-prediction error against alpha, per MI, from cells keyed (MI, alpha): MI ->
    (alphas, errors), each an array in the alphas' order."""
    out = {}
    for mi in dict.fromkeys(m for m, _ in cells):
        alphas = [a for m, a in cells if m == mi]
        out[mi] = (np.array(alphas), np.array([mean_error(cells[(mi, a)]) for a in alphas]))
    return out


def settled(adaptive: dict) -> dict:
    """Per MI: where the adaptive gain ends (mean over the seeds and legs) and its mean error."""
    return {mi: (float(r.alpha_final().mean()), mean_error(r)) for mi, r in adaptive.items()}


def middle_above(per_leg: SelforgResult) -> bool:
    """With one gain per leg: does each middle leg's gain (mean over the seeds) end above every other leg's?"""
    legs = per_leg.alpha_final().mean(axis=0)  # (6,) mean over seeds
    return bool(legs[[1, 4]].min() > legs[[0, 2, 3, 5]].max())


def gain_glue(per_leg: SelforgResult, curves: dict, settle: dict, budget: BudgetParams) -> dict:
    """The error-budget gain: the per-leg gains (middle legs against the others) and that cell's score;
    the MIs at which the error grows with alpha at every step of ``curves``; where each adaptive run
    settles (``settle``, :func:`settled`) and the sentence on how near the budget it ends."""
    legs = per_leg.alpha_final().mean(axis=0)
    rising = [mi for mi, (_, e) in curves.items() if np.all(np.diff(e) > 0)]
    return {"pl_middle": (legs[[1, 4]].mean(), ".3f"), "pl_others": (legs[[0, 2, 3, 5]].mean(), ".3f"),
            "pl_score": (score(per_leg), ".2f"), "rising": ", ".join(f"MI {mi:g}" for mi in rising) or "no MI",
            "settled": "; ".join(f"MI {mi:g}: α {a:.3f}, error {e:.3f}" for mi, (a, e) in settle.items()),
            "settle_verdict": settle_text(settle, budget)}


def pattern_glue(pattern: np.ndarray | None) -> dict:
    """The shared pattern (phase of each leg against LH, cycles) as text, its fore legs' offsets from the
    tripod template, and which antiphase pairs it keeps (:func:`~medaextra.experiments.emergence.antiphase_text`);
    "-" for the first two when no pattern is shared."""
    off = tripod_offsets(pattern)
    return {"fore_offset": "-" if off is None else f"{abs(off[0]):.2f} (RF) and {abs(off[3]):.2f} (LF)",
            "pattern": "-" if pattern is None else " ".join(f"{leg} {v:.2f}" for leg, v in zip(LEGS, pattern)),
            "antiphase": antiphase_text(pattern)}


def fore_legs_furthest(pattern: np.ndarray | None, tolerance: float = CLASS_DISTANCE_MAX) -> bool:
    """Is it the fore legs that keep a shared ``pattern`` from the tripod: a fore leg more than ``tolerance``
    (cycles) off its tripod phase, and both middle legs and RH nearer to theirs than the furthest fore leg?
    False when no pattern is shared."""
    off = tripod_offsets(pattern)
    if off is None:
        return False
    fore = max(abs(off[0]), abs(off[3]))
    return bool(fore > tolerance and max(abs(off[k]) for k in (1, 2, 4)) < fore)


def curve_cells(ratio: float) -> dict:
    """The fixed-gain cells of the error curves: each MI of ``CLASS_MIS`` x each alpha of the scan, at
    neighbour ratio ``ratio``, keyed ``(mi, alpha)``."""
    return {(mi, a): cell(alpha=a, ratio=ratio, mi=mi) for mi in CLASS_MIS for a in SCAN_ALPHAS}


def adaptive_table(fixed: dict, adaptive: dict, dual: SelforgResult, alpha: float, mi: float) -> pd.DataFrame:
    """The adaptive gains against the fixed gain ``alpha``: per MI of ``fixed`` (MI -> result) the fixed cell
    and the error-budget gain's (``adaptive``), then the thesis's dual-rate learner (``dual``, run at ``mi``),
    one :func:`~medaextra.experiments.emergence.adaptive_row` each."""
    rows = {}
    for m in fixed:
        rows[f"fixed alpha {alpha:g}, MI {m:g}"] = adaptive_row(fixed[m])
        rows[f"error-budget gain, MI {m:g}"] = adaptive_row(adaptive[m])
    rows[f"dual-rate learner (thesis), MI {mi:g}"] = adaptive_row(dual)
    return pd.DataFrame(rows).T


def adaptive_glue(adaptive: SelforgResult, dual: SelforgResult) -> dict:
    """The error-budget gain's (``adaptive``) and the dual-rate learner's (``dual``) share locked on the
    shared pattern at the operating point, the dual-rate learner's final gain (mean over seeds and legs) and
    the class target's share."""
    return {"ad_score": (score(adaptive), ".2f"), "dual_score": (score(dual), ".2f"),
            "dual_alpha": (float(dual.alpha_final().mean()), ".3f"), "class_pct": f"{TARGET_CLASS_SHARE:.0%}"}


def recovery_cycles(robust: dict) -> tuple[float | None, float | None]:
    """The median cycles to return after the knock of LF and to relock with RM disabled, on the measured
    footfalls of the robustness cells (:func:`~medaextra.experiments.emergence.robust_cells`); None where no
    seed did."""
    return (median_recovery(robust["knock LF half a cycle"], "returned_cycles"),
            median_recovery(robust["RM disabled"], "relocked_cycles"))


def targets_glue(targets: pd.DataFrame) -> dict:
    """How many of the targets (:func:`~medaextra.experiments.emergence.target_table`) are met, of how many,
    and which."""
    met = targets["met"].astype(bool)
    return {"n_met": (int(met.sum()), "d"), "n_targets": (len(met), "d"), "met_list": "; ".join(targets.index[met]) or "none"}


def clean_worst(here: SelforgResult) -> float:
    """The clean share of step cycles of the operating point's worst leg."""
    return min(here.footfall_summary()["clean_share"])


def share_low(result: SelforgResult) -> float:
    """The lower end of the 90 % Wilson interval of the share of seeds locked on the shared pattern."""
    n = len(result.seeds)
    return wilson_interval(round(score(result) * n), n)[0]


def closing_glue(scan: dict, best: tuple, here: SelforgResult, period_s: float) -> dict:
    """The closing comparison: how the scan's own-load rule alone (g = 0) scores against the scan's cell
    ``best`` of the operating point, on the same seeds (:func:`~medaextra.experiments.emergence.no_neighbour_text`);
    the operating point ``here``'s median convergence in seconds (cycles of ``period_s``; "-" when the median
    seed does not converge) and its worst leg's clean share."""
    conv = here.agreement("measured").median_convergence_cycles
    return {"g0_verdict": no_neighbour_text(scan, score(scan[best]), len(scan[best].seeds)),
            "conv_s": "-" if conv is None else f"{conv * period_s:.0f}", "clean_worst": (clean_worst(here), ".0%")}
