"""Chapter 12's numbers and sentences: what its diagnosis, model-design and winner sections glue (the cells,
tables and the model are :mod:`medaextra.experiments.coordination`; the slow end
:mod:`medaextra.experiments.slow_end`; the scheduled springs :mod:`medaextra.experiments.stiffness`).

Each ``*_glue`` function returns ``{name: (value, format)}`` for :func:`medaextra.notebook.glue_all`; the
chapter keeps its claims, on the numbers the ``*_numbers`` functions return.
"""

from __future__ import annotations

import numpy as np

from medaextra.analysis.gait import CLASS_DISTANCE_MAX, circular_mean, mirror_phases, phase_distance
from medaextra.analysis.stats import shares_separated
from medaextra.control.coordination import CoordinationParams
from medaextra.control.feedback import FeedbackParams
from medaextra.control.networks import network_for
from medaextra.experiments.coordination import mechanism_cell, model_misses
from medaextra.experiments.emergence import keeps_pattern
from medaextra.experiments.selforg import Cell
from medaextra.experiments.stiffness import LOST_SWING_S, NOT_SKIPPED, SLOWER_MI, lost_leg_keys
from medaextra.experiments.study import locked_share
from medaextra.experiments.targets import class_fraction, majority_text, mean_duty, median_tcs, pattern_report, template_error
from medaextra.legs import LEGS

DESIGN: tuple = ("Cruse, noise-free design", 0.1)
CRUSE: tuple = ("Cruse's rules", 0.1)
"""The (mechanism, MI) keys of the design the noise-free model favours and of Cruse's rules."""


def _text(values, fmt: str = ".2f", sep: str = ", ") -> str:
    return sep.join(format(v, fmt) for v in values)


def _maybe(value, fmt: str = ".2f") -> tuple:
    """A glue entry for a value that may be missing: its text in ``fmt``, or "-" for None."""
    return ("-" if value is None else format(value, fmt), None)


def hold_numbers(holds) -> dict:
    """From :func:`~medaextra.experiments.coordination.hold_table` ``holds``: ``holding``, the smallest drive at
    which some leg's unit holds, and ``cycling``, the largest at which every leg's keeps cycling."""
    return {"holding": holds.dropna().index.min(), "cycling": holds[holds.isna().all(axis=1)].index.max()}


def hold_glue(holds, numbers: dict, peak: float, params) -> dict:
    """The hold section's numbers as the prose names them: the operating point's ``peak`` own-load drive, the
    :func:`hold_numbers`, the span of the hold shares, and the preset ``params``' MI and alpha."""
    shares = holds.to_numpy()
    return {"peak_drive": (peak, ".3f"), "hold_drive": (numbers["holding"], "g"), "cycle_drive": (numbers["cycling"], "g"),
            "mi_op": (params.mi, "g"), "alpha": (params.alpha, "g"),
            "hold_span": (_text([np.nanmin(shares), np.nanmax(shares)], sep="-"), None)}


def weightings() -> dict:
    """The neighbour weightings chapter 12 compares (name -> (6, 6) weights, for
    :func:`~medaextra.experiments.coordination.neighbour_input`): chapter 10's and the normalised back-to-front."""
    return {"chapter 10 (0.7 / 0.1 / 0.2)": FeedbackParams().weights(),
            "normalised, back to front": CoordinationParams(weighting="back-to-front").weights()}


def input_glue(inputs) -> dict:
    """The neighbour input of a fore, a middle and a hind leg (LF, LM, LH) under the first weighting of
    ``inputs`` (:func:`~medaextra.experiments.coordination.neighbour_input` of :func:`weightings`)."""
    raw = inputs.iloc[0]
    return {"fore_in": (raw["LF"], ".1f"), "middle_in": (raw["LM"], ".1f"), "hind_in": (raw["LH"], ".1f")}


def fore_input_low(inputs) -> bool:
    """Whether under the first weighting of ``inputs`` a fore leg gets under half a middle leg's neighbour input
    while under the second (normalised) every leg gets 1."""
    raw = inputs.iloc[0]
    return bool(raw["LF"] < 0.5 * raw["LM"] and np.allclose(inputs.iloc[1], 1.0))


def pulse_glue(in_stance: dict) -> dict:
    """The largest phase change a pulse in stance gives, per mechanism (``in_stance``: name -> cycles), as
    the prose names them."""
    return {"add_max": (in_stance["additive Tegotae"], ".3f"), "teg_max": (in_stance["Tegotae on the phase"], ".2f"),
            "cruse_max": (in_stance["Cruse's rules"], ".3f")}


