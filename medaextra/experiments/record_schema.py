"""The schema of one seed's flat record (:meth:`medaextra.experiments.results.SeedResult.to_json`).

A record comes back from the result cache, which anyone who can write into its folder can edit
(:mod:`medaextra.cache`), so :meth:`~medaextra.experiments.results.SeedResult.from_json` checks it
with :func:`check_record`: every value's type, and a physical range for every number (bounds that no
run of the robot reaches, not tight ones: they stop an absurd entry, not an unusual walk). A record
that fails raises :class:`ValueError` naming the key, the value and what is allowed.
"""

from __future__ import annotations

import math

from medaextra.body.robot import BODY_LENGTH_M
from medaextra.validation import MAX_SECONDS, is_real

OWNER = "SeedResult"

MAX_SPEED_BL_S: float = 10.0
"""Fastest speed a record may report, body lengths/s (the robot walks below 1, stick insects below 2)."""

MAX_CYCLES: int = 100_000
"""Most step cycles a record may count (an hour at the fastest 0.04-s CPG period)."""

# key: (kind, low, high). Kinds: bool, str, int, float, legs (6 numbers or None), floats (numbers),
# phases (lists of 6 numbers or None), recovery (dict), variants (str -> bool), names (list of str).
_VIEW: dict[str, tuple] = {
    "locked": ("bool", None, None),
    "gait_class": ("str", None, None),
    "template": ("str", None, None),
    "direction": ("str", None, None),
    "class_distance": ("float", 0.0, 6.0),  # cycles, summed over 6 legs of at most 0.5 each: <= 3
    "convergence_cycles": ("int", 0, MAX_CYCLES),
    "convergence_s": ("float", 0.0, MAX_SECONDS),
    "mean_phases": ("legs", -1.0, 1.0),  # cycles relative to LH
    "max_window_std_rad": ("float", 0.0, 100.0),  # circular std, rad (large but finite when phases scatter)
    "period_cv": ("float", 0.0, 1000.0),
    "duty": ("legs", 0.0, 1.0),
    "steps_per_cycle": ("legs", 0.0, 1000.0),
    "cycles": ("int", 0, MAX_CYCLES),
    "phases": ("phases", -1.0, 1.0),
    "recovery": ("recovery", -1e6, 1e6),
}
SPEC: dict[str, tuple] = {
    **_VIEW, **{f"contact_{k}": v for k, v in _VIEW.items()},
    "seed": ("int", 0, None),
    "speed_bl_s": ("float", -MAX_SPEED_BL_S, MAX_SPEED_BL_S),
    "speed_before_bl_s": ("float", -MAX_SPEED_BL_S, MAX_SPEED_BL_S),
    "speed_after_bl_s": ("float", -MAX_SPEED_BL_S, MAX_SPEED_BL_S),
    "fell": ("bool", None, None),
    "heading_change_deg": ("float", -360.0 * MAX_SECONDS, 360.0 * MAX_SECONDS),  # at most a turn a second
    "heading_rate_deg_s": ("float", 0.0, 360.0),  # |turn| per second after the onset: at most a turn a second
    "alpha_final": ("legs", 0.0, 10.0),  # the feedback strength, Cell.alpha's range
    "cost_of_transport": ("float", 0.0, math.inf),  # >= 0; unbounded as the distance goes to 0
    "distance_m": ("float", -MAX_SPEED_BL_S * BODY_LENGTH_M * MAX_SECONDS, MAX_SPEED_BL_S * BODY_LENGTH_M * MAX_SECONDS),
    "cycle_starts": ("floats", 0.0, MAX_SECONDS),
    "error_rate": ("float", 0.0, 1.0),  # mean |G - c| of two 0/1 signals
    "error_per_cycle_ticks": ("float", 0.0, 1e7),
    "error_lag_ticks": ("int", -1000, 1000),
    "error_rate_shifted": ("float", 0.0, 1.0),
    "clean_share": ("legs", 0.0, 1.0),
    "contact_duty_factor": ("legs", 0.0, 1.0),
    "commanded_duty_factor": ("legs", 0.0, 1.0),
    "tcs": ("float", 0.0, 1.0),
    "stiffness_final": ("float", 0.0, 1e5),  # N m/rad (Actuation's bound); None without the learner
    "contact_locked_variants": ("variants", None, None),
    "undefined": ("names", None, None),
}
"""Every key of a record: its kind and range."""

