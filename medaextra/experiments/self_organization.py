"""Chapter 9: does a gait self-organize from own-load feedback? What the chapter glues, cell group by
cell group: its settings, the main cells' agreement, the alpha scan, the ablation, the neighbour-term
grid (and whether its best cell is ahead by more than chance), the longer runs, the
learner's lag, the recovery cells, the foot contacts, the step toward coordination (Tegotae) and the
summary over every cell.

Each ``*_glue`` function returns ``{name: (value, format)}`` (or ``{name: text}``) for
:func:`medaextra.notebook.glue_all`; the functions take ``{name: SelforgResult}`` dicts, as
:mod:`medaextra.experiments.study` does. The chapter keeps its claims; the numbers they test come from
here or from the tables of :mod:`~medaextra.experiments.study`. The cells themselves (what each experiment
changes on the base cell) are :mod:`medaextra.experiments.selforg_cells`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from medaextra.analysis import stats
from medaextra.analysis.footfalls import CLEAN_SWING_S
from medaextra.analysis.gait import CLASS_DISTANCE_MAX, LockCriterion
from medaextra.body.masses import mass_model
from medaextra.body.trajectories import JointTrajectory
from medaextra.control.controller import ControllerParams
from medaextra.control.feedback import hold_point
from medaextra.control.presets import SOFT_FOOT_DAMPING_N_S_M, SOFT_FOOT_STIFFNESS_N_M
from medaextra.experiments.results import CLEAN_TARGET, SelforgResult
from medaextra.experiments import study
from medaextra.experiments.selforg import Cell
from medaextra.legs import LEGS
from medaextra.sim.trace import Trace

FORE: tuple[int, ...] = (0, 3)
"""The fore legs' indices in LEGS order (RF, LF); the other four are mid and hind."""


def settings_glue(p: ControllerParams, base: Cell, strokes: JointTrajectory, n_seeds: int, seconds: float,
                  long_s: float, fixed_alpha: float) -> dict:
    """The chapter's settings: seeds and lengths, the preset's gain, MI, stance share, stride (m), joint
    spring (N m/rad) and damper, hold point (deg) and lead, the gate's timeout (s) and foot descent (m/s,
    at most cm), the lock criterion, the class bound and the footfall reading (threshold N, shortest
    swing and stance ms)."""
    actuation, ff, lock = base.sim_params().actuation, base.footfalls, LockCriterion()
    return {"n_seeds": (n_seeds, "d"), "seconds": (seconds, ".0f"), "long_seconds": (long_s, ".0f"),
            "alpha_fixed": (fixed_alpha, "g"), "mi": (p.mi, "g"), "duty": (strokes.duty_factor.mean(), ".2f"),
            "stride_m": (np.ptp(strokes.feet[strokes.stance[:, 0], 0, 0]), ".2f"),
            "spring": (actuation.spring_nm_per_rad, "g"), "damper": (actuation.damper_nm, "g"),
            "hold_deg": (hold_point(0.2), ".0f"), "hold_lead": (p.hold_lead, "g"), "gate_timeout": (p.gate.timeout_s, "g"),
            "descent": (p.gate.descent_m_s, "g"), "descent_max_cm": (p.gate.descent_max_m * 100, "g"),
            "window": (lock.window, "d"), "std_max": (lock.std_max_rad, "g"), "cv_max": f"{lock.cv_max * 100:g} %",
            "class_max": (CLASS_DISTANCE_MAX, "g"),
            "ff_threshold_n": (ff.threshold_fraction * mass_model("thesis").weight_n(), ".0f"),
            "ff_swing_ms": (ff.min_swing_s * 1e3, ".0f"), "ff_stance_ms": (ff.min_stance_s * 1e3, ".0f")}


def mean_clean(clean: pd.DataFrame) -> pd.Series:
    """Each row's share of clean step cycles (one swing per cycle), the mean over the six legs, from a
    :func:`medaextra.experiments.study.footfall_table`."""
    return clean[[f"clean {leg}" for leg in LEGS]].mean(axis=1)


def fore_clean_gap(result: SelforgResult) -> list[float]:
    """Per seed: the mid and hind legs' mean share of clean cycles minus the fore legs' (positive: the fore
    legs step less cleanly); seeds without a share for every leg are left out."""
    others = [k for k in range(6) if k not in FORE]
    return [float(np.mean([s.clean_share[k] for k in others]) - np.mean([s.clean_share[k] for k in FORE]))
            for s in result.seeds if s.clean_share is not None and None not in s.clean_share]