def design_models(models: dict) -> dict:
    """Of ``models`` (key -> PhaseModel), the two whose noise-free predictions :func:`design_numbers` reads:
    :data:`DESIGN`'s and :data:`CRUSE`'s, in this order."""
    return {key: models[key] for key in (DESIGN, CRUSE)}


def design_numbers(compare, noisy: dict, clean: dict, body: dict, mis, slow_mi: float = 0.05) -> dict:
    """The model-design comparison: ``cruse_d`` (Cruse's rules' model-to-body distance at each of ``mis``,
    from :func:`~medaextra.experiments.coordination.model_table` ``compare``), and for the design and Cruse's
    rules (in this order; ``clean`` needs only their keys, :func:`design_models`) ``design_err`` (the
    noise-free prediction's distance from the tripod template),
    ``basins`` (the noisy prediction's main basin) and ``slow_locked`` (the body's locked share at
    ``slow_mi``); ``model_fails``, the rows where the model misses the body."""
    return {"cruse_d": [compare.loc[(CRUSE[0], mi), "distance [cycles]"] for mi in mis],
            "design_err": [template_error(clean[key].pattern) for key in (DESIGN, CRUSE)],
            "basins": [noisy[key].basin for key in (DESIGN, CRUSE)],
            "slow_locked": [locked_share(body[(key[0], slow_mi)]) for key in (DESIGN, CRUSE)],
            "model_fails": model_misses(compare)}


def design_glue(numbers: dict) -> dict:
    """:func:`design_numbers` as the prose names them."""
    n = numbers
    return {"cruse_d": (_text(n["cruse_d"], sep=" and "), None), "design_noisy": (n["basins"][0], ".2f"),
            "cruse_noisy": (n["basins"][1], ".2f"), "design_body": (n["slow_locked"][0], ".2f"),
            "cruse_body": (n["slow_locked"][1], ".2f"), "design_err": (n["design_err"][0], ".2f"),
            "cruse_err": (n["design_err"][1], ".2f"), "model_fails": (", ".join(n["model_fails"]) or "none", None)}


def sweep_numbers(sweep: dict, slow_mi: float = 0.05) -> dict:
    """The winner across MI (``sweep``: MI -> result): ``duty``, the measured stance share at each MI, and
    ``slow``, :func:`~medaextra.experiments.targets.pattern_report` of the shared pattern at ``slow_mi``
    against the tetrapod."""
    return {"duty": [mean_duty(r) for r in sweep.values()],
            "slow": pattern_report(sweep[slow_mi].cluster_mean("measured"), "tetrapod")}


def sweep_glue(sweep: dict, numbers: dict, same_controller: bool) -> dict:
    """:func:`sweep_numbers` as the prose names them (``same_controller``: whether the preset runs the
    mechanism's controller)."""
    duty, slow = numbers["duty"], numbers["slow"]
    return {"same_controller": ("identical" if same_controller else "different", None),
            "classes_by_mi": (majority_text(sweep), None),
            "duty_by_mi": (_text(duty) + " at MI " + _text(sweep, "g"), None),
            "slow_d": (slow["distance"], ".2f"), "slow_contra": (slow["contralateral"], ".2f"),
            "slow_lag": (_text(slow["lags"] or []), None),
            "slow_verdict": ("beyond" if (slow["distance"] or 0) > CLASS_DISTANCE_MAX else "within", None),
            "duty_slow": (duty[0], ".2f"), "duty_fast": (duty[-1], ".2f")}


def cruse_apart(table, n_seeds: int) -> bool:
    """Whether in the mechanism ``table`` Cruse's rules put more of the ``n_seeds`` seeds in one class than
    additive Tegotae (chapter 10's rule) at MI 0.1, by more than chance (:func:`~medaextra.analysis.stats.shares_separated`)."""
    add, win = table.loc[("additive Tegotae", CRUSE[1]), "in class"], table.loc[CRUSE, "in class"]
    return shares_separated(add, n_seeds, win, n_seeds)


