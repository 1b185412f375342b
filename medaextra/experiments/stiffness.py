"""Joint springs that stiffen with speed: chapter 12's winner (Cruse's rules) on a joint spring that follows
the CPG's MI.

At the slow end the winner forms a tetrapod only on soft joints
(:data:`medaextra.experiments.slow_end.SOFT_SPRING_NM_PER_RAD`), while its tripod at the operating MI holds
on stiff ones. :data:`SPRING_SCHEDULE` joins the two: a spring per MI, interpolated linearly between knots
(:func:`scheduled_spring`). Its cells (:func:`scheduled_cell`) are the winner's mechanism cells with that
one :class:`~medaextra.sim.physics.SimParams` change and the partners' half-cycle target where the stance share
is under 2/3 (:data:`~medaextra.control.presets.PARTNER_TARGET`: on the springs alone the locked tripods turn
more, :func:`partner_numbers`); the preset ``scheduled`` (:data:`medaextra.control.presets.REGISTRY`) is the
same body, its cell at any MI resolving to the same parameters (``medaextra selforg --preset scheduled --mi
MI``); without the target, each MI reruns as ``medaextra selforg --mechanism "Cruse's rules" --mi MI --sim-set
actuation.spring_nm_per_rad=K``.

The knots (:data:`~medaextra.control.presets.SPRING_SCHEDULE`, MI and N m/rad) are the book's choice from
scans of Cruse's rules on 20 seeds x 20 s, the share of seeds in the class named (``medaextra selforg
--mechanism "Cruse's rules" --mi MI --seeds 20 --seconds 20 --sim-set actuation.spring_nm_per_rad=K``): at MI
0.04 and 0.05 a spring of 80 gives the tetrapod in 0.70 and 0.80 (the body's 200 none at MI 0.04, 12 seeds);
at MI 0.065 80 gives the tripod in 0.65; at MI 0.08 the schedule's 107.9 the tripod in 0.75 (140 in 0.15); at
MI 0.1 145 the tripod in 1.00 (median TCS 0.75; the body's 200 also 1.00, TCS 0.68); at MI 0.13 320 the
tripod in 0.75 (TCS 0.80), where 200, 260 (15-s walks), 400 and 500 give 0.60, 0.70, 0.00 and 0.00.

The preset ``adapted`` replaces the knots by a learner with one setting for every MI
(:mod:`medaextra.control.impedance`); :func:`adapted_numbers`, :func:`adapted_claim`, :func:`adapted_glue` and
:func:`adapted_table` read its sweep beside the schedule's.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from medaextra.analysis.stats import separated, shares_separated
from medaextra.control.networks import network_for
from medaextra.control.presets import PARTNER_TARGET, SPRING_SCHEDULE, scheduled_value
from medaextra.experiments.coordination import mechanism_row, winner_cells
from medaextra.experiments.emergence import listed, open_loop_tripod
from medaextra.experiments.selforg import Cell
from medaextra.experiments.slow_end import on_springs
from medaextra.experiments.targets import SPEED_CLASS_SHARE, class_fraction, mean_duty, ratio
from medaextra.sim.physics import Actuation
from medaextra.validation import invalid

def scheduled_spring(mi: float, schedule: tuple[tuple[float, float], ...] = SPRING_SCHEDULE) -> float:
    """The joint spring (N m/rad) of ``schedule`` at MI ``mi``: linear between the knots, the first knot's spring
    below it and the last's above it (:func:`~medaextra.control.presets.scheduled_value`). Knots: (MI, spring)
    pairs, MIs strictly rising, springs positive and at most a rigid joint's (:class:`~medaextra.sim.physics.Actuation`'s
    bound)."""
    spring = scheduled_value(schedule, mi, "scheduled_spring")
    if not all(0.0 < float(k) <= 1e5 for _, k in schedule):
        raise invalid("scheduled_spring", "schedule", schedule, "springs above 0 and at most 1e5 N m/rad")
    return spring


def scheduled_cell(mi: float, seconds: float, schedule: tuple[tuple[float, float], ...] = SPRING_SCHEDULE,
                   partners: bool = True) -> Cell:
    """The winner (the mechanism "Cruse's rules") at MI ``mi`` on walks of ``seconds``, its joint spring
    :func:`scheduled_spring` of ``mi`` and, with ``partners``, the partners' half-cycle target
    (:data:`~medaextra.control.presets.PARTNER_TARGET`): the cell of the preset ``scheduled``. Without it,
    the winner on the scheduled springs alone."""
    cell = on_springs(mi, seconds, scheduled_spring(mi, schedule))
    return replace(cell, overrides=cell.overrides + PARTNER_TARGET) if partners else cell


def scheduled_control(mi: float, seconds: float, schedule: tuple[tuple[float, float], ...] = SPRING_SCHEDULE) -> Cell:
    """The uncoupled control on the scheduled body at MI ``mi``: the ``emergent`` preset at alpha 0 (every
    coupling between the legs off, :func:`~medaextra.control.presets.uncoupled`) on the joint spring
    :func:`scheduled_spring` of ``mi``, the simulator of ``Cell(preset="scheduled", mi=mi)``. (The preset
    ``scheduled`` at alpha 0 is the preset itself: Cruse's rules feed no load into the CPGs.)"""
    return Cell(preset="emergent", alpha=0.0, mi=mi, seconds=seconds,
                sim_overrides=(("actuation.spring_nm_per_rad", scheduled_spring(mi, schedule)),))


NOT_SKIPPED: str = "middle legs off, not skipped"
"""The key of :func:`robust_cells`' control for a lost leg: both middle legs off, the rules still seeing them."""


SLOWER_MI: float = 0.08
"""The sweep's MI below the operating one, where :func:`robust_cells` folds RF up as well: why a lost fore leg
does not relock at MI 0.1 (chapter 12, :func:`~medaextra.experiments.coordination_report.five_leg_numbers`)."""
LOST_SWING_S: float = 0.17
"""A swing (s) that raises the networks' stance share at MI 0.1 from 0.575 to 0.625, that of MI 0.08 (the book's
choice from trial runs of RF folded up, 12 seeds: 0.15 s relocked 6, 0.17 s 11, the 0.2-s swing none)."""


def lost_leg_keys(slower_mi: float = SLOWER_MI, swing_s: float = LOST_SWING_S) -> dict[str, str]:
    """The keys of :func:`robust_cells`' cells on why a lost fore leg does not relock: ``slower``, RF folded up at
    MI ``slower_mi``; ``short``, at the operating MI with a ``swing_s`` swing; ``level``, that swing on the
    level floor with every leg."""
    return {"slower": f"one leg off, MI {slower_mi:g}", "short": f"one leg off, {swing_s:g}-s swing",
            "level": f"level floor, {swing_s:g}-s swing"}


def robust_cells(mi: float, seconds: float, slower_mi: float | None = SLOWER_MI,
                 swing_s: float = LOST_SWING_S) -> dict[str, Cell]:
    """The preset ``scheduled`` perturbed at MI ``mi`` on walks of ``seconds`` (the cells of
    :func:`~medaextra.experiments.coordination.winner_cells`, perturbed halfway); :data:`NOT_SKIPPED`, its
    middle legs off with Cruse's rules never skipping a lost leg
    (``CoordinationParams.absent_after_cycles = 0``); RF folded up as in ``"one leg off"`` at MI ``slower_mi``
    and, at MI ``mi``, with a ``swing_s`` swing, and that swing on the level floor (keys :func:`lost_leg_keys`;
    none of the three if ``slower_mi`` is None); and its ``"uncoupled control"`` (:func:`scheduled_control`)."""
    cells = {k: replace(c, mi=mi, seconds=seconds) for k, c in winner_cells(seconds / 2, preset="scheduled").items()}
    seen = replace(cells["middle legs off"], overrides=(("coordination.absent_after_cycles", 0.0),))
    lost = {}
    if slower_mi is not None:
        keys, one = lost_leg_keys(slower_mi, swing_s), cells["one leg off"]
        short = replace(one, overrides=one.overrides + (("swing_s", swing_s),))
        lost = {keys["slower"]: replace(one, mi=slower_mi), keys["short"]: short,
                keys["level"]: replace(short, perturbation=())}
    return {**cells, NOT_SKIPPED: seen, **lost, "uncoupled control": scheduled_control(mi, seconds)}


def cot_ratio(result, mi: float, seconds: float) -> float | None:
    """The median cost of transport of a scheduled cell's seeds (``result``, at MI ``mi``) over the open-loop
    tripod's on the same springs (:func:`~medaextra.experiments.emergence.open_loop_tripod`, ``seconds`` s)."""
    tripod = open_loop_tripod(seconds, mi=mi, body="scheduled")
    return ratio(mechanism_row(result)["CoT"], tripod.cost_of_transport)


SHOWN: tuple[str, ...] = ("spring [N m/rad]", "locked", "class", "in class", "convergence [cycles]", "TCS", "duty",
                          "speed [BL/s]", "straight")
"""The columns of :func:`schedule_table`."""


def schedule_table(sweep: dict) -> pd.DataFrame:
    """The scheduled sweep (``sweep``: MI -> result of :func:`scheduled_cell`, in MI order), one row per MI
    (labelled as the text writes it, ``"0.065"``): the spring and the mechanism table's columns
    (:func:`~medaextra.experiments.coordination.mechanism_row`) named in :data:`SHOWN`."""
    rows = {mi: {"spring [N m/rad]": _spring_of(r.params), **mechanism_row(r)} for mi, r in sweep.items()}
    frame = pd.DataFrame.from_dict(rows, orient="index")[list(SHOWN)]
    frame.index = pd.Index([f"{mi:g}" for mi in frame.index], name="MI")  # as the text writes them, also as columns
    return frame


def _spring_of(cell: Cell) -> float:
    return float(cell.sim_params().actuation.spring_nm_per_rad)


def schedule_numbers(sweep: dict, fixed: dict, operating_mi: float, target: float = SPEED_CLASS_SHARE) -> dict:
    """What chapter 12 claims of the scheduled sweep (``sweep``: MI -> result; ``fixed``: the same on the body's
    springs, its fastest MI the sweep's): ``slow`` (the share of seeds in the tetrapod or wave class at the
    slowest MI), ``fast`` (in the tripod class at the fastest; ``fixed_fast`` the same on the body's springs),
    ``operating`` (in the tripod at ``operating_mi``), ``duty`` (the measured stance share per MI), the
    majority classes at both ends (``slow_class``, ``fast_class``) and each end's distance to ``target``
    (``slow_gap``, ``fast_gap``: 0 when met)."""
    mis = sorted(sweep)
    slow, fast = sweep[mis[0]], sweep[mis[-1]]
    shares = {"slow": class_fraction(slow, ("tetrapod", "wave")), "fast": class_fraction(fast, "tripod"),
              "operating": class_fraction(sweep[operating_mi], "tripod"),
              "fixed_fast": class_fraction(fixed[mis[-1]], "tripod")}
    return {**shares, "duty": [mean_duty(sweep[mi]) for mi in mis],
            "slow_class": slow.agreement("measured").majority_class, "fast_class": fast.agreement("measured").majority_class,
            "slow_gap": max(0.0, target - shares["slow"]), "fast_gap": max(0.0, target - shares["fast"])}


def schedule_glue(numbers: dict, target: float = SPEED_CLASS_SHARE) -> dict:
    """:func:`schedule_numbers` as chapter 12's text names them, for :func:`medaextra.notebook.glue_all`, with the
    knots and the body's spring (a class as "the tetrapod", or "no canonical class")."""
    def verdict(gap):
        return "met" if gap == 0 else f"missed by {gap:.2f}"

    return {"sched_knots": (", ".join(f"{k:g} at MI {m:g}" for m, k in SPRING_SCHEDULE), None),
            "sched_body": (Actuation().spring_nm_per_rad, "g"),
            "sched_slow": (numbers["slow"], ".2f"), "sched_fast": (numbers["fast"], ".2f"),
            "sched_op": (numbers["operating"], ".2f"), "sched_fixed_fast": (numbers["fixed_fast"], ".2f"),
            "sched_slow_class": (_named(numbers["slow_class"]), None), "sched_fast_class": (_named(numbers["fast_class"]), None),
            "sched_duty_slow": (numbers["duty"][0], ".2f"), "sched_duty_fast": (numbers["duty"][-1], ".2f"),
            "sched_target": (f"{target:g} of the seeds: at the slow end {verdict(numbers['slow_gap'])}, at the fast end "
                             f"{verdict(numbers['fast_gap'])}", None)}


def _named(gait_class: str | None) -> str:
    return f"the {gait_class}" if gait_class else "no canonical class"


ADAPTED_SHOWN: tuple[str, ...] = ("learnt spring [N m/rad]", "scheduled spring", "locked", "class", "in class",
                                  "convergence [cycles]", "TCS", "duty", "speed [BL/s]")
"""The columns of :func:`adapted_table`."""


def adapted_table(sweep: dict) -> pd.DataFrame:
    """The preset ``adapted`` over the MI sweep (``sweep``: MI -> result, in MI order), one row per MI: the
    median over the seeds of the springs' final stiffness (:mod:`medaextra.control.impedance`), the
    scheduled spring at that MI, and the mechanism table's columns named in :data:`ADAPTED_SHOWN`."""
    rows = {mi: {"learnt spring [N m/rad]": _median(r.stiffness_final()), "scheduled spring": scheduled_spring(mi),
                 **mechanism_row(r)} for mi, r in sweep.items()}
    frame = pd.DataFrame.from_dict(rows, orient="index")[list(ADAPTED_SHOWN)]
    frame.index = pd.Index([f"{mi:g}" for mi in frame.index], name="MI")
    return frame


def _median(values) -> float | None:
    return float(pd.Series(values).median()) if len(values) else None


def adapted_numbers(sweep: dict) -> dict:
    """What chapter 12 claims of the ``adapted`` sweep (MI -> result, in MI order): the learner's settings
    (``params``, :class:`~medaextra.control.impedance.ImpedanceParams`, the slowest cell's), the median learnt
    spring per MI (``springs``) and the seeds' largest over smallest at each (``spread``), the slowest MI's share
    of seeds in the tetrapod or wave class (``slow``), each MI's share in its majority canonical class
    (``shares``; 0 without one) and class (``classes``), their worst (``worst``) and the distance of that to
    :data:`~medaextra.experiments.targets.SPEED_CLASS_SHARE` (``gap``, 0 when met)."""
    mis = sorted(sweep)
    params = sweep[mis[0]].params.controller_params().impedance
    finals = [sweep[mi].stiffness_final() for mi in mis]
    shares = [sweep[mi].agreement("measured").majority_fraction for mi in mis]
    return {"mis": mis, "params": params, "springs": [_median(k) for k in finals],
            "slow": class_fraction(sweep[mis[0]], ("tetrapod", "wave")),
            "spread": [float(k.max() / k.min()) if len(k) else None for k in finals],
            "classes": [sweep[mi].agreement("measured").majority_class for mi in mis], "shares": shares,
            "worst": min(shares), "gap": max(0.0, SPEED_CLASS_SHARE - min(shares))}


def adapted_claim(numbers: dict, bound_tolerance: float = 0.05, rise_min: float = 2.0, short_of: float = 0.8) -> bool:
    """Chapter 12's claim on the learnt springs of :func:`adapted_numbers`: at the slowest MI the median seed's
    lies within ``bound_tolerance`` (a share) of the lower bound, at the fastest it is over ``rise_min`` times
    that, and still under ``short_of`` times the scheduled spring at the fastest MI."""
    s, low = numbers["springs"], numbers["params"].low_nm_per_rad
    if None in (s[0], s[-1]):
        return False
    return bool(s[0] <= low * (1 + bound_tolerance) and s[-1] > rise_min * s[0]
                and s[-1] < short_of * scheduled_spring(numbers["mis"][-1]))


def adapted_glue(numbers: dict, scheduled: dict, n_seeds: int) -> dict:
    """:func:`adapted_numbers` and the learner's settings as chapter 12's text names them, for
    :func:`medaextra.notebook.glue_all`, with the slowest MI's share in the tetrapod or wave class against the
    scheduled springs' (``scheduled``: :func:`schedule_numbers`, ``n_seeds`` seeds each)."""
    def listed(values, fmt):
        return ", ".join("-" if v is None else format(v, fmt) for v in values)

    params = numbers["params"]
    worst_mi = numbers["mis"][numbers["shares"].index(numbers["worst"])]
    return {"ad_rate": (params.rate_per_s, "g"), "ad_u": (params.target, "g"), "ad_start": (params.start_nm_per_rad, "g"),
            "ad_low": (params.low_nm_per_rad, "g"), "ad_high": (params.high_nm_per_rad, "g"),
            "ad_mis": (listed(numbers["mis"], "g"), None), "ad_springs": (listed(numbers["springs"], ".0f"), None),
            "ad_sched": (listed([scheduled_spring(mi) for mi in numbers["mis"]], ".0f"), None),
            "ad_spread": (max(s for s in numbers["spread"] if s is not None), ".2f"),
            "ad_classes": ("; ".join(f"MI {mi:g}: {_named(c) if c else 'none'} ({s:.2f})"
                                     for mi, c, s in zip(numbers["mis"], numbers["classes"], numbers["shares"])), None),
            "ad_share": (SPEED_CLASS_SHARE, "g"),
            "ad_worst": (numbers["worst"], ".2f"), "ad_worst_mi": (worst_mi, "g"),
            "ad_target": ("met" if numbers["gap"] == 0 else f"missed by {numbers['gap']:.2f}", None),
            "ad_slow": (numbers["slow"], ".2f"), "ad_slow_vs": (_versus(numbers["slow"], scheduled["slow"], n_seeds), None)}


def _versus(share: float, other: float, n_seeds: int) -> str:
    """How a share compares with another of as many seeds, in words: by more than chance or not."""
    if share == other:
        return "the same share"
    word, apart = ("fewer", shares_separated(share, n_seeds, other, n_seeds)) if share < other else \
        ("more", shares_separated(other, n_seeds, share, n_seeds))
    return f"{word}, {'by more than chance' if apart else 'though not by more than chance'}"


def heading_rates(result) -> np.ndarray:
    """The seeds' heading rates after the feedback onset, deg/s (:attr:`~medaextra.experiments.results.SeedResult.heading_rate_deg_s`;
    a seed that fell has none and is left out)."""
    return np.array([s.heading_rate_deg_s for s in result.seeds if s.heading_rate_deg_s is not None], float)


def same_walks(a, b) -> bool:
    """Whether two results' seeds walked alike: the same seeds, speeds, heading rates and measured lift-off
    phases, bit for bit (two cells whose parameters differ only where they act alike)."""
    def walks(r):
        return [(s.seed, s.speed_bl_s, s.heading_rate_deg_s, s.measured.mean_phases) for s in r.seeds]
    return walks(a) == walks(b)


def partner_numbers(sweep: dict, without, operating_mi: float, slow_twin) -> dict:
    """What chapter 12 claims of the partners' half-cycle target (:data:`~medaextra.control.presets.PARTNER_TARGET`)
    on the scheduled springs.

    Parameters
    ----------
    sweep : MI -> result of the preset ``scheduled`` (in MI order)
    without : the result of :func:`scheduled_cell` at ``operating_mi`` with ``partners=False``, on the same seeds
    slow_twin : the result of the springs alone at the sweep's slowest MI (the slow end's softer cell), same seeds

    Returns
    -------
    dict
        ``weight``, ``bound`` (the target's weight and stance-share bound); ``off_at``, the MIs of ``sweep``
        whose legs' stance share (the network's) is at or above the bound, where the target acts on no leg;
        ``slow_same``: the slowest MI's walks are those of ``slow_twin`` (:func:`same_walks`); at
        ``operating_mi`` with and without the target: ``median`` heading rate (deg/s), ``straight`` share
        (under 1 deg/s) and ``tripod`` share, each a pair (with, without); ``separated``: the rates with the
        target lie below those without by more than the seed-to-seed spread
        (:func:`~medaextra.analysis.stats.separated`, medians).
    """
    mis = sorted(sweep)
    coordination = sweep[mis[0]].params.controller_params().coordination
    duty = {mi: float(network_for(sweep[mi].params.controller_params()).duty_factor.min()) for mi in mis}
    here = sweep[operating_mi]
    rates = (heading_rates(here), heading_rates(without))
    return {"weight": coordination.antiphase_weight, "bound": coordination.antiphase_max_duty,
            "off_at": [mi for mi in mis if duty[mi] >= coordination.antiphase_max_duty],
            "slow_same": same_walks(sweep[mis[0]], slow_twin),
            "median": tuple(float(np.median(r)) if len(r) else None for r in rates),
            "straight": (here.straight_fraction(), without.straight_fraction()),
            "tripod": (class_fraction(here, "tripod"), class_fraction(without, "tripod")),
            "separated": separated(rates[0], rates[1])}


def partner_glue(numbers: dict, operating_mi: float) -> dict:
    """:func:`partner_numbers` as chapter 12's text names them, for :func:`medaextra.notebook.glue_all`."""
    n = numbers
    return {"pt_weight": (n["weight"], "g"), "pt_bound": (n["bound"], ".2f"), "pt_mi": (operating_mi, "g"),
            "pt_off": (listed([f"{mi:g}" for mi in n["off_at"]]), None),
            "pt_rate": (n["median"][0], ".2f"), "pt_rate_alone": (n["median"][1], ".2f"),
            "pt_straight": (n["straight"][0], ".2f"), "pt_straight_alone": (n["straight"][1], ".2f"),
            "pt_tripod": (n["tripod"][0], ".2f"), "pt_tripod_alone": (n["tripod"][1], ".2f"),
            "pt_verdict": ("lower by more than the seed-to-seed spread" if n["separated"] else
                           "not lower by more than the seed-to-seed spread", None)}