def feet_glue(feet: dict[str, SelforgResult], clean: pd.DataFrame, rigid: str, soft: str, rigid0: str,
              soft0: str) -> dict:
    """The foot-contact comparison: the compliant feet's settings and sinking under a sixth of the
    weight (mm), the clean shares of the four cells (``rigid``/``soft`` at the chapter's gain, ``rigid0``/
    ``soft0`` at alpha 0; ``clean`` is their footfall table), the worst leg, the best cell, the fore legs'
    stance shortfall, the locked shares, and the fore legs' clean gap over the seeds with its 90 %
    interval and the sentence it allows."""
    means = mean_clean(clean)
    best = clean["clean, worst leg"].idxmax()
    gap = fore_clean_gap(feet[rigid])
    lo, hi = stats.bootstrap_interval(gap)
    verdict = ("the fore legs step less cleanly than the mid and hind legs" if lo > 0 else "the fore legs step more "
               "cleanly than the mid and hind legs" if hi < 0 else "neither the fore legs nor the others step cleaner")
    return {"clean_ms": (CLEAN_SWING_S * 1e3, ".0f"), "soft_k": (SOFT_FOOT_STIFFNESS_N_M, ".0f"),
            "soft_d": (SOFT_FOOT_DAMPING_N_S_M, ".0f"), "clean_target": (CLEAN_TARGET, ".0%"),
            "soft_sink_mm": (mass_model("thesis").weight_n() / 6 / SOFT_FOOT_STIFFNESS_N_M * 1e3, ".1f"),
            "clean_rigid": (means[rigid], ".0%"), "clean_soft": (means[soft], ".0%"),
            "clean_rigid0": (means[rigid0], ".0%"), "clean_soft0": (means[soft0], ".0%"),
            "worst_fixed": clean.loc[rigid, "worst leg"], "worst_fixed_share": (clean.loc[rigid, "clean, worst leg"], ".0%"),
            "best_feet": best, "best_feet_worst": (clean.loc[best, "clean, worst leg"], ".0%"),
            "best_feet_verdict": "meets" if clean.loc[best, "clean, worst leg"] >= CLEAN_TARGET else "falls short of",
            "fore_duty_rigid": (-clean.loc[rigid, "duty error, fore legs"], ".2f"),
            "fore_duty_soft": (-clean.loc[soft, "duty error, fore legs"], ".2f"),
            "soft_ff_locked": (feet[soft].agreement().fraction_locked, ".0%"),
            "rigid_ff_locked": (feet[rigid].agreement().fraction_locked, ".0%"),
            "fore_clean_gap": f"{np.median(gap):.2f} (90 % interval {lo:.2f}–{hi:.2f})", "fore_clean_verdict": verdict}


def toward_glue(tg: SelforgResult, control: SelforgResult, p: ControllerParams, swing_s: float, gain: float) -> dict:
    """The step toward coordination: the Tegotae cell ``tg`` (neighbour gain ``gain``, a fixed ``swing_s``-s
    swing; ``p`` the preset) against its uncoupled ``control``: the commanded stance share at MI
    0.05/0.1/0.15, the neighbour weights, cluster and locked shares, speed, heading, straight share after
    the feedback onset, pattern, template distance, stance share, the worst leg's clean share, and whether the two
    cluster shares differ by more than chance. (With a fixed swing the commanded stance share, 1 - swing /
    period, falls with MI by construction: glued, not claimed.)"""
    pattern = tg.cluster_mean()
    n = len(tg.seeds)
    apart = stats.shares_separated(control.agreement().cluster_fraction, len(control.seeds),
                                   tg.agreement().cluster_fraction, n)
    duties = [replace(p, mi=mi, swing_s=swing_s).stance_duty for mi in (0.05, 0.10, 0.15)]
    return {"swing_s": (swing_s, "g"), "duty_by_mi": ", ".join(f"{d:.2f}" for d in duties), "tg_gain": (gain, "g"),
            "tg_weights": ", ".join(f"{w:g}" for w in (p.feedback.anterior_weight, p.feedback.posterior_weight,
                                                        p.feedback.contralateral_weight)),
            "tg_cluster": (tg.agreement().cluster_fraction, ".0%"), "ctl_cluster": (control.agreement().cluster_fraction, ".0%"),
            "tg_locked": (tg.locked_in_cluster(), ".0%"), "tg_speed": (tg.aggregate["mean_speed_bl_s"], ".2f"),
            "tg_heading": (tg.mean_heading_deg(), ".0f"), "tg_straight": (tg.straight_fraction(), ".0%"),
            "tg_pattern": "-" if pattern is None else " ".join(f"{v:.2f}" for v in pattern),
            "tg_distance": (tg.median_class_distance(), ".2f"),
            "tg_duty": (np.mean([s.commanded_duty_factor for s in tg.seeds]), ".2f"),
            "tg_clean_worst": (study.footfall_table({"tg": tg}).loc["tg", "clean, worst leg"], ".0%"),
            "tg_verdict": f"more than without coupling by more than chance over {n} seeds" if apart
            else f"a difference that {n} seeds do not tell from chance"}