def table_glue(table, mis, apart: bool | None = None, n_seeds: int | None = None) -> dict:
    """The mechanism table's numbers chapter 12's text names: Cruse's rules' and additive Tegotae's at MI 0.1
    (locked share, class share and name, convergence) and the uncoupled control's largest class share over ``mis``;
    with ``apart`` (:func:`cruse_apart` over ``n_seeds``) also ``cruse_verdict``, the sentence saying it."""
    win, add = table.loc[CRUSE], table.loc[("additive Tegotae", CRUSE[1])]
    verdict = {} if apart is None else {"cruse_verdict": (
        f"Over {n_seeds} seeds the two class shares are {'' if apart else 'not '}apart by more than chance.", None)}
    return {**verdict, "cruse_locked": (win["locked"], ".2f"), "cruse_class": (win["in class"], ".2f"), "add_locked": (add["locked"], ".2f"),
            "cruse_class_name": (win["class"], None), "cruse_conv": (win["convergence [cycles]"], ".1f"),
            "control_class": (max(table.loc[("uncoupled control", mi), "in class"] for mi in mis), ".2f")}


def same_controller() -> bool:
    """Whether the preset ``coordinated`` runs the controller of the mechanism "Cruse's rules"."""
    return Cell(preset="coordinated").controller_params() == mechanism_cell(CRUSE[0]).controller_params()


def leg_offsets(pattern, reference) -> dict[str, float] | None:
    """Per leg, the circular distance (cycles) of its lift-off phase in ``pattern`` from its phase in
    ``reference`` (both (6,) relative to LH), the pattern's mirror image taken when it lies nearer as a
    whole (as :func:`~medaextra.experiments.emergence.keeps_pattern` allows); None if either is missing."""
    if pattern is None or reference is None:
        return None
    ref = np.asarray(reference, float)

    def off(p):
        return np.abs(np.mod(np.asarray(p, float) - ref + 0.5, 1.0) - 0.5)

    best = min((off(pattern), off(mirror_phases(pattern))), key=lambda d: d.max())
    return dict(zip(LEGS, (float(x) for x in best)))


def ground_numbers(reference, perturbed: dict, cell: str = "friction 1.0", far: float = CLASS_DISTANCE_MAX) -> dict:
    """The perturbed ``cell`` (of :func:`~medaextra.experiments.coordination.winner_cells`, run) beside the
    level floor's ``reference`` result, seed by seed on measured footfalls: ``locked``, the share of seeds
    locked; ``keeps``, the share on the reference's shared pattern; and over the locked seeds, each pattern
    against the reference's (:func:`leg_offsets`, its mirror image taken when nearer), the legs more than
    ``far`` cycles from their places: ``fore_only``, the share of locked seeds whose legs that far off are
    fore legs only (at least one); ``both_fore``, the share with both fore legs that far off; ``fore_off``, the
    median over the locked seeds of the largest fore-leg offset (None without a locked seed)."""
    r, ref = perturbed[cell], reference.cluster_mean("measured")
    offsets = [leg_offsets(s.measured.pattern, ref) for s in r.seeds if s.measured.locked and s.measured.pattern is not None]
    offsets = [o for o in offsets if o is not None]
    off_legs = [{leg for leg, d in o.items() if d > far} for o in offsets]
    share = (lambda hits: float(np.mean(hits)) if hits else 0.0)
    return {"cell": cell, "locked": r.agreement("measured").fraction_locked, "keeps": keeps_pattern(r, ref),
            "fore_only": share([bool(legs) and legs <= {"RF", "LF"} for legs in off_legs]),
            "both_fore": share([{"RF", "LF"} <= legs for legs in off_legs]),
            "fore_off": float(np.median([max(o["RF"], o["LF"]) for o in offsets])) if offsets else None}


def second_basin(numbers: dict, fore_only: float = 0.8) -> bool:
    """Whether :func:`ground_numbers` show a second basin: at least half the seeds locked, at most a quarter
    on the level floor's pattern, and in at least ``fore_only`` of the locked seeds only fore legs off."""
    return numbers["locked"] >= 0.5 and numbers["keeps"] <= 0.25 and numbers["fore_only"] >= fore_only


TROT: np.ndarray = np.array([0.0, np.nan, 0.5, 0.5, np.nan, 0.0])
"""The four-leg trot relative to LH (LEGS order, the middle legs left out): each fore leg steps with the
hind leg of the other side."""


