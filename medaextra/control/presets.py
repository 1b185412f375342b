"""The named controller parameter sets, and field-by-field changes to them.

:func:`preset` builds ``thesis``, ``corrected``, ``selforg`` and ``emergent``; every difference between
them is a named field of :class:`~medaextra.control.controller.ControllerParams`, so a chapter can switch
one ingredient at a time (:func:`with_overrides`). The simulator a preset is meant for is
:data:`medaextra.experiments.walk.SIM_PRESETS` (compliant feet for ``emergent``).
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass, replace

from medaextra.control.controller import ControllerParams
from medaextra.control.feedback import FeedbackParams, ForceParams, GateParams
from medaextra.control.forward_model import ForwardModelParams
from medaextra.validation import invalid

SELFORG_ALPHA: float = 0.03  # chapter 9: the fixed alpha of the selforg preset (its alpha scan)

EMERGENT_MI: float = 0.1  # chapter 10: the scan's operating point
EMERGENT_ALPHA: float = 0.015  # chapter 10: the operating point, among the scan's best cells (own-load gain)
EMERGENT_NEIGHBOUR_RATIO: float = 1.0 / 3.0  # chapter 10: g / alpha of the operating point (neighbour over own gain)
EMERGENT_SWING_S: float = 0.2  # Wilson 1966: the swing time stays nearly constant as insects speed up

PRESETS: tuple[str, ...] = ("thesis", "corrected", "selforg", "emergent")


def preset(name: str, alpha: float | None = None) -> ControllerParams:
    """The named parameter sets.

    ``thesis``: the original as it ran (per-leg online kernel widths, inverted forward model, all CPGs
    identical at (0, 0), the 15.6121 normalisation, the thesis network).
    ``corrected``: the fixes of the original's discrepancies (§6), each a field: the trained kernel (bug 2),
    the intended forward-model polarity (bug 3), random initial phases (bug 5), tripod-share force
    normalisation (bug 13), and the corrected network (metric trajectories, centres over one period, bug 6).
    ``selforg``: the corrected preset plus the ingredients chapter 9 studies one by one: MI 0.05,
    straight-line stance strokes (duty 0.70), the hold point aligned to late stance, each leg's force
    divided by its own standing load, the touch-down gate (hold + reset, the held foot descending at
    0.1 m/s) and a fixed alpha of :data:`SELFORG_ALPHA` (pass ``alpha`` to change it; the simulator
    should use compliant joints, ``Actuation(mode="spring")``).
    ``emergent``: the selforg preset with chapter 10's operating point: MI :data:`EMERGENT_MI`, a fixed
    swing time :data:`EMERGENT_SWING_S` (the stance share falls with MI), the ``tegotae`` rule with
    ``g = alpha x`` :data:`EMERGENT_NEIGHBOUR_RATIO` and alpha :data:`EMERGENT_ALPHA`, on compliant feet
    (:data:`medaextra.experiments.walk.SIM_PRESETS`); with ``alpha=None`` set afterwards it adapts alpha
    with the error-budget gain (``adaptation="budget"``). ``alpha=0`` is its control: every load-driven coupling is off (own and
    neighbour feedback, the touch-down hold, reset and descent), so the CPGs keep their random phases.
    """
    base = ControllerParams(alpha=alpha)
    if name == "thesis":
        return base
    if name == "corrected":
        return replace(base, network="corrected", online_kernel="trained",
                       forward_model=ForwardModelParams(polarity="intended"), initial_phases="random",
                       force=ForceParams(normalisation="tripod"))
    if name == "selforg":
        return replace(preset("corrected", alpha=SELFORG_ALPHA if alpha is None else alpha), network="aligned",
                       mi=0.05, force=ForceParams(normalisation="standing"),
                       gate=GateParams(mode="hold+reset", descent_m_s=0.1), trajectory="straight")
    if name == "emergent":
        a = EMERGENT_ALPHA if alpha is None else alpha
        p = replace(preset("selforg", alpha=a), mi=EMERGENT_MI, swing_s=EMERGENT_SWING_S, adaptation="budget",
                    feedback=FeedbackParams(rule="tegotae", neighbour_gain=neighbour_gain_for(a)))
        return uncoupled(p) if a == 0 else p
    raise invalid("preset", "name", name, ", ".join(f"'{n}'" for n in PRESETS))


def neighbour_gain_for(alpha: float, ratio: float = EMERGENT_NEIGHBOUR_RATIO) -> float:
    """The neighbour gain ``g = ratio x alpha`` (1/N) of a Tegotae cell, rounded to 6 decimals so that
    a cell's parameters (and its cache key) read the same wherever the gain is computed."""
    return round(alpha * ratio, 6)


def uncoupled(params: ControllerParams) -> ControllerParams:
    """``params`` with every load-driven coupling off: alpha 0, no neighbour load, no touch-down gate."""
    return replace(params, alpha=0.0, feedback=replace(params.feedback, neighbour_gain=0.0),
                   gate=replace(params.gate, mode="none", descent_m_s=0.0))


def with_overrides(params: ControllerParams, overrides) -> ControllerParams:
    """``params`` with ``(name, value)`` changes; a dotted name reaches into a group (``"gate.mode"``,
    ``"feedback.neighbour_gain"``). An unknown name is an error naming it."""
    for name, value in overrides:
        params = _replace_path(params, str(name).split("."), value, str(name))
    return params


def _replace_path(obj, path: list[str], value, full: str):
    known = {f.name for f in fields(obj)}
    if path[0] not in known or (len(path) > 1 and not is_dataclass(getattr(obj, path[0]))):
        raise invalid("with_overrides", "name", full, f"a field of {type(obj).__name__} ({', '.join(sorted(known))})")
    new = value if len(path) == 1 else _replace_path(getattr(obj, path[0]), path[1:], value, full)
    return replace(obj, **{path[0]: new})