def summary_glue(groups: dict[str, dict[str, SelforgResult]], recovery: dict[str, SelforgResult], fixed: str,
                 best_neighbour: SelforgResult, tripod: Trace) -> dict:
    """What the chapter concludes over all its cells: ``groups`` (name -> cells; ``"main"`` holds the
    ``fixed`` and ``"adaptive"`` cells; names starting ``neighbour`` or ``grid`` carry a neighbour term,
    ``best_neighbour`` is the best of them) with feedback (alpha != 0) are the candidates of
    :func:`~medaextra.experiments.study.emergence`; the decoupled ones' best locked and shared shares; the
    falls of every cell and of ``recovery``; speed, heading, straight share and cost of transport at the
    chapter's gains; and the open-loop ``tripod`` walk's cost and speed for comparison."""
    main = groups["main"]
    candidates = {f"{g}: {k}": v for g, cells in groups.items() for k, v in cells.items() if v.params.alpha != 0}
    em = study.emergence(candidates)
    decoupled = {k: v for k, v in candidates.items() if not k.startswith(("neighbour", "grid"))}
    dec_locked, dec_shared = study.best_by(decoupled, study.locked_on_shared), study.best_by(decoupled, study.shared_share)
    best_locked, best_shared = decoupled[dec_locked].locked_in_cluster(), decoupled[dec_shared].agreement().cluster_fraction
    cot = {k: np.nanmean([s.cost_of_transport or np.nan for s in main[k].seeds]) for k in (fixed, "adaptive")}
    falls = sum(c.aggregate["falls"] for g in (*groups.values(), recovery) for c in g.values())
    neighbour = ("A signal between legs does the most." if best_neighbour.locked_in_cluster() > best_locked else
                 "A signal between legs makes the seeds agree, but not lock."
                 if best_neighbour.agreement().cluster_fraction > best_shared else
                 "A signal between legs does no better than the decoupled cells.")
    return {"best_ff_class": (em.measured_class[1], ".0%"), "best_ff_class_cell": em.measured_class[0] or "no cell above 0",
            "best_cmd_class": (em.commanded_class[1], ".0%"), "best_ff_locked": (em.measured_locked[1], ".0%"),
            "best_ff_locked_cell": em.measured_locked[0] or "no cell above 0",
            "best_ff_locked_match": f"most of them {em.measured_locked_class}" if em.measured_locked_class
            else "on patterns that match no template",
            "fastest_conv": f"{em.fastest[1]:.0f} cycles ({em.fastest[0]})" if em.fastest[0]
            else "none: no cell locks on its footfalls",
            "n_fast_cells": (em.fast_cells, "d"), "n_cells": (em.n_cells, "d"), "best_straight": (em.straightest[1], ".0%"),
            "best_straight_cell": em.straightest[0], "falls_total": (falls, "d"),
            "fixed_speed": (main[fixed].aggregate["mean_speed_bl_s"], ".2f"),
            "fixed_heading": (main[fixed].mean_heading_deg(), ".0f"),
            "fixed_straight": (main[fixed].straight_fraction(), ".0%"),
            "emerged_verdict": "is" if em.met else "is not",
            "emerged_conclusion": "is demonstrated by the best cell" if em.met else "is not demonstrated here",
            "neighbour_heading": neighbour, "best_decoupled_locked": f"{best_locked:.0%} ({dec_locked})",
            "best_decoupled_shared": f"{best_shared:.0%} ({dec_shared})", "cot_fixed": (cot[fixed], ".2f"),
            "cot_adaptive": (cot["adaptive"], ".2f"), "cot_tripod": (tripod.cost_of_transport, ".2f"),
            "tripod_speed": (tripod.speed_bl_s, ".2f")}


