"""*Medauroidea extradentata* morphology: body and leg segment lengths and masses (thesis Tables 4.1,
4.2), as measurements with their spread, and the sum checks the thesis's tables fail.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from medaextra.legs import SEGMENTS
from medaextra.validation import check_choice, check_finite, check_non_negative


@dataclass(frozen=True, kw_only=True)
class Measurement:
    """A mean with its stated spread (the tables' "±" value).

    Attributes
    ----------
    mean, sd : float
        In ``unit``.
    unit : str
        ``"mm"`` or ``"mg"``.
    """

    mean: float
    sd: float
    unit: str

    def __post_init__(self) -> None:
        check_finite("Measurement", "mean", self.mean)
        check_non_negative("Measurement", "sd", self.sd)
        check_choice("Measurement", "unit", self.unit, ("mm", "mg"))

    def contains(self, value: float, k: float = 1.0) -> bool:
        """Whether ``value`` lies within ``k`` stated spreads of the mean."""
        return abs(value - self.mean) <= k * self.sd + 1e-12

    def __str__(self) -> str:
        return f"{self.mean:g} ± {self.sd:g} {self.unit}"


def _m(mean: float, sd: float, unit: str) -> Measurement:
    return Measurement(mean=mean, sd=sd, unit=unit)


BODY_PARTS: tuple[str, ...] = ("caput", "thorax", "abdomen", "body")


BODY_LENGTH_MM: dict[str, Measurement] = {  # thesis Table 4.1
    "caput": _m(7.1, 0.5, "mm"),
    "thorax": _m(29.9, 1.7, "mm"),
    "abdomen": _m(48.3, 2.0, "mm"),
    "body": _m(97.7, 4.1, "mm"),
}


BODY_MASS_MG: dict[str, Measurement] = {  # thesis Table 4.1
    "caput": _m(59.3, 15.2, "mg"),
    "thorax": _m(317.2, 89.4, "mg"),
    "abdomen": _m(567.6, 112.2, "mg"),
    "body": _m(1370.0, 213.0, "mg"),
}


LEG_PARTS: tuple[str, ...] = ("coxa+trochanter", "femur", "tibia", "tarsus", "total")


LEG_LENGTH_MM: dict[str, dict[str, Measurement]] = {  # thesis Table 4.2
    "fore": {
        "coxa+trochanter": _m(3.39, 0.01, "mm"),
        "femur": _m(33.09, 0.41, "mm"),
        "tibia": _m(40.37, 2.17, "mm"),
        "tarsus": _m(8.08, 0.02, "mm"),
        "total": _m(84.94, 2.61, "mm"),
    },
    "mid": {
        "coxa+trochanter": _m(4.46, 0.01, "mm"),
        "femur": _m(21.61, 0.36, "mm"),
        "tibia": _m(22.81, 1.37, "mm"),
        "tarsus": _m(7.72, 0.01, "mm"),
        "total": _m(56.61, 1.72, "mm"),
    },
    "hind": {
        "coxa+trochanter": _m(3.08, 0.02, "mm"),
        "femur": _m(26.20, 0.88, "mm"),
        "tibia": _m(33.81, 1.36, "mm"),
        "tarsus": _m(7.99, 0.04, "mm"),
        "total": _m(71.08, 2.25, "mm"),
    },
}


LEG_MASS_MG: dict[str, dict[str, Measurement]] = {  # thesis Table 4.2
    "fore": {
        "coxa+trochanter": _m(4.7, 0.1, "mg"),
        "femur": _m(20.8, 0.3, "mg"),
        "tibia": _m(9.1, 0.2, "mg"),
        "tarsus": _m(1.1, 0.1, "mg"),
        "total": _m(35.7, 0.7, "mg"),
    },
    "mid": {
        "coxa+trochanter": _m(7.1, 0.1, "mg"),
        "femur": _m(18.6, 0.2, "mg"),
        "tibia": _m(8.1, 0.2, "mg"),
        "tarsus": _m(1.2, 0.1, "mg"),
        "total": _m(35.0, 0.6, "mg"),
    },
    "hind": {
        "coxa+trochanter": _m(4.2, 0.1, "mg"),
        "femur": _m(24.1, 0.3, "mg"),
        "tibia": _m(11.8, 0.2, "mg"),
        "tarsus": _m(1.5, 0.1, "mg"),
        "total": _m(41.6, 0.7, "mg"),
    },
}


def body_table() -> pd.DataFrame:
    """Thesis Table 4.1 as a DataFrame (index: body part; mean and sd of length [mm], mass [mg])."""
    rows = {
        part: {
            "length_mm": BODY_LENGTH_MM[part].mean,
            "length_sd_mm": BODY_LENGTH_MM[part].sd,
            "mass_mg": BODY_MASS_MG[part].mean,
            "mass_sd_mg": BODY_MASS_MG[part].sd,
        }
        for part in BODY_PARTS
    }
    return pd.DataFrame.from_dict(rows, orient="index").rename_axis("part")


def leg_table() -> pd.DataFrame:
    """Thesis Table 4.2 as a DataFrame indexed by (segment, part)."""
    rows = []
    for seg in SEGMENTS:
        for part in LEG_PARTS:
            rows.append(
                {
                    "segment": seg,
                    "part": part,
                    "length_mm": LEG_LENGTH_MM[seg][part].mean,
                    "length_sd_mm": LEG_LENGTH_MM[seg][part].sd,
                    "mass_mg": LEG_MASS_MG[seg][part].mean,
                    "mass_sd_mg": LEG_MASS_MG[seg][part].sd,
                }
            )
    return pd.DataFrame(rows).set_index(["segment", "part"])


def with_spread(table: pd.DataFrame, length_digits: int = 1, mass_digits: int = 1) -> pd.DataFrame:
    """A :func:`body_table` or :func:`leg_table` as the thesis prints it: "mean ± sd" text per length
    (mm, ``length_digits`` decimals) and mass (mg, ``mass_digits`` decimals), same index."""
    def spread(mean, sd, digits):
        return [f"{m:.{digits}f} ± {s:.{digits}f}" for m, s in zip(mean, sd)]

    return pd.DataFrame({"length [mm]": spread(table.length_mm, table.length_sd_mm, length_digits),
                         "mass [mg]": spread(table.mass_mg, table.mass_sd_mg, mass_digits)}, index=table.index)


def sum_check() -> pd.DataFrame:
    """Do the parts add up to the stated totals, within the stated spread of the total?

    Returns one row per (quantity, whole): the sum of the parts, the stated total and its sd, the
    difference and ``within_sd`` (``|sum - total| <= sd``). Rows cover leg lengths and leg masses
    per segment, the body length (caput + thorax + abdomen against "body") and the body mass
    (caput + thorax + abdomen + six legs against "body").
    """
    rows = []
    parts = LEG_PARTS[:-1]
    for quantity, table in (("length_mm", LEG_LENGTH_MM), ("mass_mg", LEG_MASS_MG)):
        for seg in SEGMENTS:
            total = table[seg]["total"]
            s = sum(table[seg][p].mean for p in parts)
            rows.append(_sum_row(quantity, f"{seg} leg", s, total))
    s = sum(BODY_LENGTH_MM[p].mean for p in BODY_PARTS[:-1])
    rows.append(_sum_row("length_mm", "body (caput+thorax+abdomen)", s, BODY_LENGTH_MM["body"]))
    s = sum(BODY_MASS_MG[p].mean for p in BODY_PARTS[:-1])
    s += 2.0 * sum(LEG_MASS_MG[seg]["total"].mean for seg in SEGMENTS)
    rows.append(_sum_row("mass_mg", "body (caput+thorax+abdomen+6 legs)", s, BODY_MASS_MG["body"]))
    return pd.DataFrame(rows).set_index(["quantity", "whole"])


def _sum_row(quantity: str, whole: str, s: float, total: Measurement) -> dict:
    return {
        "quantity": quantity,
        "whole": whole,
        "sum_of_parts": round(s, 6),
        "stated_total": total.mean,
        "stated_sd": total.sd,
        "difference": round(s - total.mean, 6),
        "within_sd": total.contains(s),
    }
