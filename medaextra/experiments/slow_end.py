"""Chapter 12's slow end: why no tetrapod forms there, and what a half-cycle partner target and a shorter
swing change.

Three cells at :data:`SLOW_MI` on the same seeds (:func:`slow_cells`): the winner (Cruse's rules), its
partners' excitation replaced by the half-cycle target
(:data:`medaextra.control.presets.PARTNERS_HALF_A_CYCLE`), and that with a :data:`SHORT_SWING_S` swing, so
that the commanded stance share reaches a wave's (a wave has a sixth of a cycle between lift-offs, so a leg
may swing for at most a sixth). Each is read three ways (:func:`slow_table`): the reduced model's prediction
(fitted to one of its walks), the commanded events and the measured footfalls. Where a foot unloads before
its commanded lift-off, its measured phase is early (:func:`fore_lead`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from medaextra.analysis.gait import CLASS_DISTANCE_MAX, classify
from medaextra.analysis.phase_model import Prediction
from medaextra.analysis.stats import shares_separated
from medaextra.control.cpg import period
from medaextra.experiments.coordination import fitted_cells, mechanism_cell, pattern_distance, phases_text, predictions
from medaextra.experiments.results import SelforgResult
from medaextra.experiments.selforg import Cell
from medaextra.experiments.targets import pattern_report, template_error
from medaextra.legs import LEGS

SLOW_MI: float = 0.04  # the slow end of chapter 12's sweep
SHORT_SWING_S: float = 0.12  # the book's choice: a stance share of about 0.85 at SLOW_MI, above a wave's 5/6
WINNER, HALF, SHORT = "Cruse's rules", "partners half a cycle apart", f"the same, a {SHORT_SWING_S:g}-s swing"
FORE = [LEGS.index("RF"), LEGS.index("LF")]


def slow_cells(seconds: float) -> dict[str, Cell]:
    """The three cells at :data:`SLOW_MI`, walks of ``seconds``, by their row name."""
    half = "Cruse, partners half a cycle apart"
    return {WINNER: mechanism_cell("Cruse's rules", mi=SLOW_MI, seconds=seconds),
            HALF: mechanism_cell(half, mi=SLOW_MI, seconds=seconds),
            SHORT: mechanism_cell(half, mi=SLOW_MI, seconds=seconds, overrides=(("swing_s", SHORT_SWING_S),))}


def slow_end(runner, n_starts: int, jobs: int | None = None) -> tuple[dict, dict, pd.DataFrame]:
    """The three cells run by ``runner`` (a :class:`medaextra.experiments.study.Runner`: its seeds and walk
    length), the reduced model of each fitted to its walk of seed 1 and run from ``n_starts`` random starts,
    and :func:`slow_table`: ``(results, predictions, table)``, each by row name."""
    cells = slow_cells(runner.seconds)
    results = runner.many(cells)
    predicted = predictions(fitted_cells(cells, jobs=jobs), n_starts, jobs=jobs)
    return results, predicted, slow_table(predicted, results)


def swing_share(result: SelforgResult) -> float:
    """The commanded swing's share of the step cycle of ``result``'s cell (swing time over the CPG period)."""
    params = result.params.controller_params()
    return params.swing_s / (period(params.mi) * result.params.sim_params().control_dt_s)


def ripple(result: SelforgResult) -> dict:
    """:func:`~medaextra.experiments.targets.pattern_report` of the measured shared pattern of ``result``
    against the tetrapod, with ``swing`` (:func:`swing_share`) and ``beyond_swing``: how far each ipsilateral
    lag exceeds the swing share, cycles (None for no pattern)."""
    report, swing = pattern_report(result.cluster_mean("measured")), swing_share(result)
    lags = report["lags"]
    return {**report, "swing": swing, "beyond_swing": None if lags is None else [x - swing for x in lags]}


def model_wave(prediction: Prediction, tolerance: float = 0.05) -> bool:
    """Whether the model's main basin is a wave within ``tolerance`` cycle of its template, holding most starts."""
    return (prediction.pattern is not None and prediction.basin > 0.5
            and _class_of(prediction.pattern) == "wave" and template_error(prediction.pattern, "wave") < tolerance)


def commanded_only(row: pd.Series, lead: float = 0.25) -> bool:
    """Whether a :func:`slow_row` has most seeds' commanded events in the wave class but fewer than half of
    its measured footfalls in a class, with a fore leg unloading more than ``lead`` cycle early."""
    early = row["fore leg early [cycles]"]
    return (row["commanded: class"] == "wave" and row["commanded: in class"] >= 0.5 > row["in class"]
            and early is not None and early > lead)


def is_ripple(report: dict, tolerance: float = 0.05, below: float = 0.02, above: float = 0.1) -> bool:
    """Whether a :func:`ripple` report has the partners within ``tolerance`` cycle of half a cycle apart and
    ipsilateral neighbours a swing apart or a little more: every lag between ``below`` cycle less and
    ``above`` more than the swing share (rule 1 keeps a leg down until the leg behind has landed)."""
    return (report["contralateral"] is not None and report["contralateral"] < tolerance
            and all(-below <= x <= above for x in report["beyond_swing"]))