OPTIONAL: frozenset = frozenset({"recovery", "contact_recovery", "speed_before_bl_s", "speed_after_bl_s"})
"""Keys only a perturbed run writes."""

NOT_NULL: frozenset = frozenset({"seed", "fell", "alpha_final", "cycle_starts", "contact_locked_variants", "undefined"}
                                | {pre + k for pre in ("", "contact_") for k in
                                   ("locked", "gait_class", "template", "direction", "duty", "steps_per_cycle",
                                    "cycles", "phases")})
"""Keys that :func:`medaextra.experiments.selforg.run_seed` always fills (never None)."""


def check_record(d: object, seed: int | None = None, complete: bool = False) -> dict:
    """Raise :class:`ValueError` unless ``d`` is a valid flat seed record; return it.

    Values are checked for type and range wherever given (None is allowed, for undefined values).
    With ``complete`` every key that :func:`~medaextra.experiments.selforg.run_seed` writes must be
    there (the perturbed-run keys excepted), no other, and the always-defined ones (:data:`NOT_NULL`) not None;
    with ``seed``, the record's seed must be that one.
    """
    if not isinstance(d, dict):
        raise ValueError(f"{OWNER} record {type(d).__name__} is invalid: must be a JSON object")
    if "seed" not in d or d["seed"] is None:
        raise ValueError(f"{OWNER}.seed is missing: a record must name its seed")
    if complete:
        unknown = sorted(str(k) for k in d if k not in SPEC)
        if unknown:
            raise ValueError(f"{OWNER} record has unknown key(s) {', '.join(unknown[:5])}")
        missing = sorted(k for k in SPEC if k not in d and k not in OPTIONAL)
        if missing:
            raise ValueError(f"{OWNER} record is missing {', '.join(missing[:5])}")
        nulls = sorted(k for k in NOT_NULL if d.get(k) is None)
        if nulls:
            raise ValueError(f"{OWNER} record has None for {', '.join(nulls[:5])}, which a run always defines")
    for key, value in d.items():
        if value is not None and key in SPEC:
            _check(key, value, *SPEC[key])
    if seed is not None and d["seed"] != seed:
        raise ValueError(f"{OWNER}.seed = {d['seed']!r} is invalid: must be {seed}, the seed asked for")
    return d


def _bad(key: str, value: object, allowed: str) -> ValueError:
    text = repr(value)
    return ValueError(f"{OWNER}.{key} = {text[:80] + '...' if len(text) > 80 else text} is invalid: must be {allowed}")


def _number(key, value, low, high, whole=False) -> None:
    if whole:
        if not isinstance(value, int) or isinstance(value, bool):
            raise _bad(key, value, "an integer")
    elif not is_real(value) or not math.isfinite(float(value)):
        raise _bad(key, value, "a finite number")
    if (low is not None and value < low) or (high is not None and value > high):
        raise _bad(key, value, f"in [{low:g}, {high:g}]" if high is not None else f">= {low:g}")


def _check(key: str, value: object, kind: str, low, high) -> None:
    if kind == "bool":
        if not isinstance(value, bool):
            raise _bad(key, value, "true or false")
    elif kind == "str":
        if not isinstance(value, str) or len(value) > 100:
            raise _bad(key, value, "a short string")
    elif kind in ("int", "float"):
        _number(key, value, low, high, whole=kind == "int")
    elif kind in ("legs", "floats"):
        if not isinstance(value, list) or (kind == "legs" and len(value) != 6):
            raise _bad(key, value, "a list of 6 numbers" if kind == "legs" else "a list of numbers")
        for v in value:
            if kind == "floats" or v is not None:
                _number(key, v, low, high)
    elif kind == "phases":
        if not isinstance(value, list) or not all(isinstance(row, list) and len(row) == 6 for row in value):
            raise _bad(key, value, "a list of lists of 6 phases")
        for row in value:
            for v in row:
                if v is not None:
                    _number(key, v, low, high)
    elif kind == "recovery":
        if not isinstance(value, dict):
            raise _bad(key, value, "an object")
        for k, v in value.items():
            for item in v if isinstance(v, list) else [v]:
                if item is not None and not isinstance(item, bool):
                    _number(f"{key}.{k}", item, low, high)
    elif kind == "variants":
        if not isinstance(value, dict) or not all(isinstance(k, str) and isinstance(v, bool) for k, v in value.items()):
            raise _bad(key, value, "an object of names -> true/false")
    elif kind == "names":
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise _bad(key, value, "a list of names")