def lost_leg_numbers(perturbed: dict, names=("middle legs off", NOT_SKIPPED, "one leg off"),
                     tolerance: float = 0.1) -> dict:
    """Per lost-leg cell of ``perturbed`` (name -> result): ``relocked``, the share of seeds whose measured
    footfalls relock after the loss (their last cycles pass the lock test); ``cycles``, the median cycles that
    took over those seeds (None if none did); ``trot``, the share of all seeds whose mean lift-off phases over
    their last window lie within ``tolerance`` cycles of :data:`TROT` on RF, RH and LF (locked or not; for
    a cell that loses a leg of those, read only where it still has footfalls)."""
    out = {}
    for name in names:
        recs = [s.measured.recovery or {} for s in perturbed[name].seeds]
        cycles = [r["relocked_cycles"] for r in recs if r.get("relocked_cycles") is not None]
        out[name] = {"relocked": len(cycles) / len(recs), "cycles": float(np.median(cycles)) if cycles else None,
                     "trot": float(np.mean([_near_trot(r.get("final_phases"), tolerance) for r in recs]))}
    return out


def _near_trot(phases, tolerance: float) -> bool:
    """Whether a recovery's final phases (None for a leg without footfalls) lie within ``tolerance`` of
    :data:`TROT` on RF, RH and LF (relative to LH)."""
    legs = [LEGS.index(k) for k in ("RF", "RH", "LF")]
    if phases is None or any(phases[i] is None for i in legs):
        return False
    return phase_distance([phases[i] for i in legs], TROT[legs]) <= tolerance


def trot_after_middle_loss(numbers: dict, relocked: float = 0.25, cycles: float = 5.0, trot: float = 0.8) -> bool:
    """Whether :func:`lost_leg_numbers` show the lost middle legs skipped to good effect: at least ``relocked``
    of the seeds relock within a median ``cycles`` cycles, at least ``trot`` end near the trot, and with the
    rules still seeing the lost legs fewer than half as many do."""
    skip, seen = numbers["middle legs off"], numbers[NOT_SKIPPED]
    return (skip["relocked"] >= relocked and skip["cycles"] is not None and skip["cycles"] <= cycles
            and skip["trot"] >= trot and seen["trot"] < 0.5 * skip["trot"])


MOVED_CYCLES: float = 0.25
"""How far (cycles) a leg's lift-off phase must lie from where it was before a loss for :func:`five_leg_numbers`
to count it as moved: a quarter cycle, half-way to the other tripod."""


def five_leg_numbers(perturbed: dict, level, leg: str = "RM", slower_mi: float = SLOWER_MI,
                     swing_s: float = LOST_SWING_S) -> dict:
    """Why a lost fore leg does not relock at the operating MI, from :func:`~medaextra.experiments.stiffness.
    robust_cells` run (``perturbed``) and the level floor's cell at that MI (``level``).

    Per cell that folds RF up (``"here"``: ``"one leg off"``; ``"slower"`` and ``"short"``: at MI ``slower_mi`` and
    with a ``swing_s`` swing, :func:`~medaextra.experiments.stiffness.lost_leg_keys`), its ``mi`` and ``swing_s``
    (s), and of ``leg`` (the leg behind the lost one): ``moved``, the share of seeds whose mean lift-off phase over the last window lies at least
    :data:`MOVED_CYCLES` from its phase before the loss (a seed without either counts as not moved); ``phase``
    and ``lm_phase``, the circular mean over seeds of ``leg``'s and LM's last phases (relative to LH, None
    without any); ``stance``, the stance share the networks command (mean over the legs,
    :func:`~medaextra.control.networks.network_for`); ``relocked`` and ``cycles`` as :func:`lost_leg_numbers`.
    Per level-floor cell (``"level"``: ``level``; ``"level short"``: the shorter swing): ``tripod``, the share
    of seeds locked in the tripod class; ``tcs``, the median tripod coordination strength; ``duty``, the mean
    measured stance share."""
    i, lm = LEGS.index(leg), LEGS.index("LM")
    keys = lost_leg_keys(slower_mi, swing_s)
    out = {}
    for key, name in (("here", "one leg off"), ("slower", keys["slower"]), ("short", keys["short"])):
        recs = [s.measured.recovery or {} for s in perturbed[name].seeds]
        pre, last = ([(r.get(f) or [None] * 6) for r in recs] for f in ("pre_phases", "final_phases"))
        moved = [a[i] is not None and b[i] is not None and phase_distance([a[i]], [b[i]]) >= MOVED_CYCLES
                 for a, b in zip(pre, last)]
        means = [[b[j] for b in last if b[j] is not None] for j in (i, lm)]
        params = perturbed[name].params.controller_params()
        out[key] = {**lost_leg_numbers(perturbed, (name,))[name], "moved": float(np.mean(moved)),
                    "phase": float(circular_mean(means[0])) if means[0] else None,
                    "lm_phase": float(circular_mean(means[1])) if means[1] else None,
                    "stance": float(network_for(params).duty_factor.mean()), "mi": params.mi, "swing_s": params.swing_s}
    for key, result in (("level", level), ("level short", perturbed[keys["level"]])):
        out[key] = {"tripod": class_fraction(result, "tripod"), "tcs": median_tcs(result), "duty": mean_duty(result)}
    return out


