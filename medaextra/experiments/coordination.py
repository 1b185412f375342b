"""Coordination by design (chapter 12): the mechanisms on one body, where the CPG holds, the body's phase
response to load pulses, and the reduced model fitted to the body.

* :data:`MECHANISMS`: every coordination mechanism the chapter compares, as one :class:`Cell` change each
  on the ``emergent`` preset's body and seeds (:func:`mechanism_cell`).
* :func:`hold_places`: where a loaded SO(2) unit stops, in each leg's own step (share of stance).
* :func:`phase_response`: a leg's phase change after a load pulse on its own or a neighbour's foot,
  measured on the body at ``n_phases`` phases of the pulsed leg's step (one walk per pulse, against
  the same seed's walk without it).
* :func:`fitted_model`: the reduced model (:class:`medaextra.analysis.phase_model.PhaseModel`) of a
  mechanism, its period, stance shares and load shares read off a body walk.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from medaextra.analysis.gait import mirror_phases, phase_distance
from medaextra.analysis.phase_model import PhaseModel, Prediction, predict
from medaextra.control.cpg import CPGParams
from medaextra.control.feedback import hold_point
from medaextra.control.presets import MECHANISMS
from medaextra.control.networks import network_for
from medaextra.experiments.emergence import keeps_pattern
from medaextra.experiments.results import SelforgResult
from medaextra.experiments.selforg import Cell
from medaextra.experiments.targets import mean_duty, median_tcs
from medaextra.experiments.walk import PULSE_S, Perturbation, walk
from medaextra.legs import LEGS
from medaextra.validation import check_choice, check_int, invalid
from medaextra.workers import run_parallel

PHASE_MECHANISMS: tuple[str, ...] = tuple(name for name, (_, changes) in MECHANISMS.items()
                                         if dict(changes).get("coordination.rule", "none") != "none"
                                         or dict(changes).get("coordination.reset", False))
"""The mechanisms that act on the step phase (the reduced model covers these)."""


def mechanism_cell(name: str, mi: float | None = None, seconds: float = 30.0, **cell) -> Cell:
    """The :class:`Cell` of mechanism ``name`` (:data:`MECHANISMS`) at MI ``mi`` (None: the preset's)."""
    if name not in MECHANISMS:
        raise invalid("mechanism_cell", "name", name, ", ".join(f"'{n}'" for n in MECHANISMS))
    extra = tuple(cell.pop("overrides", ()))
    return Cell(preset="emergent", mi=mi, seconds=seconds, overrides=MECHANISMS[name][1] + extra, **cell)


def hold_places(params, drives=(0.05, 0.1, 0.15, 0.2, 0.3)) -> dict:
    """Where a unit under a constant drive stops, in each leg's own step.

    Parameters
    ----------
    params : ControllerParams
        Its MI and network.
    drives : tuple of float
        Constant drives ``alpha F_tilde``.

    Returns
    -------
    dict of drive -> array (6,) or None
        The hold's step phase as a share of the leg's stance (1: lift-off, the posterior extreme
        position; above 1: in swing), or None where the unit keeps cycling.
    """
    net = network_for(params)
    duty = net.duty_factor
    out = {}
    for d in drives:
        angle = hold_point(d, CPGParams(mi=params.mi))
        if angle is None:
            out[d] = None
            continue
        o = np.tile([np.cos(np.radians(angle)), np.sin(np.radians(angle))], (6, 1))
        out[d] = net.phase(o) / duty
    return out


def _walk_phases(cell: Cell, seed: int):
    """One walk of ``cell``: its controller parameters, network, trace and step phases (m, 6)."""
    cp = cell.controller_params()
    net = network_for(cp)
    rec = walk(cp, seconds=cell.seconds, seed=seed, sim=cell.sim_params())
    return cp, net, rec, step_phases(rec["cpg"], net)


def step_phases(cpg: np.ndarray, network) -> np.ndarray:
    """The step phase (m, 6), cycles, of a walk's CPG trace (m, 6, 2)."""
    return network.phase(np.asarray(cpg, float))


@dataclass(frozen=True)
class PhaseResponse:
    """Phase changes after load pulses on one leg.

    Attributes
    ----------
    leg : str
    pulse_phases : array, shape (K,)
        The pulsed leg's step phase at each pulse, cycles.
    receiver_phases : array, shape (K, 6)
        Every leg's step phase at the pulse.
    shift : array, shape (K, 6)
        Every leg's phase change one step period after the pulse, cycles (positive: ahead).
    drive_s : float
        The pulse's integral in the pulsed leg's normalised load x seconds.
    duty : float
        The pulsed leg's stance share (its swing is ``[duty, 1)``).
    """

    leg: str
    pulse_phases: np.ndarray
    receiver_phases: np.ndarray
    shift: np.ndarray
    drive_s: float
    duty: float

    def in_stance(self, receiver: str) -> np.ndarray:
        """The phase changes of ``receiver`` (K,) for pulses during the pulsed leg's stance."""
        return self.shift[self.pulse_phases < self.duty, LEGS.index(receiver)]


def _pulsed(args) -> np.ndarray:
    cell, seed, at_s, leg, newtons = args
    cp = cell.controller_params()
    rec = walk(cp, seconds=cell.seconds, seed=seed, sim=cell.sim_params(),
               perturbations=(Perturbation("pulse", leg, at_s, newtons=newtons),))
    return np.asarray(rec["cpg"])


def phase_response(cell: Cell, leg: str = "LM", seed: int = 1, n_phases: int = 20, from_s: float = 8.0,
                   newtons: float = 30.0, jobs: int | None = None) -> PhaseResponse:
    """The phase response of every leg to a load pulse on ``leg`` (:class:`PhaseResponse`).

    The seed's walk without a pulse is the reference; the pulses fall in the pulsed leg's first full
    step after ``from_s``, at ``n_phases`` evenly spaced phases of it; each is one walk of the same seed
    (the same noise), so any difference is the pulse's. ``cell.seconds`` must leave one step period
    after the last pulse.
    """
    check_choice("phase_response", "leg", leg, LEGS)
    check_int("phase_response", "n_phases", n_phases, 1, 1000)
    cp, net, ref, psi = _walk_phases(cell, seed)
    t = ref.t
    j = LEGS.index(leg)
    wraps = np.flatnonzero((np.diff(psi[:, j]) < -0.5) & (t[1:] >= from_s))
    if len(wraps) < 2:
        raise invalid("phase_response", "cell.seconds", cell.seconds, f"a walk with a full step of {leg} after "
                      f"{from_s} s")
    k0, k1 = wraps[0] + 1, wraps[1] + 1
    period = t[wraps[1]] - t[wraps[0]]
    if t[k1] + 1.5 * period > t[-1]:
        raise invalid("phase_response", "cell.seconds", cell.seconds, "one step period after the pulses")
    unwrapped = np.unwrap(psi[k0:k1 + 1, j] * 2 * np.pi) / (2 * np.pi) - psi[k0, j]
    ticks = [k0 + int(np.searchsorted(unwrapped, q / n_phases)) for q in range(n_phases)]
    at = [float(t[k]) for k in ticks]
    traces = run_parallel(_pulsed, [(cell, seed, a, leg, newtons) for a in at], jobs=jobs)
    shift = []
    for k, cpg in zip(ticks, traces):
        read = min(int(np.searchsorted(t, t[k] + period + PULSE_S)), len(t) - 1)
        d = step_phases(cpg[read], net) - psi[read]
        shift.append(np.mod(d + 0.5, 1.0) - 0.5)
    stand = standing_force(np.asarray(ref["force_bar"]), t, cp)
    return PhaseResponse(leg=leg, pulse_phases=psi[ticks, j], receiver_phases=psi[ticks], shift=np.array(shift),
                         drive_s=newtons / stand[j] * PULSE_S, duty=float(net.duty_factor[j]))


def standing_force(force_bar: np.ndarray, t: np.ndarray, params) -> np.ndarray:
    """Each leg's mean ``F_bar`` (6,), N, in the controller's standing window (what its normalised load
    divides by, :class:`medaextra.control.feedback.ForceParams`)."""
    lo, hi = params.force.stand_window_s
    return force_bar[(t >= lo) & (t < hi)].mean(axis=0)


def load_shares(force_bar: np.ndarray, stance: np.ndarray, stand_n: np.ndarray) -> np.ndarray:
    """Each leg's load share ``b_i`` (6,) for the model's load sharing: the mean over its stance ticks of
    ``F_i / F_standing_i x n / 6`` (n: legs in stance), 1 when the body's weight spreads equally."""
    n = stance.sum(axis=1, keepdims=True)
    ratio = np.where(stance, force_bar / stand_n * n / 6.0, np.nan)
    return np.nanmean(ratio, axis=0)


def step_periods(t: np.ndarray, psi: np.ndarray) -> list[np.ndarray]:
    """Per leg, the durations of its complete steps (s) in a phase trace ``psi`` (m, 6) at times ``t``."""
    return [np.diff(t[1:][np.diff(psi[:, i]) < -0.5]) for i in range(psi.shape[1])]


def tick_jitter(period_s: float, dt_s: float) -> float:
    """The phase noise (cycles per square-root second) of a step whose timing scatters by one control tick:
    a standard deviation of ``dt / T`` cycles per step of ``T`` seconds, as a diffusion ``(dt / T) / sqrt(T)``
    (the body's events, touch-down above all, are seen on the tick)."""
    return (dt_s / period_s) / np.sqrt(period_s)


def fitted_model(cell: Cell, seed: int = 1, from_s: float = 5.0, noisy: bool = True) -> PhaseModel:
    """The reduced model of ``cell``'s mechanism, fitted to a body walk of ``seed`` after ``from_s``: the
    step period (median over the legs' steps) and the load shares (:func:`load_shares`) of its measured
    loads; the stance shares are the network's; with ``noisy``, the phase noise of one tick of timing
    scatter per step (:func:`tick_jitter`). A rule acting through the CPG's input is not modelled here
    (its phase response is :func:`phase_response`)."""
    cp, net, rec, psi = _walk_phases(cell, seed)
    t = rec.t
    after = t >= from_s
    periods = [p for p in step_periods(t[after], psi[after]) if len(p)]
    if not periods:
        raise invalid("fitted_model", "cell.seconds", cell.seconds, f"a walk with steps after {from_s} s")
    period = float(np.median(np.concatenate(periods)))
    force = np.asarray(rec["force_bar"])
    shares = load_shares(force[after], (psi < net.duty_factor)[after], standing_force(force, t, cp))
    return PhaseModel(period_s=period, duty=tuple(float(d) for d in net.duty_factor),
                      load_share=tuple(float(b) for b in shares), coordination=cp.coordination,
                      noise=tick_jitter(period, float(rec.dt)) if noisy else 0.0, dt_s=float(rec.dt))


# ---- the chapter's tables ----

def pattern_distance(a, b) -> float | None:
    """Largest circular distance over the legs (cycles) between two phase vectors relative to LH, a left-right
    mirror counting as the same pattern; None if either is missing."""
    if a is None or b is None or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return None
    return min(phase_distance(a, b), phase_distance(mirror_phases(np.asarray(a, float)), b))


def phases_text(pattern) -> str:
    """A phase vector's RF RM RH LF LM values (LH is 0), two decimals; "-" for none."""
    return "-" if pattern is None else " ".join(f"{v:.2f}" for v in np.asarray(pattern)[:5])


def mechanism_row(result: SelforgResult) -> dict:
    """One cell's row of the mechanism table (measured footfalls): shares of seeds locked, on the largest
    shared pattern and in the majority class, median convergence, TCS, stance share, speed, straightness,
    cost of transport and falls."""
    a = result.agreement("measured")
    cot = [s.cost_of_transport for s in result.seeds if s.cost_of_transport is not None]
    return {"locked": a.fraction_locked, "shared pattern": a.cluster_fraction,
            "class": a.majority_class or "-", "in class": a.majority_fraction,
            "convergence [cycles]": a.median_convergence_cycles,
            "TCS": median_tcs(result), "duty": mean_duty(result),
            "speed [BL/s]": result.aggregate["mean_speed_bl_s"], "straight": result.straight_fraction(),
            "CoT": float(np.median(cot)) if cot else None, "falls": result.aggregate["falls"]}


def mechanism_table(results: dict) -> pd.DataFrame:
    """:func:`mechanism_row` of every cell, indexed by its key (a name, or a (name, MI) pair)."""
    return _by_mechanism(pd.DataFrame.from_dict({key: mechanism_row(r) for key, r in results.items()}, orient="index"))


def _by_mechanism(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with (mechanism, MI) keys as a two-level index (other keys as they are)."""
    if len(frame) and isinstance(frame.index[0], tuple):
        frame.index = pd.MultiIndex.from_tuples(frame.index, names=["mechanism", "MI"])
    return frame


def model_row(prediction: Prediction, body: SelforgResult) -> dict:
    """The model's prediction beside the body's result of one mechanism: locked shares, the main basin
    against the body's largest shared pattern, both patterns, their distance (cycles) and convergence."""
    a = body.agreement("measured")
    shared = body.cluster_mean("measured")
    return {"model: locked": prediction.locked_share, "model: main basin": prediction.basin,
            "model: pattern": phases_text(prediction.pattern), "body: locked": a.fraction_locked,
            "body: shared pattern": a.cluster_fraction, "body: pattern": phases_text(shared),
            "distance [cycles]": pattern_distance(prediction.pattern, shared),
            "model: convergence": prediction.convergence_cycles, "body: convergence": a.median_convergence_cycles}


def hold_table(params, drives=(0.05, 0.1, 0.15, 0.2, 0.3)) -> pd.DataFrame:
    """:func:`hold_places` as a table: rows the drives, columns the legs, values the share of stance at
    which the unit stops (NaN: it keeps cycling)."""
    rows = {d: (np.full(6, np.nan) if v is None else v) for d, v in hold_places(params, drives).items()}
    frame = pd.DataFrame.from_dict(rows, orient="index", columns=list(LEGS))
    frame.index.name = "drive α F̃"
    return frame


def peak_drive(cell: Cell, seed: int = 1, quantile: float = 0.99) -> float:
    """The largest own-load drive ``alpha F_tilde`` a walk of ``cell`` feeds a CPG (its ``quantile`` over
    legs and ticks after the feedback onset; alpha as the cell fixes it)."""
    cp = cell.controller_params()
    if cp.adaptive:
        raise invalid("peak_drive", "cell.alpha", cp.alpha, "a fixed alpha")
    rec = walk(cp, seconds=cell.seconds, seed=seed, sim=cell.sim_params())
    force, t = np.asarray(rec["force_bar"]), rec.t
    return float(np.quantile(cp.alpha * force[t > cp.learning_start_s] / standing_force(force, t, cp), quantile))


def neighbour_input(weights: dict) -> pd.DataFrame:
    """Per leg (columns), the summed weight of the neighbour load each weighting (rows: name -> (6, 6)
    weights) feeds it: a fore leg has no leg in front."""
    return pd.DataFrame({name: w.sum(axis=1) for name, w in weights.items()}, index=list(LEGS)).T


def winner_cells(at_s: float, preset: str = "coordinated") -> dict[str, Cell]:
    """The winner's perturbed cells at its operating MI: other grounds (``friction 0.3``, ``friction 1.0``,
    ``5° slope``, ``rough ground``), and ``knock`` (LF half a cycle), ``middle legs off`` (RM and LM
    folded up) and ``one leg off`` (RF) at ``at_s``."""
    return {"friction 0.3": Cell(preset=preset, sim_overrides=(("foot_friction", 0.3),)),
            "friction 1.0": Cell(preset=preset, sim_overrides=(("foot_friction", 1.0),)),
            "5° slope": Cell(preset=preset, terrain="slope"), "rough ground": Cell(preset=preset, terrain="rough"),
            "knock": Cell(preset=preset, perturbation=(("knock", "LF", at_s),)),
            "middle legs off": Cell(preset=preset, perturbation=(("disable", "RM", at_s), ("disable", "LM", at_s))),
            "one leg off": Cell(preset=preset, perturbation=(("disable", "RF", at_s),))}


def predictions(models: dict, n_starts: int, seconds: float = 20.0, noise: float | None = None,
                jobs: int | None = None) -> dict:
    """:func:`medaextra.analysis.phase_model.predict` of every model (key -> PhaseModel), with its own
    phase noise or ``noise``, on ``jobs`` worker processes (default: the cores; the same results)."""
    items = [(m if noise is None else replace(m, noise=noise), n_starts, seconds) for m in models.values()]
    return dict(zip(models, run_parallel(_predict, items, jobs=jobs)))


def _predict(item: tuple) -> Prediction:
    model, n_starts, seconds = item
    return predict(model, n_starts=n_starts, seconds=seconds)


def model_table(predicted: dict, bodies: dict) -> pd.DataFrame:
    """:func:`model_row` of every predicted key beside the body's result of the same key."""
    return _by_mechanism(pd.DataFrame({key: model_row(p, bodies[key]) for key, p in predicted.items()}).T)


def late_swing_response(responses: dict, from_phase: float = 0.8) -> float:
    """The largest phase change (cycles) of any leg after a pulse at or after ``from_phase`` of the pulsed
    leg's step (late swing, where the touch-down gate acts), over the responses (name -> PhaseResponse)."""
    return max(np.abs(r.shift[r.pulse_phases >= from_phase]).max(initial=0.0) for r in responses.values())


def largest_distance(table: pd.DataFrame) -> float | None:
    """The largest model-to-body pattern distance of a :func:`model_table` (None if none is defined)."""
    d = [x for x in table["distance [cycles]"] if x is not None and np.isfinite(x)]
    return max(d) if d else None


def fitted_models(names, mis, seconds: float, seed: int = 1, jobs: int | None = None) -> dict:
    """:func:`fitted_model` of each mechanism in ``names`` at each MI of ``mis``, keyed ``(name, mi)``, each
    fitted to one walk of ``seconds`` s of ``seed`` (the walks on ``jobs`` worker processes)."""
    return fitted_cells({(name, mi): mechanism_cell(name, mi=mi, seconds=seconds) for name in names for mi in mis},
                        seed=seed, jobs=jobs)


def fitted_cells(cells: dict, seed: int = 1, jobs: int | None = None) -> dict:
    """:func:`fitted_model` of each cell (key -> :class:`Cell`), each fitted to one walk of ``seed`` (the walks
    on ``jobs`` worker processes), by key."""
    return dict(zip(cells, run_parallel(_fitted, [(cell, seed) for cell in cells.values()], jobs=jobs)))


def _fitted(item: tuple) -> PhaseModel:
    cell, seed = item
    return fitted_model(cell, seed=seed)


def winner_table(reference: SelforgResult, perturbed: dict) -> pd.DataFrame:
    """The winner's perturbed cells (:func:`winner_cells`, run) beside its level-floor ``reference``: the
    share of seeds locked on the reference's shared pattern (mirror allowed, within 0.15 cycle), for a
    knock or a lost leg the share that returned to it or relocked on any pattern and the median cycles it
    took (measured footfalls), falls and speed."""
    pattern = reference.cluster_mean("measured")
    rows = {}
    for name, r in {"level floor (reference)": reference, **perturbed}.items():
        rec = [s.measured.recovery for s in r.seeds if s.measured.recovery]
        relocked = [x["relocked_cycles"] for x in rec if x["relocked_cycles"] is not None]
        rows[name] = {"keeps the pattern": keeps_pattern(r, pattern),
                      "relocked": len(relocked) / len(r.seeds) if rec else None,
                      "cycles to relock": float(np.median(relocked)) if relocked else None,
                      "falls": r.aggregate["falls"], "speed [BL/s]": r.aggregate["mean_speed_bl_s"]}
    return pd.DataFrame.from_dict(rows, orient="index")


def model_misses(table: pd.DataFrame, tolerance: float = 0.1) -> list[str]:
    """The mechanisms of a :func:`model_table` where, at some MI, the model's and the body's main patterns
    lie more than ``tolerance`` apart, or only one of the two has one."""
    bad = [key[0] for key, row in table.iterrows()
           if row["distance [cycles]"] is None or not row["distance [cycles]"] <= tolerance]
    return list(dict.fromkeys(bad))