def pooled_locked(main: dict[str, SelforgResult]) -> tuple[float, float, int]:
    """The share of runs locked on the commanded events and on the footfalls, pooled over the cells'
    seeds, and the number of runs."""
    n = sum(len(r.seeds) for r in main.values())
    cmd = sum(r.agreement("commanded").fraction_locked * len(r.seeds) for r in main.values()) / n
    ff = sum(r.agreement("measured").fraction_locked * len(r.seeds) for r in main.values()) / n
    return cmd, ff, n


def agreement_glue(main: dict[str, SelforgResult], fixed: str) -> dict:
    """The main cells (``"alpha = 0"``, ``fixed``, ``"adaptive"``): locked and cluster shares on the
    commanded events and on the footfalls, what feedback does to the share of steady seeds, and the
    pooled locked shares with whether their gap exceeds chance."""
    out = {}
    for key, name in (("control", "alpha = 0"), ("fixed", fixed), ("adaptive", "adaptive")):
        cmd, ff = main[name].agreement("commanded"), main[name].agreement("measured")
        out |= {f"cmd_locked_{key}": (cmd.fraction_locked, ".0%"), f"cmd_cluster_{key}": (cmd.cluster_fraction, ".0%"),
                f"ff_locked_{key}": (ff.fraction_locked, ".0%"), f"ff_cluster_{key}": (ff.cluster_fraction, ".0%")}
    with_feedback, without = main[fixed].agreement().fraction_locked, main["alpha = 0"].agreement().fraction_locked
    cmd_all, ff_all, n_all = pooled_locked(main)
    return out | {
        "feedback_verdict": "makes the footfall pattern less steady" if with_feedback < without else
        "makes the footfall pattern steadier" if with_feedback > without else "leaves the share of steady seeds unchanged",
        "cmd_locked_all": (cmd_all, ".0%"), "ff_locked_all": (ff_all, ".0%"), "n_all": (n_all, "d"),
        "overstate_verdict": "a gap wider than chance" if stats.shares_separated(ff_all, n_all, cmd_all, n_all)
        else f"a gap that {n_all} runs do not tell from chance"}


def rank_text(cells: dict, key, measure=study.locked_on_shared) -> str:
    """Whether cell ``key`` (the highest by ``measure``, a share of seeds) beats every other cell of
    ``cells`` by more than chance (90 % Wilson intervals apart), as a phrase for the prose; otherwise it
    is among the best, not the best, and the phrase says how many are within chance of it."""
    n, top = len(cells[key].seeds), measure(cells[key])
    close = [k for k in cells if k != key and not stats.shares_separated(measure(cells[k]), len(cells[k].seeds), top, n)]
    if not close:
        return f"ahead of every other cell by more than chance over {n} seeds"
    return (f"the highest-scoring, but {len(close)} of the other {len(cells) - 1} cells are within chance of it over "
            f"{n} seeds: among the best, not the best")


def neighbour_glue(grid: dict, key: tuple[float, float]) -> dict:
    """The neighbour term's grid (``(alpha, g)`` -> result) and its best cell ``key``: how far ahead it is
    (:func:`rank_text`), its cluster and locked shares, pattern, speed, convergence, classes, heading, and
    whether it meets the emergence share."""
    best = grid[key]
    agr, row = best.agreement(), best.row()
    classes = [s.measured.gait_class for s in best.seeds if s.seed in agr.cluster_seeds]
    return {"nb_best_alpha": (key[0], "g"), "nb_best_g": (key[1], "g"), "nb_best_rank": rank_text(grid, key),
            "nb_best_cluster": (agr.cluster_fraction, ".0%"),
            "nb_best_locked_cluster": (best.locked_in_cluster(), ".0%"),
            "nb_best_cmd_locked_cluster": (best.locked_in_cluster("commanded"), ".0%"),
            "nb_best_mean": row["measured: cluster mean (RF RM RH LF LM)"], "nb_best_speed": (row["speed [BL/s]"], ".2f"),
            "nb_best_conv": "so none has a convergence time" if agr.median_convergence_cycles is None
            else f"after a median of {agr.median_convergence_cycles:.0f} cycles",
            "nb_best_classes": ", ".join(f"{classes.count(c)} {c}" for c in sorted(set(classes))) or "-",
            "nb_best_heading": (row["mean |heading change| [deg]"], ".0f"),
            "nb_meets": "meets" if best.locked_in_cluster() >= study.EMERGENCE_SHARE else "falls short of"}


