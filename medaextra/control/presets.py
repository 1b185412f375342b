"""The named presets: a controller and the simulator it is meant for, each one entry of :data:`REGISTRY`.

A preset is a base preset plus named changes, as data: dotted ``(field, value)`` pairs of
:class:`~medaextra.control.controller.ControllerParams` (``"gate.mode"`` reaches into a group) and of
:class:`~medaextra.sim.physics.SimParams` (applied by :func:`medaextra.experiments.walk.sim_for`; this
module only holds them, the control layer does not import the simulator). Every difference between
two presets is a named field, so a chapter can switch one ingredient at a time (:func:`with_overrides`),
and a new preset is one new entry.

:func:`preset` builds the controller half. Its ``alpha``: left out (None), the preset's own; a number,
a fixed feedback strength; :data:`ADAPTIVE`, set each tick by the preset's adaptation rule.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from medaextra.control.controller import ADAPTIVE, ControllerParams
from medaextra.validation import invalid, is_real, replaced

SELFORG_ALPHA: float = 0.03  # chapter 9: the fixed alpha of the selforg preset (its alpha scan)

EMERGENT_MI: float = 0.1  # chapter 10: the scan's operating point
EMERGENT_ALPHA: float = 0.015  # chapter 10: the operating point, among the scan's best cells (own-load gain)
EMERGENT_NEIGHBOUR_RATIO: float = 1.0 / 3.0  # chapter 10: g / alpha of the operating point (neighbour over own gain)
EMERGENT_SWING_S: float = 0.2  # Wilson 1966: the swing time stays nearly constant as insects speed up

SOFT_FOOT_STIFFNESS_N_M: float = 2e4  # chapter 9: compliant foot contacts (a foot sinks about 1.5 mm standing)
SOFT_FOOT_DAMPING_N_S_M: float = 600.0  # chapter 9: a little over critical, 2 sqrt(k m) = 490 N s/m for m = 18 kg / 6
SOFT_FEET: tuple = (("foot_stiffness_n_m", SOFT_FOOT_STIFFNESS_N_M), ("foot_damping_n_s_m", SOFT_FOOT_DAMPING_N_S_M))
"""SimParams changes for compliant foot contacts (chapter 9: a stance foot that stays loaded)."""

COMPLIANT_JOINTS: tuple = (("actuation.mode", "spring"),)
"""SimParams change for spring + damper joints (chapter 9)."""

PARTNER_TARGET: tuple = (("coordination.antiphase_weight", 0.5), ("coordination.antiphase_max_duty", 2.0 / 3.0))
"""ControllerParams changes of the ``scheduled`` preset on top of its base: Cruse's rules with the partners'
half-cycle target, where the stance share allows no tetrapod (under 2/3). The weight is the book's choice, from
trial runs for chapter 12 outside its build (12 seeds x 20 s on the scheduled springs: at MI 0.1 weights 0.5 and 1
both brought every seed under 1 deg/s; at MI 0.13 weight 1 left 10 of the 12 unlocked). Weight 1 with the target
off under a stance share of 1/2 (chapter 12 in full, once) drew the tripods' lift-offs closer (median TCS 0.75
against 0.68) but cost robustness: at friction 1.0 4 of the 12 seeds locked (weight 0.5: 11), and without the
middle legs 7 relocked, the median seed in 7 cycles (0.5: 11, in 2)."""

SPRING_SCHEDULE: tuple[tuple[float, float], ...] = ((0.065, 80.0), (0.1, 145.0), (0.13, 320.0))
"""(MI, joint spring in N m/rad) knots of the ``scheduled`` preset, the book's choice (chapter 12; the scans it
comes from: :mod:`medaextra.experiments.stiffness`): soft up to the first knot, stiffer with every step of MI
up to the last, constant beyond (:func:`scheduled_value`)."""


@dataclass(frozen=True)
class Preset:
    """One named preset: what it changes on top of its base.

    Attributes
    ----------
    base : str or None
        The preset it starts from (None: :class:`ControllerParams` and ``SimParams`` defaults, the thesis).
    controller : tuple of (name, value)
        Dotted ControllerParams changes, the preset's own ``alpha`` among them when it has a fixed one.
    sim : tuple of (name, value)
        Dotted SimParams changes on top of the base's.
    neighbour_ratio : float or None
        When set, the neighbour gain follows the own-load gain: ``g = ratio x alpha``
        (:func:`neighbour_gain_for`; for an adaptive alpha, ``ratio x`` the preset's own alpha), and
        ``alpha = 0`` is the uncoupled control (:func:`uncoupled`).
    sim_schedule : tuple of (name, knots)
        Dotted SimParams fields that follow the controller's MI: ``knots`` are (MI, value) pairs,
        the value linear between them (:func:`scheduled_value`); applied after ``sim``.
    about : str
        One line for tables and ``--help``.
    """

    base: str | None
    controller: tuple = ()
    sim: tuple = ()
    neighbour_ratio: float | None = None
    sim_schedule: tuple = ()
    about: str = ""


REGISTRY: dict[str, Preset] = {
    "thesis": Preset(None, about="the original as it ran (per-leg online kernel widths, inverted forward model, "
                                 "all CPGs identical at (0, 0), the 15.6121 normalisation, the thesis network)"),
    "corrected": Preset("thesis", controller=(
        ("network", "corrected"),  # metric trajectories, centres over one period (bug 6)
        ("online_kernel", "trained"),  # bug 2
        ("forward_model.polarity", "intended"),  # bug 3
        ("initial_phases", "random"),  # bug 5
        ("force.normalisation", "tripod"),  # bug 13
    ), about="the fixes of the original's discrepancies (§6), one field each"),
    "selforg": Preset("corrected", controller=(
        ("alpha", SELFORG_ALPHA), ("network", "aligned"), ("mi", 0.05), ("force.normalisation", "standing"),
        ("gate.mode", "hold+reset"), ("gate.descent_m_s", 0.1), ("trajectory", "straight"),
    ), sim=COMPLIANT_JOINTS, about="chapter 9's ingredients: straight strokes, the hold point at late stance, "
                                   "per-leg force normalisation, the touch-down gate, compliant joints"),
    "emergent": Preset("selforg", controller=(
        ("alpha", EMERGENT_ALPHA), ("mi", EMERGENT_MI), ("swing_s", EMERGENT_SWING_S), ("adaptation", "budget"),
        ("feedback.rule", "tegotae"),
    ), sim=SOFT_FEET, neighbour_ratio=EMERGENT_NEIGHBOUR_RATIO,
        about="chapter 10's operating point: Tegotae neighbour load, a fixed swing time, compliant feet"),
    "coordinated": Preset("selforg", controller=(
        ("alpha", 0.0), ("mi", EMERGENT_MI), ("swing_s", EMERGENT_SWING_S), ("adaptation", "budget"),
        ("coordination.rule", "cruse"),
    ), sim=SOFT_FEET, about="chapter 12's winner: Cruse's rules 1-3 on the step phase and the touch-down gate, no "
                            "load into the CPGs, on chapter 10's body (its control: emergent at alpha 0)"),
    "scheduled": Preset("coordinated", controller=PARTNER_TARGET,
                        sim_schedule=(("actuation.spring_nm_per_rad", SPRING_SCHEDULE),),
                        about="chapter 12's winner on joint springs that stiffen with speed (SPRING_SCHEDULE: "
                              "80 N m/rad up to MI 0.065, 145 at 0.1, 320 at 0.13), its partners held half a cycle "
                              "apart where the stance share is under 2/3 (PARTNER_TARGET)"),
    "adapted": Preset("coordinated", controller=(("impedance.rule", "stance"),),
                      about="chapter 12's winner on joint springs that learn their stiffness, one setting for every "
                            "MI: softer while feet lose their load in commanded stance (medaextra.control.impedance)"),
}
"""Every preset, by name (a new preset is one entry; the command line offers these names)."""

PRESETS: tuple[str, ...] = tuple(REGISTRY)

PHASE_ONLY: tuple = (("alpha", 0.0), ("feedback.rule", "local"), ("feedback.neighbour_gain", 0.0))
"""No load into the CPG's input: a phase mechanism alone (the touch-down gate of the body stays)."""

PARTNERS_HALF_A_CYCLE: tuple = (("coordination.rule", "cruse"), ("coordination.antiphase_weight", 2.0),
                                 ("coordination.rule2_contra", 0.0), ("coordination.rule3_contra", 0.0))
"""Cruse's rules whose contralateral excitation is the half-cycle target alone (weight 2, the book's choice: in
the reduced model at MI 0.02, weight 1 put 0.91 and weight 2 0.99 of 200 random starts in the wave)."""

MECHANISMS: dict[str, tuple[str, tuple]] = {
    "own load": ("the thesis's rule: each leg's own load into its CPG (alpha F_i)",
                 (("feedback.rule", "local"),)),
    "additive Tegotae": ("chapter 10: own load minus weighted neighbour load, into the CPG", ()),
    "Tegotae on the phase": ("Owaki's form on the step phase, the hold at late stance, Owaki's weights",
                             PHASE_ONLY + (("coordination.rule", "tegotae"), ("coordination.weighting", "owaki"))),
    "Tegotae, back to front": ("the same, weights normalised per leg, the leg behind weighing most",
                               PHASE_ONLY + (("coordination.rule", "tegotae"),
                                             ("coordination.weighting", "back-to-front"))),
    "touch-down reset": ("the phase set to touch-down when the low-passed load rises (hysteresis)",
                         PHASE_ONLY + (("coordination.reset", True), ("gate.mode", "none"),
                                       ("gate.descent_m_s", 0.0))),
    "Cruse's rules": ("rules 1-3 on the phase (no load), with the body's touch-down gate: the coordinated preset",
                      PHASE_ONLY + (("coordination.rule", "cruse"),)),
    "Cruse, no gate": ("the same without the touch-down hold and reset",
                       PHASE_ONLY + (("coordination.rule", "cruse"), ("gate.mode", "none"), ("gate.descent_m_s", 0.0))),
    "Cruse, noise-free design": ("rule 2 delayed 50 ms, no contralateral excitation: best in the noise-free model",
                                 PHASE_ONLY + (("coordination.rule", "cruse"), ("coordination.rule2_delay_s", 0.05),
                                               ("coordination.rule2_contra", 0.0), ("coordination.rule3_contra", 0.0))),
    "Cruse, partners half a cycle apart": ("Cruse's rules with the partners' excitation replaced by a half-cycle target",
                                           PHASE_ONLY + PARTNERS_HALF_A_CYCLE),
    "Cruse + reset": ("Cruse's rules with the hysteresis reset instead of the gate",
                      PHASE_ONLY + (("coordination.rule", "cruse"), ("coordination.reset", True), ("gate.mode", "none"),
                                    ("gate.descent_m_s", 0.0))),
    "Cruse + Tegotae": ("Cruse's rules and Tegotae on the phase (back to front)",
                        PHASE_ONLY + (("coordination.rule", "tegotae+cruse"),)),
}
"""Chapter 12's coordination mechanisms on one body: name -> (one line, ControllerParams changes on the
``emergent`` preset; :func:`medaextra.experiments.coordination.mechanism_cell` makes the cell)."""


def chain(name: str) -> list[Preset]:
    """The entries from the root preset down to ``name``."""
    if name not in REGISTRY:
        raise invalid("preset", "name", name, ", ".join(f"'{n}'" for n in PRESETS))
    out = []
    while name is not None:
        out.insert(0, REGISTRY[name])
        name = REGISTRY[name].base
    return out


def preset(name: str, alpha: float | str | None = None) -> ControllerParams:
    """The controller half of the preset ``name`` (:data:`REGISTRY`).

    Parameters
    ----------
    name : str
        ``thesis``: the original as it ran. ``corrected``: its discrepancies fixed, one field each.
        ``selforg``: chapter 9's ingredients and a fixed alpha of :data:`SELFORG_ALPHA` (meant for
        compliant joints). ``emergent``: chapter 10's operating point: MI :data:`EMERGENT_MI`, a fixed
        swing time :data:`EMERGENT_SWING_S` (the stance share falls with MI), the ``tegotae`` rule with
        ``g = alpha x`` :data:`EMERGENT_NEIGHBOUR_RATIO`, alpha :data:`EMERGENT_ALPHA`, the error-budget
        gain when adaptive, on compliant feet; ``alpha=0`` is its control, every load-driven coupling off
        (own and neighbour feedback, the touch-down hold, reset and descent). ``coordinated``: chapter
        12's winner on the ``emergent`` preset's body (the same MI, swing time and feet), Cruse's rules
        on the step phase (:mod:`medaextra.control.coordination`) with the touch-down gate and no load
        into the CPGs: its alpha is 0 (so ``alpha=0`` is the preset itself), its control is ``emergent``
        at ``alpha=0``.
    alpha : float, ADAPTIVE or None
        None: the preset's own (adaptive for ``thesis`` and ``corrected``); a number: fixed;
        :data:`ADAPTIVE`: adapted by the preset's ``adaptation`` rule.
    """
    entries = chain(name)
    params = ControllerParams()
    for entry in entries:
        params = replaced(params, entry.controller, "preset")
    own = params.alpha
    if alpha is not None:
        params = replace(params, alpha=alpha)  # ControllerParams checks it
    ratio = next((e.neighbour_ratio for e in reversed(entries) if e.neighbour_ratio is not None), None)
    if ratio is None:
        return params
    if params.alpha == 0:
        return uncoupled(params)
    gain_of = own if params.alpha == ADAPTIVE else params.alpha
    return replace(params, feedback=replace(params.feedback, neighbour_gain=neighbour_gain_for(gain_of, ratio)))


def sim_changes(name: str, mi: float | None = None) -> tuple:
    """The dotted SimParams changes of the preset ``name``, its bases' first, then its scheduled fields at
    the controller's MI ``mi`` (None: the preset's own MI; :attr:`Preset.sim_schedule`)."""
    entries = chain(name)
    fixed = tuple(change for entry in entries for change in entry.sim)
    schedule = [item for entry in entries for item in entry.sim_schedule]
    if not schedule:
        return fixed
    at = preset(name).mi if mi is None else mi
    return fixed + tuple((field, scheduled_value(knots, at, f"sim_changes({name!r})")) for field, knots in schedule)


def scheduled_value(knots, mi: float, owner: str = "scheduled_value") -> float:
    """The value of a schedule at MI ``mi``: ``knots`` are (MI, value) pairs of numbers, MIs positive and
    strictly rising; linear between knots, the first knot's value below it and the last's above. A bad
    schedule or MI is an error naming ``owner``'s field."""
    try:
        pairs = [(m, v) for m, v in knots]
    except (TypeError, ValueError):
        pairs = None
    if pairs is None or not all(is_real(m) and is_real(v) for m, v in pairs):
        raise invalid(owner, "schedule", knots, "(MI, value) pairs of numbers")
    mis, values = [float(m) for m, _ in pairs], [float(v) for _, v in pairs]
    if not mis or any(b <= a for a, b in zip(mis, mis[1:])) or not all(math.isfinite(m) and m > 0 for m in mis):
        raise invalid(owner, "schedule", knots, "at least one knot, its MIs positive and strictly rising")
    if not all(math.isfinite(v) for v in values):
        raise invalid(owner, "schedule", knots, "finite values")
    if not (is_real(mi) and math.isfinite(float(mi)) and mi > 0):
        raise invalid(owner, "mi", mi, "a positive finite number")
    return float(np.interp(float(mi), mis, values))


def neighbour_gain_for(alpha: float, ratio: float = EMERGENT_NEIGHBOUR_RATIO) -> float:
    """The neighbour gain ``g = ratio x alpha`` (1/N) of a Tegotae cell, rounded to 6 decimals so that
    a cell's parameters (and its cache key) read the same wherever the gain is computed."""
    return round(alpha * ratio, 6)


def neighbour_rule(gain: float, rule: str = "neighbour") -> tuple:
    """The ControllerParams overrides of a neighbour-load rule at gain ``gain`` (chapter 9's cells)."""
    return ("feedback.rule", rule), ("feedback.neighbour_gain", gain)


def uncoupled(params: ControllerParams) -> ControllerParams:
    """``params`` with every coupling between the legs off: alpha 0, no neighbour load, no touch-down gate,
    no phase mechanism."""
    return replace(params, alpha=0.0, feedback=replace(params.feedback, neighbour_gain=0.0),
                   gate=replace(params.gate, mode="none", descent_m_s=0.0),
                   coordination=replace(params.coordination, rule="none", reset=False))


def with_overrides(params: ControllerParams, overrides) -> ControllerParams:
    """``params`` with ``(name, value)`` changes; a dotted name reaches into a group (``"gate.mode"``,
    ``"feedback.neighbour_gain"``). An unknown name is an error naming it."""
    return replaced(params, overrides, "with_overrides")
