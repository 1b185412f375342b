"""Parameter checks shared by the frozen parameter dataclasses.

Every check raises :class:`ValueError` whose message names the owner, the field, the value that
was given and what would have been allowed, e.g.
``RobotGeometry.scale = -1.0 is invalid: must be > 0``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable


def invalid(owner: str, field: str, value: object, allowed: str) -> ValueError:
    """Build the one error message format used for every bad parameter."""
    return ValueError(f"{owner}.{field} = {value!r} is invalid: must be {allowed}")


def check_finite(owner: str, field: str, value: float) -> None:
    """Raise unless ``value`` is a finite real number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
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


def check_in_range(owner: str, field: str, value: float, low: float, high: float) -> None:
    """Raise unless ``low <= value <= high``."""
    check_finite(owner, field, value)
    if not low <= value <= high:
        raise invalid(owner, field, value, f"in [{low}, {high}]")


def check_tuple(owner: str, field: str, value: object, length: int) -> tuple:
    """Raise unless ``value`` is a tuple of ``length`` items; return it."""
    if not isinstance(value, tuple) or len(value) != length:
        raise invalid(owner, field, value, f"a tuple of {length} values")
    return value


def check_all_positive(owner: str, field: str, values: Iterable[float]) -> None:
    """Raise unless every item is finite and > 0 (the message names the whole field)."""
    values = tuple(values)
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise invalid(owner, field, values, "all finite and > 0")
