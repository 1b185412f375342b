"""The insect's Tables 4.1 and 4.2 as the thesis prints them, and their sums."""

import math

import pytest

from medaextra.body import insect


@pytest.mark.parametrize("part, length, sd, mass, mass_sd", [
    ("caput", 7.1, 0.5, 59.3, 15.2),
    ("thorax", 29.9, 1.7, 317.2, 89.4),
    ("abdomen", 48.3, 2.0, 567.6, 112.2),
    ("body", 97.7, 4.1, 1370.0, 213.0),
])
def test_table_4_1(part, length, sd, mass, mass_sd):
    row = insect.body_table().loc[part]
    assert (row.length_mm, row.length_sd_mm, row.mass_mg, row.mass_sd_mg) == (length, sd, mass, mass_sd)


@pytest.mark.parametrize("seg, part, length, sd, mass", [
    ("fore", "femur", 33.09, 0.41, 20.8),
    ("fore", "total", 84.94, 2.61, 35.7),
    ("mid", "coxa+trochanter", 4.46, 0.01, 7.1),
    ("mid", "tibia", 22.81, 1.37, 8.1),
    ("hind", "tarsus", 7.99, 0.04, 1.5),
    ("hind", "total", 71.08, 2.25, 41.6),
])
def test_table_4_2(seg, part, length, sd, mass):
    row = insect.leg_table().loc[(seg, part)]
    assert (row.length_mm, row.length_sd_mm, row.mass_mg) == (length, sd, mass)


def test_leg_parts_add_up_within_spread_and_body_length_does_not():
    check = insect.sum_check()
    assert check.xs("length_mm").loc[["fore leg", "mid leg", "hind leg"], "within_sd"].all()
    assert check.xs("mass_mg").within_sd.all()
    body = check.loc[("length_mm", "body (caput+thorax+abdomen)")]
    assert body.sum_of_parts == pytest.approx(85.3)
    assert not body.within_sd


def test_measurement_contains_and_validation():
    x = insect.Measurement(mean=10.0, sd=1.0, unit="mm")
    assert x.contains(11.0) and not x.contains(11.01) and x.contains(12.0, k=2)
    with pytest.raises(ValueError, match=r"Measurement\.sd = -1\.0 is invalid: must be >= 0"):
        insect.Measurement(mean=1.0, sd=-1.0, unit="mm")
    with pytest.raises(ValueError, match=r"Measurement\.mean = nan"):
        insect.Measurement(mean=math.nan, sd=0.0, unit="mm")


def test_with_spread_prints_mean_and_sd_as_the_thesis_does():
    body = insect.body_table()
    shown = insect.with_spread(body, length_digits=1, mass_digits=2)
    assert list(shown.columns) == ["length [mm]", "mass [mg]"] and shown.index.equals(body.index)
    part = body.index[0]
    assert shown.loc[part, "length [mm]"] == f"{body.loc[part, 'length_mm']:.1f} ± {body.loc[part, 'length_sd_mm']:.1f}"
    assert shown.loc[part, "mass [mg]"] == f"{body.loc[part, 'mass_mg']:.2f} ± {body.loc[part, 'mass_sd_mg']:.2f}"
    assert len(insect.with_spread(insect.leg_table())) == len(insect.leg_table())
