"""Parameter checks shared by the frozen parameter dataclasses and the command line.

Every check raises :class:`ValueError` whose message names the owner, the field, the value that
was given and what would have been allowed, e.g.
``RobotGeometry.scale = -1.0 is invalid: must be > 0``. Numbers are checked for their type first,
so ``None``, strings, booleans and NaN/inf are rejected with the same message format instead of a
``TypeError`` from a comparison further down.
"""

from __future__ import annotations

import json
import math
import numbers
from collections.abc import Iterable
from dataclasses import fields, is_dataclass, replace

MAX_SECONDS: float = 3600.0
"""Longest simulated run any experiment accepts, s (an hour of robot time; the book's longest is 100 s)."""


def invalid(owner: str, field: str, value: object, allowed: str) -> ValueError:
    """Build the one error message format used for every bad parameter."""
    return ValueError(f"{owner}.{field} = {value!r} is invalid: must be {allowed}")


def is_real(value: object) -> bool:
    """A real number (int, float, numpy scalar), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def check_finite(owner: str, field: str, value: float) -> None:
    """Raise unless ``value`` is a finite real number."""
    if not is_real(value) or not math.isfinite(float(value)):
        raise invalid(owner, field, value, "a finite number")


def check_positive(owner: str, field: str, value: float) -> None:
    """Raise unless ``value`` is finite and strictly positive."""
    check_finite(owner, field, value)
    if value <= 0:
        raise invalid(owner, field, value, "> 0")


def check_non_negative(owner: str, field: str, value: float) -> None:
    """Raise unless ``value`` is finite and >= 0."""
    check_finite(owner, field, value)
    if value < 0:
        raise invalid(owner, field, value, ">= 0")


def check_in_range(owner: str, field: str, value: float, low: float, high: float, low_open: bool = False) -> None:
    """Raise unless ``value`` is finite and ``low <= value <= high`` (``low < value`` with ``low_open``)."""
    check_finite(owner, field, value)
    if not (low < value if low_open else low <= value) or not value <= high:
        raise invalid(owner, field, value, f"in {'(' if low_open else '['}{low:g}, {high:g}]")


def check_int(owner: str, field: str, value: object, low: int | None = None, high: int | None = None) -> None:
    """Raise unless ``value`` is an integer (not a bool) within ``[low, high]`` (either bound optional)."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool):
        raise invalid(owner, field, value, _int_range(low, high))
    if (low is not None and value < low) or (high is not None and value > high):
        raise invalid(owner, field, value, _int_range(low, high))


def _int_range(low, high) -> str:
    if low is not None and high is not None:
        return f"an integer in [{low}, {high}]"
    if low is not None:
        return f"an integer >= {low}"
    if high is not None:
        return f"an integer <= {high}"
    return "an integer"


def check_choice(owner: str, field: str, value: object, choices: Iterable[str]) -> None:
    """Raise unless ``value`` is one of the strings ``choices``."""
    choices = tuple(choices)
    if not isinstance(value, str) or value not in choices:
        raise invalid(owner, field, value, "one of " + ", ".join(repr(c) for c in choices))


def check_bool(owner: str, field: str, value: object) -> None:
    """Raise unless ``value`` is True or False."""
    if not isinstance(value, bool):
        raise invalid(owner, field, value, "True or False")


def check_text(owner: str, field: str, value: object) -> None:
    """Raise unless ``value`` is a string (free text: names, labels, sources)."""
    if not isinstance(value, str):
        raise invalid(owner, field, value, "a string")


def check_instance(owner: str, field: str, value: object, cls: type) -> None:
    """Raise unless ``value`` is an instance of ``cls``."""
    if not isinstance(value, cls):
        raise invalid(owner, field, value, f"a {cls.__name__}")


def check_tuple(owner: str, field: str, value: object, length: int) -> tuple:
    """Raise unless ``value`` is a tuple of ``length`` items; return it."""
    if not isinstance(value, tuple) or len(value) != length:
        raise invalid(owner, field, value, f"a tuple of {length} values")
    return value


def check_finite_tuple(owner: str, field: str, value: object, length: int | None = None) -> tuple:
    """Raise unless ``value`` is a tuple (of ``length`` items, if given) of finite numbers; return it."""
    if not isinstance(value, tuple) or (length is not None and len(value) != length):
        raise invalid(owner, field, value, f"a tuple of {length} finite numbers" if length else
                      "a tuple of finite numbers")
    if not all(is_real(v) and math.isfinite(float(v)) for v in value):
        raise invalid(owner, field, value, "finite numbers only")
    return value