def lag_glue(lag: pd.DataFrame) -> dict:
    """The learner's error (:func:`~medaextra.experiments.study.error_table`): the adaptive cell's best
    shift (ticks), the share it removes, the error rate, the mismatch per cycle over the cells, and
    whether most of the error is a timing lag (the shift removes more than half), with what follows."""
    removed, per_cycle = float(lag.loc["adaptive", "removed by the shift"]), lag["mismatch per cycle [ticks]"]
    is_lag = removed > 0.5
    return {"lag_ticks": (lag.loc["adaptive", "best shift [ticks]"], ".0f"), "lag_removed": (removed, ".0%"),
            "lag_rate": (lag.loc["adaptive", "error rate"], ".3f"),
            "mismatch_per_cycle": f"{per_cycle.min():.1f} to {per_cycle.max():.1f}",
            "mismatch_alpha": "about the same whatever α is" if per_cycle.max() < 1.5 * per_cycle.min() else "depending on α",
            "lag_verdict": "most of it is a timing lag" if is_lag else "it is not mainly a timing lag",
            "lag_conclusion": "An error of that kind measures the sensing delays, not the coordination of the legs, so a "
            "learner driven by it settles at an α set by the sensing rather than by the gait." if is_lag else "The "
            "learner's error then counts every disagreement between the smooth prediction and the measured contact, "
            "whatever causes it."}


RECOVERY_ROWS: dict[str, str] = {"knock": "knock LF", "amp": "disable RM", "nb_knock": "knock LF, neighbour term",
                                 "nb_amp": "disable RM, neighbour term"}
"""The recovery cells the chapter names, by glue prefix."""


def recovery_glue(table: pd.DataFrame, very_long_s: float) -> dict:
    """Each of :data:`RECOVERY_ROWS` of a :func:`~medaextra.experiments.study.recovery_table`: the shares
    that return and relock, the median cycles to return ("-" when none returns), the commanded events'
    return share; the path speed before and after RM is disabled; the neighbour-term runs' length (s)."""
    rows, out = table.to_dict("index"), {"very_long": (very_long_s, ".0f")}
    for key, name in RECOVERY_ROWS.items():
        r, back = rows[name], rows[name]["measured: median cycles to return"]
        out |= {f"{key}_returned": (r["measured: returned"], ".0%"), f"{key}_relocked": (r["measured: relocked"], ".0%"),
                f"{key}_cycles": "-" if back is None or back != back else f"{back:.0f}",
                f"{key}_cmd_returned": (r["commanded: returned"], ".0%")}
    return out | {f"amp_speed_{k}": (rows["disable RM"][f"path speed {k} [BL/s]"], ".2f") for k in ("before", "after")}


def ablation_glue(table: pd.DataFrame, base: str = "selforg") -> dict:
    """Which ablations (rows of a :func:`~medaextra.experiments.study.table`, ``base`` the full preset)
    lower or raise the commanded and the measured locking, and the slowest one's speed against the base."""
    speed = table["speed [BL/s]"]
    slowest = speed.drop(base).astype(float).idxmin()
    return {"abl_cmd_effect": study.effects(table["commanded: locked"], base, "commanded locking"),
            "abl_ff_effect": study.effects(table["measured: locked"], base, "measured footfall locking"),
            "abl_slowest": f"{slowest} ({speed[slowest]:.2f} against {speed[base]:.2f})"}


def scan_glue(scan: dict[str, SelforgResult]) -> dict:
    """The alpha scan: its best cell (locked footfalls, ties by the shared share) and its locked share, and
    the range of the locked shares on the commanded events and on the footfalls."""
    ff = {k: r.agreement("measured").fraction_locked for k, r in scan.items()}
    cmd = {k: r.agreement("commanded").fraction_locked for k, r in scan.items()}
    best = study.best_by(scan, study.locked_share, study.shared_share)
    return {"scan_best": best, "scan_best_locked": (ff[best], ".0%"),
            "scan_cmd_range": f"{min(cmd.values()):.0%} to {max(cmd.values()):.0%}",
            "scan_ff_range": f"{min(ff.values()):.0%} to {max(ff.values()):.0%}"}


