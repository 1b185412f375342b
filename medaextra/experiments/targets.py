"""The coordination study's targets (chapter 12) and how far each measured value is from its target.

Every target is measured over the chapter's random-phase seeds on measured footfalls; a target that
is not reached keeps its row, with the distance, and one that the chapter cannot measure (no such
mechanism built) reads ``None``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from medaextra.analysis.gait import TEMPLATES, phase_distance
from medaextra.experiments.emergence import keeps_pattern, target
from medaextra.experiments.results import SelforgResult
from medaextra.legs import LEGS

CLASS_SHARE: float = 0.95  # issue: >= 19/20 seeds in one canonical class
CONVERGENCE_CYCLES: float = 5.0
CONTROL_SHARE: float = 0.3
SPEED_CLASS_SHARE: float = 0.8  # >= 16/20
TRIPOD_DUTY: tuple[float, float] = (0.50, 0.60)
TETRAPOD_DUTY: tuple[float, float] = (0.62, 0.70)
TCS: float = 0.7
CONTRALATERAL_ERROR: float = 0.05
TEMPLATE_ERROR: float = 0.05
KNOCK_CYCLES: float = 3.0
MIDDLE_LEGS_CYCLES: float = 5.0
ONE_LEG_CYCLES: float = 10.0
ROBUST_SHARE: float = 0.8
STRAIGHT_SHARE: float = 0.8
SPEED_BL_S: float = 0.5
COT_RATIO: float = 1.2
MODEL_DISTANCE: float = 0.1

GROUNDS: tuple[str, ...] = ("friction 0.3", "friction 1.0", "5° slope", "rough ground")
"""The cells of :func:`medaextra.experiments.coordination.winner_cells` that change the ground (the
robustness target's)."""


def ratio(a: float | None, b: float | None) -> float | None:
    """``a / b``, None if either is missing."""
    return None if a is None or b is None or not b else float(a) / float(b)


def band_target(name: str, measured: float | None, low: float, high: float) -> dict:
    """A target row for a value that must lie in ``[low, high]``: the distance is how far outside it is."""
    row = target(name, measured, low)
    row["required"] = f"{low:g}-{high:g}"
    if row["measured"] is not None:
        off = max(low - measured, measured - high, 0.0)
        row.update(met=bool(off == 0.0), distance=float(off))
    return row


def class_fraction(result: SelforgResult, gait: str | tuple) -> float:
    """Share of the seeds locked (measured footfalls) in the class ``gait`` (or any of several)."""
    names = (gait,) if isinstance(gait, str) else gait
    return float(np.mean([s.measured.locked and s.measured.gait_class in names for s in result.seeds]))


def mean_duty(result: SelforgResult) -> float | None:
    duty = [np.mean(s.contact_duty_factor) for s in result.seeds if s.contact_duty_factor is not None]
    return float(np.mean(duty)) if duty else None


def median_tcs(result: SelforgResult) -> float | None:
    tcs = [s.tcs for s in result.seeds if s.tcs is not None]
    return float(np.median(tcs)) if tcs else None


def contralateral_error(pattern) -> float | None:
    """Largest distance (cycles) of the three partner pairs' phase difference from half a cycle."""
    if pattern is None:
        return None
    p = np.asarray(pattern, float)
    d = np.mod(p[:3] - p[3:], 1.0)  # RF-LF, RM-LM, RH-LH
    return float(np.max(np.abs(d - 0.5)))


def template_error(pattern, template: str = "tripod") -> float | None:
    """Largest circular distance (cycles) of any leg of ``pattern`` from the template's phase."""
    return None if pattern is None else phase_distance(pattern, TEMPLATES[template])


def median_cycles(result: SelforgResult, key: str) -> float | None:
    """The median seed's cycles to return (``key = "returned_cycles"``) or relock (``"relocked_cycles"``) after
    a perturbation, on measured footfalls, over every seed: one that never does counts as never, so the
    result is None when the median seed never does (unlike
    :func:`~medaextra.experiments.emergence.median_recovery`, which takes the seeds that did)."""
    v = [np.inf if not s.measured.recovery or s.measured.recovery[key] is None else s.measured.recovery[key]
         for s in result.seeds]
    m = float(np.median(v)) if v else np.inf
    return m if np.isfinite(m) else None


def target_rows(sweep: dict, control: SelforgResult, perturbed: dict, cot_ratio: float | None,
                model_distance: float | None, operating_mi: float = 0.1, adapted: dict | None = None) -> pd.DataFrame:
    """Every target of the study, measured: rows of :func:`medaextra.experiments.emergence.target`.

    Parameters
    ----------
    sweep : MI -> the winner's result, in MI order (the slowest and fastest are the ends)
    control : the uncoupled control at ``operating_mi``
    perturbed : the winner's cells of :func:`medaextra.experiments.coordination.winner_cells`, run (a knock's
        or a lost leg's row: :func:`median_cycles`, the median seed's, a seed that never recovers counting as never)
    cot_ratio : cost of transport over the open-loop tripod's
    model_distance : the largest distance between the model's and the body's pattern over the mechanisms
    adapted : MI -> the result of the adaptive body (the preset ``adapted``: one setting for every MI), or None
        (its row then reads "not built")
    """
    here, slow, fast = sweep[operating_mi], sweep[min(sweep)], sweep[max(sweep)]
    duty_by_mi = [mean_duty(r) for r in sweep.values()]
    knock, middle, one_leg = perturbed["knock"], perturbed["middle legs off"], perturbed["one leg off"]
    robust = {k: perturbed[k] for k in GROUNDS}
    pattern = here.cluster_mean("measured")
    rows = [
        target("operating MI: share of seeds in one canonical class", here.agreement("measured").majority_fraction,
               CLASS_SHARE),
        target("operating MI: median convergence [cycles]", here.agreement("measured").median_convergence_cycles,
               CONVERGENCE_CYCLES, larger_is_better=False),
        target("uncoupled control: share in one canonical class", control.agreement("measured").majority_fraction,
               CONTROL_SHARE, larger_is_better=False),
        target("slow end: share in tetrapod or wave", class_fraction(slow, ("tetrapod", "wave")), SPEED_CLASS_SHARE),
        target("fast end: share in tripod", class_fraction(fast, "tripod"), SPEED_CLASS_SHARE),
        target("stance share falls with MI (1 = yes)", float(np.all(np.diff(duty_by_mi) < 0)), 1.0),
        band_target("stance share at the operating MI (tripod)", mean_duty(here), *TRIPOD_DUTY),
        band_target("stance share at the slow end (tetrapod)", mean_duty(slow), *TETRAPOD_DUTY),
        target("median TCS at the operating MI", median_tcs(here), TCS),
        target("contralateral phase: largest |offset - 0.5| [cycles]", contralateral_error(pattern),
               CONTRALATERAL_ERROR, larger_is_better=False),
        target("largest leg distance from the tripod template [cycles]", template_error(pattern),
               TEMPLATE_ERROR, larger_is_better=False),
        target("adaptive springs: worst share in one class over MI" + ("" if adapted else " (not built)"),
               min(r.agreement("measured").majority_fraction for r in adapted.values()) if adapted else None,
               SPEED_CLASS_SHARE),
        target("knock (half a cycle): median seed's cycles to return", median_cycles(knock, "returned_cycles"),
               KNOCK_CYCLES, larger_is_better=False),
        target("both middle legs off: median seed's cycles to relock", median_cycles(middle, "relocked_cycles"),
               MIDDLE_LEGS_CYCLES, larger_is_better=False),
        target("one leg off: median seed's cycles to relock", median_cycles(one_leg, "relocked_cycles"), ONE_LEG_CYCLES,
               larger_is_better=False),
        target("other grounds: worst share keeping the pattern",
               min(keeps_pattern(r, pattern) for r in robust.values()) if robust else None, ROBUST_SHARE),
        target("straight (< 1°/s): share of seeds", here.straight_fraction(), STRAIGHT_SHARE),
        target("speed [BL/s]", here.aggregate["mean_speed_bl_s"], SPEED_BL_S),
        target("cost of transport / open-loop tripod", cot_ratio, COT_RATIO, larger_is_better=False),
        target("falls (winner's cells)", float(sum(r.aggregate["falls"] for r in (here, slow, fast, *robust.values()))),
               0.0, larger_is_better=False),
        target("model vs body: largest pattern distance [cycles]", model_distance, MODEL_DISTANCE,
               larger_is_better=False),
    ]
    return pd.DataFrame(rows).set_index("target")

def ipsilateral_lags(pattern) -> list[float] | None:
    """The four lift-off lags (cycles, in [0, 1)) from each hind or middle leg to the ipsilateral leg in
    front of it (LH->LM, LM->LF, RH->RM, RM->RF) of a phase vector relative to LH; None for none."""
    if pattern is None:
        return None
    p = dict(zip(LEGS, np.asarray(pattern, float)))
    pairs = (("LH", "LM"), ("LM", "LF"), ("RH", "RM"), ("RM", "RF"))
    return [float(np.mod(p[front] - p[behind], 1.0)) for behind, front in pairs]



def pattern_report(pattern, template: str = "tetrapod") -> dict:
    """A phase vector against a template: its ``distance`` (cycles, :func:`template_error`), the
    partners' largest offset from half a cycle (``contralateral``), the ipsilateral ``lags`` and their
    largest distance from a third of a cycle (``lag_error``); None values for no pattern."""
    lags = ipsilateral_lags(pattern)
    return {"distance": template_error(pattern, template), "contralateral": contralateral_error(pattern),
            "lags": lags, "lag_error": None if lags is None else max(abs(x - 1 / 3) for x in lags)}



def sweep_classes(sweep: dict, names=("tripod", "tetrapod", "wave", "unclassified")) -> dict[str, np.ndarray]:
    """Per gait class, the share of seeds locked in it at each MI of ``sweep`` (MI -> result)."""
    return {n: np.array([class_fraction(r, n) for r in sweep.values()]) for n in names}



def majority_text(sweep: dict) -> str:
    """"MI m: class (share); ..." of the majority class at each MI of ``sweep``."""
    return "; ".join(f"MI {mi:g}: {r.agreement('measured').majority_class or 'none'} "
                     f"({r.agreement('measured').majority_fraction:.2f})" for mi, r in sweep.items())
