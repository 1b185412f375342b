"""Chapter 12's slow end: why no tetrapod forms there, and what a half-cycle partner target and a shorter
swing change.

Three cells at :data:`SLOW_MI` on the same seeds (:func:`slow_cells`): the winner (Cruse's rules), its
partners' excitation replaced by the half-cycle target
(:data:`medaextra.control.presets.PARTNERS_HALF_A_CYCLE`), and that with a :data:`SHORT_SWING_S` swing, so
that the commanded stance share reaches a wave's (a wave has a sixth of a cycle between lift-offs, so a leg
may swing for at most a sixth). A fourth cell runs the winner on softer joint springs
(:data:`SOFT_SPRING_NM_PER_RAD`), and :func:`softer_cell` the same body at the operating MI, where the
tripod should form. Each is read three ways (:func:`slow_table`): the reduced model's prediction (fitted
to one of its walks), the commanded events and the measured footfalls. Where a foot unloads before its
commanded lift-off, its measured phase is early (:func:`fore_lead`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from medaextra.analysis.gait import CLASS_DISTANCE_MAX, classify
from medaextra.analysis.phase_model import Prediction
from medaextra.analysis.stats import shares_separated
from medaextra.control.cpg import period
from medaextra.control.networks import network_for
from medaextra.experiments.coordination import fitted_cells, mechanism_cell, pattern_distance, phases_text, predictions
from medaextra.experiments.results import SelforgResult
from medaextra.experiments.selforg import Cell
from medaextra.experiments.targets import pattern_report, template_error
from medaextra.experiments.walk import walk
from medaextra.legs import LEGS
from medaextra.sim.physics import Actuation
from medaextra.workers import run_parallel

SLOW_MI: float = 0.04  # the slow end of chapter 12's sweep
SHORT_SWING_S: float = 0.12  # the book's choice: a stance share of about 0.85 at SLOW_MI, above a wave's 5/6
SOFT_SPRING_NM_PER_RAD: float = 80.0
"""The softer joint spring (N m/rad on the 18 kg scene; the body's is
:attr:`medaextra.sim.physics.Actuation.spring_nm_per_rad`), the book's choice from a scan of Cruse's rules at
:data:`SLOW_MI` on 12 seeds x 20 s: springs of 60, 70, 80 and 90 put 0.42, 0.50, 0.67 and 0.42 of the seeds in
the tetrapod class, 110, 140 and 200 at most 0.08 (each spring K: ``medaextra selforg --mechanism "Cruse's rules" --mi 0.04 --seeds 12
--seconds 20 --sim-set actuation.spring_nm_per_rad=K``)."""
WINNER, HALF, SHORT = "Cruse's rules", "partners half a cycle apart", f"the same, a {SHORT_SWING_S:g}-s swing"
SOFT = f"Cruse's rules, {SOFT_SPRING_NM_PER_RAD:g}-N m/rad joints"
FORE = [LEGS.index("RF"), LEGS.index("LF")]
SPRING_FIELD: str = "actuation.spring_nm_per_rad"
"""The SimParams field of the joint spring, N m/rad (``--sim-set`` spells it so)."""
SOFTER: tuple = ((SPRING_FIELD, SOFT_SPRING_NM_PER_RAD),)
"""The SimParams change of the softer body (on top of the mechanisms' compliant feet)."""



def slow_cells(seconds: float) -> dict[str, Cell]:
    """The four cells at :data:`SLOW_MI`, walks of ``seconds``, by their row name."""
    half = "Cruse, partners half a cycle apart"
    return {WINNER: mechanism_cell("Cruse's rules", mi=SLOW_MI, seconds=seconds),
            HALF: mechanism_cell(half, mi=SLOW_MI, seconds=seconds),
            SHORT: mechanism_cell(half, mi=SLOW_MI, seconds=seconds, overrides=(("swing_s", SHORT_SWING_S),)),
            SOFT: softer_cell(SLOW_MI, seconds)}


def on_springs(mi: float, seconds: float, spring: float) -> Cell:
    """The winner (the mechanism "Cruse's rules") at MI ``mi`` on walks of ``seconds``, its joint spring
    ``spring`` N m/rad (:data:`SPRING_FIELD`), every other setting the mechanism's."""
    return mechanism_cell("Cruse's rules", mi=mi, seconds=seconds, sim_overrides=((SPRING_FIELD, spring),))


def softer_cell(mi: float, seconds: float) -> Cell:
    """The winner on the softer joints (:data:`SOFTER`) at MI ``mi``: :data:`SOFT` at :data:`SLOW_MI`, and at the
    operating MI what the softer body does where the tripod should form."""
    return on_springs(mi, seconds, SOFT_SPRING_NM_PER_RAD)


def unloaded_in_stance(cell: Cell, seed: int, onset_s: float = 3.0) -> np.ndarray:
    """Per leg, the share of the control ticks of its commanded stance (step phase below the network's
    stance share) after ``onset_s`` in which its foot is measured out of contact (raw contact: the force
    at or below the threshold, before any debouncing), on one walk of ``cell`` with ``seed``. Shape (6,)."""
    params = cell.controller_params()
    trace = walk(params, seconds=cell.seconds, seed=seed, sim=cell.sim_params())
    network = network_for(params)
    counted = network.in_stance(trace.signals["cpg"]) & (trace.t > onset_s)[:, None]
    return (counted & ~np.asarray(trace.contact, bool)).sum(axis=0) / counted.sum(axis=0)


def _unloaded_item(item: tuple) -> np.ndarray:
    return unloaded_in_stance(*item)


def unloaded(seconds: float, seeds=(1, 2, 3), jobs: int | None = None) -> dict:
    """:func:`unloaded_in_stance` of the winner and of the softer cell (:func:`slow_cells` of ``seconds``),
    each the mean over ``seeds``, on ``jobs`` worker processes: ``{WINNER: (6,), SOFT: (6,)}``."""
    cells = slow_cells(seconds)
    items = [(cells[k], seed) for k in (WINNER, SOFT) for seed in seeds]
    shares = np.array(run_parallel(_unloaded_item, items, jobs=jobs)).reshape(2, len(seeds), 6)
    return {WINNER: shares[0].mean(axis=0), SOFT: shares[1].mean(axis=0)}


def softer_trade(table: pd.DataFrame, off: dict, soft_fast: dict, stiff_fast: dict, n_seeds: int) -> dict:
    """What the softer joints trade, from :func:`slow_table`, :func:`unloaded` ``off`` and two rows of the
    mechanism table at the operating MI (``soft_fast``: :func:`softer_cell`'s; ``stiff_fast``: the winner's
    on the body's joints), each a dict with ``class`` and ``in class``. Returns ``slow_soft``, ``slow_stiff``
    (the share of seeds in the tetrapod class at the slow end, softer and body's joints), ``fast_soft``,
    ``fast_stiff`` (in the tripod class at the operating MI), ``slow_gain`` and ``fast_loss`` (the softer
    body's share above, resp. below, the other's by more than chance over ``n_seeds`` seeds),
    ``unloaded_soft``, ``unloaded_stiff`` (the mean over legs of ``off``) and ``tetrapod`` (the softer
    cell's measured majority class is the tetrapod)."""
    def share(row, cls):
        return float(row["in class"]) if row["class"] == cls else 0.0

    slow = {"soft": share(table.loc[SOFT], "tetrapod"), "stiff": share(table.loc[WINNER], "tetrapod")}
    fast = {"soft": share(soft_fast, "tripod"), "stiff": share(stiff_fast, "tripod")}
    return {"tetrapod": table.loc[SOFT, "class"] == "tetrapod",
            "slow_gain": shares_separated(slow["stiff"], n_seeds, slow["soft"], n_seeds),
            "fast_loss": shares_separated(fast["soft"], n_seeds, fast["stiff"], n_seeds),
            "slow_soft": slow["soft"], "slow_stiff": slow["stiff"], "fast_soft": fast["soft"], "fast_stiff": fast["stiff"],
            "unloaded_soft": float(np.mean(off[SOFT])), "unloaded_stiff": float(np.mean(off[WINNER]))}


def soft_glue(table: pd.DataFrame, trade: dict, target: float) -> dict:
    """What chapter 12's softer-joints paragraph names, for :func:`medaextra.notebook.glue_all`: the springs, the
    :func:`softer_trade` shares with their verdicts, the softer cell's distance from the nearest template and
    the model's (``soft_model_verdict``: within 0.1 cycle, :func:`model_within`, or a miss), and a sentence on
    the class-share ``target``: met, or missed by how much."""
    verdict = {True: "by more than chance", False: "a difference the seeds do not tell from chance"}
    soft = table.loc[SOFT]
    return {"soft_spring": (SOFT_SPRING_NM_PER_RAD, "g"), "stiff_spring": (Actuation().spring_nm_per_rad, "g"),
            **{f"soft_{k}": _shown(trade[k]) for k in ("slow_soft", "slow_stiff", "fast_soft", "fast_stiff",
                                                         "unloaded_soft", "unloaded_stiff")},
            "soft_slow_verdict": (verdict[trade["slow_gain"]], None), "soft_fast_verdict": (verdict[trade["fast_loss"]], None),
            "soft_d": _shown(soft["to nearest template [cycles]"]), "soft_model_class": (soft["model: class"], None),
            "soft_model_basin": _shown(soft["model: main basin"]), "soft_model_d": _shown(soft["model to body [cycles]"]),
            "soft_model_verdict": ("within the 0.1 cycle the book asks of it" if model_within(table, (SOFT,))
                                   else "farther than the 0.1 cycle the book asks of it, a miss", None),
            "soft_target": (f"The target, {target:g} of the seeds, is " + (
                "met" if trade["slow_soft"] >= target else f"missed by {target - trade['slow_soft']:.2f}"), None)}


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