def longer_glue(longer: dict[str, SelforgResult], fixed: str, fixed_alpha: float) -> dict:
    """The longer runs at the fixed gain and adaptive: locked and shared shares, and the range of the
    learnt alphas with the share of legs and seeds that end above ``fixed_alpha``."""
    out = {}
    for key, name in (("fixed", fixed), ("adaptive", "adaptive")):
        cmd, ff = longer[name].agreement("commanded"), longer[name].agreement("measured")
        out |= {f"long_{key}_ff_locked": (ff.fraction_locked, ".0%"), f"long_{key}_cmd_locked": (cmd.fraction_locked, ".0%"),
                f"long_{key}_ff_cluster": (ff.cluster_fraction, ".0%")}
    alpha = longer["adaptive"].alpha_final()
    return out | {"alpha_learnt_lo": (alpha.min(), ".3f"), "alpha_learnt_hi": (alpha.max(), ".3f"),
                  "alpha_learnt_above": ((alpha > fixed_alpha).mean(), ".0%")}


def feet_table(feet: dict[str, SelforgResult], clean: pd.DataFrame) -> pd.DataFrame:
    """The foot-contact cells' clean shares (``clean``, :func:`~medaextra.experiments.study.footfall_table`)
    beside their locked and shared shares and speed."""
    return pd.concat([clean, study.table(feet, columns=["measured: locked", "measured: cluster", "speed [BL/s]"])], axis=1)


PATTERN_COLUMNS: tuple[str, ...] = ("measured: cluster mean (RF RM RH LF LM)", "measured: median distance to nearest template")
"""The extra columns of a table that shows each cell's shared pattern and its distance to the templates."""

GRID_COLUMNS: list[str] = [
    "commanded: locked", "commanded: locked in the cluster", "measured: locked", "measured: cluster",
    "measured: locked in the cluster", "measured: median convergence [cycles]", "measured: cluster mean (RF RM RH LF LM)",
    "speed [BL/s]", "mean |heading change| [deg]"]
"""The columns of the neighbour-term grid's table."""


def grid_rows(grid: dict[tuple[float, float], SelforgResult]) -> dict[str, SelforgResult]:
    """The neighbour-term grid (``(alpha, g)`` -> result) keyed by row label ("alpha A, g G")."""
    return {f"alpha {a:g}, g {g:g}": r for (a, g), r in grid.items()}


def lift_offs_per_cycle(cells: dict[str, SelforgResult]) -> np.ndarray:
    """Every leg's measured lift-offs per commanded cycle, shape (n, 6): one row per seed of all ``cells`` together
    that has a count for every leg (the others left out)."""
    return np.array([s.measured.steps_per_cycle for r in cells.values() for s in r.seeds
                     if s.measured.steps_per_cycle and None not in s.measured.steps_per_cycle])


def class_names(cells: dict[str, SelforgResult]) -> str:
    """The majority gait classes any of ``cells`` reaches, on the footfalls or the commanded events, in
    alphabetical order ("none" if none)."""
    found = {c for r in cells.values() for c in (r.agreement().majority_class, r.agreement("commanded").majority_class) if c}
    return ", ".join(sorted(found)) or "none"


def unloading_glue(un: study.Unloading, cells: dict[str, SelforgResult]) -> dict:
    """The unloadings of one run (``un``, :func:`~medaextra.experiments.study.unloading`): the shares of short
    unloadings in stance and long ones in swing; and the lift-offs per cycle over the seeds of ``cells``
    (:func:`lift_offs_per_cycle`), their mean and range."""
    steps = lift_offs_per_cycle(cells)
    return {"stance_short": (un.stance_short, ".0%"), "swing_long": (un.swing_long, ".0%"),
            "steps_per_cycle": f"{steps.mean():.2f} (legs and seeds from {steps.min():.2f} to {steps.max():.2f})"}


def sensitivity_verdict(sens: pd.DataFrame, main: dict[str, SelforgResult], fixed: str) -> str:
    """Does the comparison of the main cells' footfall locking (whether the ``fixed`` cell locks fewer seeds
    than the alpha = 0 control) keep its direction for every footfall definition of ``sens``
    (:func:`~medaextra.experiments.study.sensitivity_table` of ``main``)?"""
    fewer = main[fixed].agreement("measured").fraction_locked < main["alpha = 0"].agreement("measured").fraction_locked
    kept = [(sens.loc[fixed, v] < sens.loc["alpha = 0", v]) == fewer for v in sens.columns]
    return "holds for every definition" if all(kept) else f"holds for {sum(kept)} of the {len(kept)} definitions"