def unclassified(row: pd.Series) -> bool:
    """Whether a :func:`slow_row`'s seeds lie, in the median, farther from every template than the class bound."""
    d = row["to nearest template [cycles]"]
    return d is not None and np.isfinite(d) and d > CLASS_DISTANCE_MAX


def model_within(table: pd.DataFrame, keys, tolerance: float = 0.1) -> bool:
    """Whether the model's pattern lies within ``tolerance`` cycle of the body's for every row of ``keys``."""
    d = [table.loc[k, "model to body [cycles]"] for k in keys]
    return all(x is not None and np.isfinite(x) and x <= tolerance for x in d)


def fore_lead(result: SelforgResult) -> float | None:
    """How much earlier (cycles) the measured footfalls put a fore leg's lift-off than its commanded event:
    per seed the larger of the two fore legs' leads, the median over the seeds with both patterns."""
    leads = []
    for s in result.seeds:
        measured, commanded = s.view("measured").pattern, s.view("commanded").pattern
        if measured is not None and commanded is not None:
            lead = np.mod(np.asarray(commanded) - np.asarray(measured) + 0.5, 1.0) - 0.5
            leads.append(float(np.max(lead[FORE])))
    return float(np.median(leads)) if leads else None


def _class_of(pattern) -> str:
    return "-" if pattern is None else classify(pattern)[0]


def slow_row(prediction: Prediction, result: SelforgResult) -> dict:
    """One cell read three ways: the model's main basin and its class; the commanded events' and the measured
    footfalls' lock, majority class, its share and the median over the seeds of each seed's distance from
    its nearest template; the measured shared pattern and its distance from the model's; the fore legs'
    lead (:func:`fore_lead`)."""
    measured, commanded = result.agreement("measured"), result.agreement("commanded")
    shared = result.cluster_mean("measured")
    return {"model: main basin": prediction.basin, "model: class": _class_of(prediction.pattern),
            "model: pattern": phases_text(prediction.pattern),
            "commanded: locked": commanded.fraction_locked, "commanded: class": commanded.majority_class or "-",
            "commanded: in class": commanded.majority_fraction,
            "commanded: to nearest template [cycles]": result.median_class_distance("commanded"),
            "locked": measured.fraction_locked, "shared pattern": measured.cluster_fraction,
            "class": measured.majority_class or "-", "in class": measured.majority_fraction,
            "to nearest template [cycles]": result.median_class_distance("measured"), "pattern": phases_text(shared),
            "model to body [cycles]": pattern_distance(prediction.pattern, shared),
            "fore leg early [cycles]": fore_lead(result)}


def slow_table(predicted: dict, results: dict) -> pd.DataFrame:
    """:func:`slow_row` of each key of ``results`` (name -> result) with the prediction of the same key."""
    return pd.DataFrame({key: slow_row(predicted[key], r) for key, r in results.items()}).T


def _shown(value, fmt: str = ".2f") -> tuple:
    """``(value, fmt)`` for :func:`medaextra.notebook.glue`, or ``("-", None)`` for a value that is missing."""
    return ("-", None) if value is None or (isinstance(value, float) and not np.isfinite(value)) else (value, fmt)


def slow_glue(table: pd.DataFrame, predicted: dict, half: dict, n_seeds: int, seconds: float) -> dict:
    """What chapter 12's slow-end prose names, for :func:`medaextra.notebook.glue_all` (``half``: the
    :func:`ripple` of the half-cycle cell; ``slow_lock_verdict``: whether it locks more of the ``n_seeds`` seeds
    than the winner by more than chance, :func:`medaextra.analysis.stats.shares_separated`)."""
    apart = shares_separated(table.loc[WINNER, "locked"], n_seeds, table.loc[HALF, "locked"], n_seeds)
    return {
        "slow_mi": (SLOW_MI, "g"), "short_swing": (SHORT_SWING_S, "g"), "slow_seconds": (seconds, ".0f"),
        "slow_lock_verdict": ("by more than chance" if apart else f"a difference {n_seeds} seeds do not tell from chance", None),
        "slow_winner_locked": _shown(table.loc[WINNER, "locked"]), "slow_half_locked": _shown(table.loc[HALF, "locked"]),
        "slow_half_basin": _shown(table.loc[HALF, "model: main basin"]),
        "slow_half_contra": _shown(half["contralateral"]), "slow_swing": _shown(half["swing"]),
        "slow_half_lags": (", ".join(f"{x:.2f}" for x in half["lags"] or []) or "-", None),
        "slow_half_model_d": _shown(table.loc[HALF, "model to body [cycles]"]),
        "wave_basin": _shown(table.loc[SHORT, "model: main basin"]),
        "wave_model_d": _shown(template_error(predicted[SHORT].pattern, "wave")),
        "wave_commanded": _shown(table.loc[SHORT, "commanded: in class"]),
        "wave_commanded_d": _shown(table.loc[SHORT, "commanded: to nearest template [cycles]"]),
        "wave_commanded_class": (table.loc[SHORT, "commanded: class"], None),
        "wave_measured": _shown(table.loc[SHORT, "in class"]),
        "wave_measured_d": _shown(table.loc[SHORT, "to nearest template [cycles]"]),
        "wave_fore_lead": _shown(table.loc[SHORT, "fore leg early [cycles]"]),
    }
