"""Chapter 10: does a gait emerge on the body? The cells of the study, the scan's criterion, the
distances to the targets.

A cell is a :class:`~medaextra.experiments.selforg.Cell` of the ``emergent`` preset
(:func:`medaextra.control.presets.preset`) with one or two changes (:func:`cell`); the functions here
take ``{name: SelforgResult}`` dicts, as :mod:`medaextra.experiments.study` does.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from medaextra.analysis.gait import CLASS_DISTANCE_MAX, TEMPLATES, mirror_phases, phase_distance
from medaextra.analysis.stats import shares_separated
from medaextra.body.trajectories import straight_line_trajectories
from medaextra.control.controller import ADAPTIVE
from medaextra.control.learning import BudgetParams
from medaextra.control.presets import EMERGENT_ALPHA, EMERGENT_NEIGHBOUR_RATIO, neighbour_gain_for, preset
from medaextra.experiments.results import CLEAN_TARGET, SelforgResult
from medaextra.experiments.selforg import Cell
from medaextra.experiments.walk import open_loop_walk, sim_for, walk
from medaextra.legs import LEGS
from medaextra.sim.trace import FALL_TILT_DEG
from medaextra.validation import check_in_range, invalid
from medaextra.workers import run_parallel

SECONDS: float = 20.0  # chapter 10: simulated time per seed (17 s, about 38 cycles at MI 0.1, after the onset)
SCAN_ALPHAS: tuple[float, ...] = (0.015, 0.03, 0.06)  # own-load gain: half, once and twice chapter 9's alpha
SCAN_RATIOS: tuple[float, ...] = (0.0, 1.0 / 3.0, 1.0)  # neighbour gain over own-load gain, g / alpha
CLASS_MIS: tuple[float, ...] = (0.05, 0.1, 0.15)  # stance share 0.71, 0.56, 0.44 with the 0.2-s swing
POSTERIOR_WEIGHTS: tuple[float, float, float] = (0.1, 0.7, 0.2)  # the default weights, front and back swapped
SWAPPED_WEIGHTS: tuple = tuple(zip(("feedback.anterior_weight", "feedback.posterior_weight",
                                  "feedback.contralateral_weight"), POSTERIOR_WEIGHTS))  # as cell overrides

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


def cell(alpha: float | str = EMERGENT_ALPHA, ratio: float = EMERGENT_NEIGHBOUR_RATIO, mi: float | None = None,
         seconds: float = SECONDS, overrides: tuple = (), **changes) -> Cell:
    """An ``emergent`` cell: own-load gain ``alpha`` (:data:`~medaextra.control.controller.ADAPTIVE`: the
    error-budget gain; 0: the uncoupled control) and neighbour gain ``g = ratio x alpha`` (``ratio x
    EMERGENT_ALPHA`` when adaptive; not set for the control, whose neighbour gain is 0), at ``mi`` (None:
    the preset's); further :class:`~medaextra.experiments.selforg.Cell` ``changes`` and ControllerParams
    ``overrides``."""
    check_in_range("cell", "ratio", ratio, 0.0, 100.0)
    if alpha is None:
        raise invalid("cell", "alpha", alpha, "a number or ADAPTIVE ('adaptive'); None does not mean adaptive")
    gain = () if alpha == 0 else (("feedback.neighbour_gain",
                                   neighbour_gain_for(EMERGENT_ALPHA if alpha == ADAPTIVE else alpha, ratio)),)
    return Cell(preset="emergent", alpha=alpha, mi=mi, seconds=seconds, overrides=gain + tuple(overrides), **changes)


def preset_glue(params, budget: BudgetParams) -> dict:
    """The chapter's settings as :func:`medaextra.notebook.glue_all` items (name -> (value, format)): the
    preset ``params``'s MI, swing, stance share, period, gains and neighbour weights, the ``budget`` gain's
    settings and the class tolerance."""
    f = params.feedback
    return {"mi": (params.mi, "g"), "swing": (params.swing_s, "g"), "duty": (params.stance_duty, ".2f"),
            "period": (params.period_s, ".2f"), "alpha": (params.alpha, "g"), "ratio": (EMERGENT_NEIGHBOUR_RATIO, ".2f"),
            "g": (f.neighbour_gain, "g"), "w_a": (f.anterior_weight, "g"), "w_p": (f.posterior_weight, "g"),
            "w_c": (f.contralateral_weight, "g"), "budget": (budget.budget, "g"), "b_rate": (budget.rate_per_s, "g"),
            "b_memory": (budget.memory_s, "g"), "b_floor": (budget.floor, "g"), "b_ceiling": (budget.ceiling, "g"),
            "class_max": (CLASS_DISTANCE_MAX, "g")}


def robust_cells(alpha: float, ratio: float, at_s: float) -> dict[str, Cell]:
    """The robustness cells at (``alpha``, ``ratio``): a knock of LF by half a cycle and RM disabled at
    ``at_s``, friction 0.3 and 1.0, the insect's masses, the 5° slope and rough ground (blocks up to 1 cm)."""
    here = {"alpha": alpha, "ratio": ratio}
    return {"knock LF half a cycle": cell(**here, perturbation=(("knock", "LF", at_s),)),
            "RM disabled": cell(**here, perturbation=(("disable", "RM", at_s),)),
            "friction 0.3": cell(**here, sim_overrides=(("foot_friction", 0.3),)),
            "friction 1.0": cell(**here, sim_overrides=(("foot_friction", 1.0),)),
            "insect masses": cell(**here, masses="insect"), "5° slope": cell(**here, terrain="slope"),
            "rough ground (blocks up to 1 cm)": cell(**here, terrain="rough")}


def cell_walks(cells: dict, seconds: float, seed: int, jobs: int | None = None) -> dict:
    """One walk of each :class:`Cell` of ``cells`` (name -> cell; its controller and simulator, ``seconds``
    s, ``seed``), on ``jobs`` worker processes (default: the cores; the walks one by one give the same
    traces); name -> Trace."""
    return dict(zip(cells, run_parallel(_cell_walk, [(c, seconds, seed) for c in cells.values()], jobs=jobs)))


def _cell_walk(item: tuple):
    c, seconds, seed = item
    return walk(c.controller_params(), seconds=seconds, seed=seed, sim=c.sim_params())


def no_neighbour_text(scan: dict, here_score: float, n_seeds: int) -> str:
    """How the scan's best cell without a neighbour term (g = 0) scores against the operating point's
    ``here_score`` (shares of ``n_seeds`` seeds): lower by more than chance, lower within chance, or as high."""
    g0 = max(score(scan[(a, 0.0)]) for a in SCAN_ALPHAS)
    if shares_separated(g0, n_seeds, here_score, n_seeds):
        return f"scores at most {g0:.2f}, lower by more than chance"
    if g0 < here_score:
        return f"scores at most {g0:.2f}, lower, though not by more than chance over {n_seeds} seeds"
    return f"scores as high ({g0:.2f})"


def strong_neighbour_worse(scan: dict, here: SelforgResult) -> list[bool]:
    """For each own-load gain of the scan: does its cell with g/alpha = 1 walk slower or turn more than ``here``?"""
    return [(scan[(a, 1.0)].aggregate["mean_speed_bl_s"] < here.aggregate["mean_speed_bl_s"]
             or scan[(a, 1.0)].mean_heading_deg() > here.mean_heading_deg()) for a in SCAN_ALPHAS]


def scan_cells(seconds: float = SECONDS, mi: float | None = None) -> dict[tuple[float, float], Cell]:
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
    """The imposed open-loop tripod on the same robot: speed (BL/s), cost of transport, whether it fell, and
    the body's largest roll or pitch (deg; a fall is a tilt past ``medaextra.sim.trace.FALL_TILT_DEG``)."""

    speed_bl_s: float
    cost_of_transport: float | None
    fell: bool
    max_tilt_deg: float

    @property
    def clear_of_falling(self) -> bool:
        """It did not fall, with a margin (one walk is one trajectory): its body tilted less than half as far as
        a fall."""
        return not self.fell and self.max_tilt_deg < FALL_TILT_DEG / 2


def open_loop_tripod(seconds: float = SECONDS, mi: float | None = None, body: str = "emergent") -> OpenLoop:
    """The emergent preset's step cycle (its stance share and CPG period at ``mi``) replayed open loop
    in a tripod, on the simulator of the preset ``body`` at that MI (default the emergent preset's own;
    ``"scheduled"``: the joint springs of the spring schedule at ``mi``)."""
    p = preset("emergent") if mi is None else replace(preset("emergent"), mi=mi)
    trace = open_loop_walk(straight_line_trajectories(duty=p.stance_duty), period_s=p.period_s, seconds=seconds,
                           params=sim_for(body, mi=p.mi))
    m = trace.metrics()
    return OpenLoop(speed_bl_s=float(trace.speed_bl_s), cost_of_transport=m["cost_of_transport"], fell=bool(m["fell"]),
                    max_tilt_deg=max(m["max_roll_deg"], m["max_pitch_deg"]))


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


# ---- the chapter's tables, from its cells ----

HEAT_MEASURES: dict = {
    "locked on the shared pattern (the criterion)": score,
    "largest shared pattern": lambda r: r.agreement("measured").cluster_fraction,
    "distance to nearest template [cycles]": lambda r: r.median_class_distance("measured"),
    "speed [BL/s]": lambda r: r.aggregate["mean_speed_bl_s"],
}
"""The scan's heat maps: title -> measure of a cell."""


def heat_maps(scan: dict) -> dict[str, pd.DataFrame]:
    """:func:`heat` of every :data:`HEAT_MEASURES` over the (alpha, ratio) scan."""
    return {title: heat(scan, measure) for title, measure in HEAT_MEASURES.items()}


def nearest(cells: dict, key: tuple) -> tuple:
    """The key of ``cells`` nearest to ``key`` (sum of absolute differences): the scan's cell of a preset."""
    return min(cells, key=lambda k: sum(abs(a - b) for a, b in zip(k, key)))


def mi_table(coupled: dict, control: dict) -> pd.DataFrame:
    """Per MI the coupled cell and the uncoupled control (``{mi: result}`` each): locking, the largest
    shared pattern, the majority canonical class and its share, the median convergence ("cycles to
    lock"), distance to a template, speed and falls (short column names: the table fits the page's column)."""
    rows = {}
    for mi in coupled:
        for name, r in ((f"emergent, MI {mi:g}", coupled[mi]), (f"alpha = 0 control, MI {mi:g}", control[mi])):
            a = r.agreement("measured")
            rows[name] = {"locked": a.fraction_locked, "largest shared pattern": a.cluster_fraction,
                          "locked on it": r.locked_in_cluster("measured"), "class": a.majority_class or "-",
                          "in it": a.majority_fraction, "cycles to lock": a.median_convergence_cycles,
                          "distance to template [cycles]": r.median_class_distance("measured"),
                          "speed [BL/s]": r.aggregate["mean_speed_bl_s"], "falls": r.aggregate["falls"]}
    return pd.DataFrame(rows).T


def settle_text(settled: dict, budget: BudgetParams, tolerance: float = 0.02) -> str:
    """Whether each adaptive run (``{mi: (final alpha, mean error)}``) ends within ``tolerance`` of the
    error ``budget`` or at a bound of the gain, as a sentence for the prose, naming the MIs where not."""
    away = {mi: e for mi, (a, e) in settled.items()
            if abs(e - budget.budget) >= tolerance and min(abs(a - budget.floor), abs(a - budget.ceiling)) >= 1e-3}
    if not away:
        return f"Each ends within {tolerance:g} of the budget line, or at a bound of the gain where the curve never reaches it."
    return (f"Each ends within {tolerance:g} of the budget line or at a bound of the gain, except at "
            + ", ".join(f"MI {mi:g}, whose error is still {e - budget.budget:+.3f} from the budget when the run ends"
                        for mi, e in away.items()) + ".")


def adaptive_row(result: SelforgResult) -> dict:
    """One row of the adaptive-gain table: the criterion, the class and its share, the final alpha, motion."""
    c, f = class_share(result)
    return {"locked on the shared pattern": score(result), "class": c or "-", "in it": f,
            "mean final alpha": float(result.alpha_final().mean()), "speed [BL/s]": result.aggregate["mean_speed_bl_s"],
            "falls": result.aggregate["falls"]}


def tripod_offsets(pattern: np.ndarray | None) -> np.ndarray | None:
    """Each leg's offset (cycles, in [-0.5, 0.5)) of a shared pattern from the tripod template."""
    return None if pattern is None else np.mod(pattern - np.asarray(TEMPLATES["tripod"]) + 0.5, 1.0) - 0.5


ANTIPHASE_PAIRS: tuple = ((0, 3), (1, 4), (2, 5), (4, 5), (1, 2))
"""Leg pairs (LEGS indices) a tripod keeps in antiphase: the contralateral pairs and, per side, middle and hind."""


def antiphase_errors(pattern: np.ndarray | None) -> list[float] | None:
    """How far (cycles) each pair of :data:`ANTIPHASE_PAIRS` is from antiphase in a shared pattern."""
    return None if pattern is None else [abs(np.mod(pattern[i] - pattern[j], 1.0) - 0.5) for i, j in ANTIPHASE_PAIRS]


def listed(items: list[str], empty: str = "none") -> str:
    """Words for the prose: "a", "a and b", "a, b and c"; ``empty`` for no items."""
    return empty if not items else items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def antiphase_text(pattern: np.ndarray | None, tolerance: float = CLASS_DISTANCE_MAX) -> str:
    """Which pairs of :data:`ANTIPHASE_PAIRS` a shared ``pattern`` keeps within ``tolerance`` (cycles) of
    antiphase and which it does not (with their distance), as a sentence for the prose."""
    errors = antiphase_errors(pattern)
    if errors is None:
        return "no pattern is shared"
    names = [f"{LEGS[i]}–{LEGS[j]}" for i, j in ANTIPHASE_PAIRS]
    near = [n for n, e in zip(names, errors) if e <= tolerance]
    far = [f"{n} ({e:.3f} cycle)" if round(e, 2) <= tolerance else f"{n} ({e:.2f} cycle)"  # just over: 3 digits
           for n, e in zip(names, errors) if e > tolerance]
    parts = ([f"{listed(near)} {'is' if len(near) == 1 else 'are'} within {tolerance:g} cycle of antiphase"]
             if near else []) + ([f"{listed(far)} {'is' if len(far) == 1 else 'are'} not"] if far else [])
    return "; ".join(parts) if near else f"no pair is within {tolerance:g} cycle of antiphase: " + listed(far)


def robustness_table(reference: SelforgResult, cells: dict, pattern: np.ndarray | None) -> pd.DataFrame:
    """Per perturbed cell (and the level-floor ``reference`` first): the share of seeds keeping the
    reference ``pattern`` (:func:`keeps_pattern`), falls and speed."""
    rows = {}
    for name, r in {"level floor (reference)": reference, **cells}.items():
        rows[name] = {"keeps the pattern": keeps_pattern(r, pattern), "falls": r.aggregate["falls"],
                      "speed [BL/s]": r.aggregate["mean_speed_bl_s"]}
    return pd.DataFrame.from_dict(rows, orient="index")  # falls stay counts


# ---- the targets, as data ----

TARGETS: tuple[tuple[str, float, bool], ...] = (
    ("clean footfalls: worst leg's share of one-swing cycles", CLEAN_TARGET, True),
    ("measured minus commanded duty: largest |error|", TARGET_DUTY_ERROR, False),
    ("emergence: share of seeds in one canonical class", TARGET_CLASS_SHARE, True),
    ("emergence: median convergence after the onset [cycles]", TARGET_CONVERGENCE_CYCLES, False),
    ("control: largest share in one canonical class", TARGET_CONTROL_SHARE, False),
    ("gaits with speed: MI values with a class in >= 80 % of seeds", 2, True),
    ("duty factor falls with MI (1 = yes)", 1, True),
    ("straight walking: share of seeds under 1°/s", TARGET_STRAIGHT_SHARE, True),
    ("speed at the operating point [BL/s]", TARGET_SPEED_BL_S, True),
    ("cost of transport / open-loop tripod", TARGET_COT_RATIO, False),
    ("falls (all cells above)", 0, False),
    ("adaptive: worst share in one canonical class over MI", TARGET_CLASS_SHARE, True),
    ("knock: median cycles to return", TARGET_KNOCK_CYCLES, False),
    ("middle leg disabled: median cycles to relock", TARGET_DISABLE_CYCLES, False),
    ("robust: worst share keeping the pattern", TARGET_ROBUST_SHARE, True),
)
"""The emergence study's targets: (name, required value, whether larger is better), in table order."""

ROBUST_TARGET_EXCLUDES: tuple[str, ...] = ("level floor (reference)", "knock LF half a cycle", "RM disabled")
"""Rows of the robustness table the robust target leaves out (the reference, and the two with their own target)."""


def target_table(measured: dict) -> pd.DataFrame:
    """The rows of :data:`TARGETS` that ``measured`` ({name: value or None}) has, as :func:`target` rows
    indexed by name: measured, required, met, distance."""
    unknown = set(measured) - {name for name, _, _ in TARGETS}
    if unknown:
        raise invalid("target_table", "measured", sorted(unknown), "names of TARGETS")
    rows = [target(name, measured[name], required, larger) for name, required, larger in TARGETS if name in measured]
    return pd.DataFrame(rows).set_index("target")


def measured_targets(here: SelforgResult, control: SelforgResult, classes: dict, duty_means: np.ndarray,
                     cot_ratio: float | None, falls: int, adaptive: dict, knock_cycles: float | None,
                     relock_cycles: float | None, robust: pd.DataFrame) -> dict:
    """What the chapter measured for each of :data:`TARGETS`.

    Parameters
    ----------
    here, control : the operating point's cell and its uncoupled control
    classes : {mi: (class, share)} of the coupled cells across MI (:func:`class_share`)
    duty_means : array, shape (n_mi,), the measured stance share per MI, in MI order
    cot_ratio : the operating point's median cost of transport over the open-loop tripod's
    falls : falls over the cells the chapter reports
    adaptive : {mi: result} of the adaptive gain across MI
    knock_cycles, relock_cycles : median recovery of the knock and the disabled-leg cells
    robust : :func:`robustness_table`
    """
    fs = here.footfall_summary()
    kept = [v for k, v in robust["keeps the pattern"].items() if k not in ROBUST_TARGET_EXCLUDES]
    out = {
        TARGETS[0][0]: None if fs["clean_share"] is None else min(fs["clean_share"]),
        TARGETS[1][0]: None if fs["duty_error"] is None else float(np.max(np.abs(fs["duty_error"]))),
        TARGETS[2][0]: class_share(here)[1],
        TARGETS[3][0]: here.agreement("measured").median_convergence_cycles,
        TARGETS[4][0]: class_share(control)[1],
        TARGETS[5][0]: len({c for c, f in classes.values() if c and f >= TARGET_SPEED_CLASS_SHARE}),
        TARGETS[6][0]: float(np.all(np.diff(duty_means) < 0)),
        TARGETS[7][0]: here.straight_fraction(), TARGETS[8][0]: here.aggregate["mean_speed_bl_s"],
        TARGETS[9][0]: cot_ratio, TARGETS[10][0]: falls,
        TARGETS[11][0]: min(class_share(r)[1] for r in adaptive.values()),
        TARGETS[12][0]: knock_cycles, TARGETS[13][0]: relock_cycles,
    }
    if kept:
        out[TARGETS[14][0]] = min(kept)
    return out