def check_all_positive(owner: str, field: str, values: Iterable[float]) -> None:
    """Raise unless every item is finite and > 0 (the message names the whole field)."""
    try:
        values = tuple(values)
    except TypeError:
        raise invalid(owner, field, values, "a sequence of finite numbers > 0") from None
    for v in values:
        if not is_real(v) or not math.isfinite(float(v)) or v <= 0:
            raise invalid(owner, field, values, "all finite and > 0")


def parse_weights(text: str) -> tuple[float, float, float]:
    """``A,P,C`` (the command line's ``--weights``) -> three finite numbers >= 0; a clear error otherwise."""
    parts = text.split(",")
    try:
        values = tuple(float(v) for v in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) and v >= 0 for v in values):
        raise ValueError(f"--weights = {text!r} is invalid: must be three numbers >= 0, e.g. 0.7,0.1,0.2")
    return values


def parse_change(text: str, flag: str = "--set", example: str = "coordination.rule=cruse") -> tuple:
    """``FIELD=VALUE`` of ``flag`` (``--set``, ``--sim-set``) as a ``(field, value)`` override, the value read
    as JSON (a bare word is a string). Errors name the flag and the text."""
    field, sep, raw = text.partition("=")
    if not sep or not field.strip():
        raise ValueError(f"{flag} = {text!r} is invalid: expected FIELD=VALUE, e.g. {example}")
    try:
        value = json.loads(raw)
    except json.JSONDecodeError:
        value = raw
    if not isinstance(value, (str, int, float, bool)) or (isinstance(value, float) and value != value):
        raise ValueError(f"{flag} = {text!r} is invalid: the value must be a number, true/false or a string")
    return field.strip(), value


def parse_leg_at(flag: str, value: str) -> tuple[str, float]:
    """``LEG@SECONDS`` (e.g. ``LF@30``) -> ("LF", 30.0); a clear error otherwise."""
    leg, sep, at = value.partition("@")
    try:
        when = float(at)
    except ValueError:
        raise ValueError(f"{flag} = {value!r} is invalid: must be LEG@SECONDS, e.g. LF@30") from None
    if not math.isfinite(when) or when <= 0:
        raise ValueError(f"{flag} = {value!r} is invalid: the time must be a finite number of seconds > 0")
    return leg, when


def check_seeds(owner: str, seeds, most: int) -> list[int]:
    """``seeds`` as a sorted list of distinct integers >= 0, 1 to ``most`` of them; raises ValueError
    naming ``owner``'s ``seeds`` otherwise."""
    try:
        values = list(seeds)
    except TypeError:
        raise invalid(owner, "seeds", seeds, "an iterable of integers") from None
    for s in values:
        check_int(owner, "seeds", s, 0)
    values = sorted({int(s) for s in values})
    if not values or len(values) > most:
        raise invalid(owner, "seeds", values, f"1 to {most} integers >= 0")
    return values


def replaced(obj, changes, owner: str = "overrides", _prefix: str = ""):
    """The frozen dataclass ``obj`` with ``(name, value)`` changes; a dotted name reaches into a nested
    group (``"gate.mode"``, ``"actuation.damper_reference"``). Each level is rebuilt once with
    :func:`dataclasses.replace` with all its changes together (so fields checked against each other,
    such as a stiffness and its damping, can change together), and every group checks its new values;
    of two changes of one name the later wins. An unknown name is a ValueError naming ``owner``, the
    name and the fields it could have been."""
    changes = [(str(name), value) for name, value in changes]
    if not changes:
        return obj
    known = {f.name for f in fields(obj)}
    top: dict = {}
    nested: dict[str, list] = {}
    for name, value in changes:
        head, _, rest = name.partition(".")
        if head not in known or (rest and not is_dataclass(top.get(head, getattr(obj, head)))):
            raise invalid(owner, "name", _prefix + name,
                          f"a field of {type(obj).__name__} ({', '.join(sorted(known))})")
        if rest:
            nested.setdefault(head, []).append((rest, value))
        else:
            top[head] = value
            nested.pop(head, None)  # a whole group replaced: earlier changes inside it are gone
    for head, inner in nested.items():
        top[head] = replaced(top.get(head, getattr(obj, head)), inner, owner, f"{_prefix}{head}.")
    return replace(obj, **top)