def five_legs_need_stance(numbers: dict, relocked: float = 0.5, cycles: float = 10.0, moved: float = 0.5,
                          together: float = 0.1) -> bool:
    """Whether :func:`five_leg_numbers` show five legs finding a pattern once they stand long enough: the networks
    command a stance share under 3/5 at the operating MI and at least 3/5 in both other cells (five legs then
    keep three feet down on average); with the shorter swing at least ``relocked`` more of the seeds relock,
    the median of those within ``cycles``, the leg behind the lost one moving in at most a quarter of them; at
    the slower MI at least ``moved`` more of the seeds move that leg, to within ``together`` cycle of LM's
    mean phase, and more seeds relock than at the operating MI."""
    here, slow, short = numbers["here"], numbers["slower"], numbers["short"]
    return (here["stance"] < 0.6 <= min(slow["stance"], short["stance"])
            and short["relocked"] >= here["relocked"] + relocked and short["cycles"] is not None
            and short["cycles"] <= cycles and short["moved"] <= 0.25
            and slow["moved"] >= here["moved"] + moved and slow["relocked"] > here["relocked"]
            and None not in (slow["phase"], slow["lm_phase"])
            and phase_distance([slow["phase"]], [slow["lm_phase"]]) <= together)


def short_swing_cost(numbers: dict, tcs: float = 0.08) -> bool:
    """Whether the shorter swing costs the level floor's tripod coordination strength: its median lower than the
    0.2-s swing's by at least ``tcs``."""
    a, b = numbers["level"]["tcs"], numbers["level short"]["tcs"]
    return a is not None and b is not None and b <= a - tcs


def five_leg_glue(numbers: dict) -> dict:
    """:func:`five_leg_numbers` as the prose names them: ``ol_*`` at the operating MI, ``os_*`` at the slower
    one, ``sw_*`` with the shorter swing, ``lv_*`` and ``swl_*`` the level floor with the 0.2-s and the shorter
    swing, and ``os_mi``, ``sw_s`` (the slower MI, the shorter swing in s)."""
    out = {"os_mi": (numbers["slower"]["mi"], "g"), "sw_s": (numbers["short"]["swing_s"], "g")}
    for key, name in (("ol", "here"), ("os", "slower"), ("sw", "short")):
        n = numbers[name]
        out.update({f"{key}_moved": (n["moved"], ".2f"), f"{key}_rm": _maybe(n["phase"]), f"{key}_lm": _maybe(n["lm_phase"]),
                    f"{key}_stance": (n["stance"], ".3f"), f"{key}_relocked": (n["relocked"], ".2f"),
                    f"{key}_cycles": _maybe(n["cycles"], ".1f")})
    for key, name in (("lv", "level"), ("swl", "level short")):
        n = numbers[name]
        out.update({f"{key}_tripod": (n["tripod"], ".2f"), f"{key}_tcs": _maybe(n["tcs"]), f"{key}_duty": _maybe(n["duty"])})
    return out


def targets_glue(goals, ground: dict, lost: dict) -> dict:
    """The target table's counts (``met``, ``n_goals``), :func:`ground_numbers` (``fr_locked``, ``fr_keeps``,
    ``fr_fore_only``, ``fr_both``, ``fr_off``) and :func:`lost_leg_numbers` (``ml_*``: middle legs off; ``ms_*``: not
    skipped) as the prose names them (one leg off: :func:`five_leg_glue`)."""
    g = ground
    out = {"met": (int(goals["met"].sum()), "d"), "n_goals": (len(goals), "d"),
           "fr_locked": (g["locked"], ".2f"), "fr_keeps": (g["keeps"], ".2f"), "fr_fore_only": (g["fore_only"], ".2f"),
           "fr_both": (g["both_fore"], ".2f"), "fr_off": _maybe(g["fore_off"])}
    for key, name in (("ml", "middle legs off"), ("ms", NOT_SKIPPED)):
        n = lost[name]
        out.update({f"{key}_relocked": (n["relocked"], ".2f"), f"{key}_trot": (n["trot"], ".2f"),
                    f"{key}_cycles": _maybe(n["cycles"], ".1f")})
    return out
