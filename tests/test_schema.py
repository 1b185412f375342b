"""The documented output schema (README "Output schema") against what the commands write."""

import json
from pathlib import Path

import pandas as pd
import pytest

from medaextra import cli
from medaextra.experiments import schema
from medaextra.legs import LEGS

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


@pytest.mark.parametrize("table, first", [(schema.WALK_CSV_SCHEMA, "column"), (schema.WALK_JSON_SCHEMA, "key"),
                                          (schema.SELFORG_JSON_SCHEMA, "key"), (schema.SELFORG_SEED_SCHEMA, "key")])
def test_the_readme_shows_each_schema_table(table, first):
    assert schema.markdown_table(table, first) in README
    assert f"schema version {schema.OUTPUT_SCHEMA_VERSION}" in README


def test_the_changelog_names_every_renamed_column():
    log = (ROOT / "CHANGELOG.md").read_text()
    for old, new in schema.LEGACY_CSV_ALIASES.items():
        assert f"`{old}_<LEG>` → `{new}_<LEG>`" in log


def test_walk_csv_header_and_json_keys_follow_the_schema(tmp_path, capsys):
    out, lean = tmp_path / "walk.csv", tmp_path / "lean.csv"
    assert cli.main(["walk", "--preset", "corrected", "--seconds", "0.3", "--csv", str(out), "--json", "--quiet"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert list(res) == schema.schema_keys(schema.WALK_JSON_SCHEMA, optional=False)
    assert res["schema_version"] == schema.OUTPUT_SCHEMA_VERSION
    frame = pd.read_csv(out)  # no comment line: a plain reader still reads it
    assert list(frame.columns) == schema.schema_columns()
    for old, new in schema.LEGACY_CSV_ALIASES.items():  # the deprecated names carry the same values
        for leg in LEGS:
            pd.testing.assert_series_equal(frame[f"{old}_{leg}"], frame[f"{new}_{leg}"], check_names=False)
    assert cli.main(["walk", "--preset", "corrected", "--seconds", "0.3", "--csv", str(lean), "--quiet",
                     "--no-legacy-columns"]) == 0
    assert lean.read_text().splitlines()[0].split(",") == schema.schema_columns(legacy=False)


def test_selforg_json_keys_follow_the_schema(capsys):
    assert cli.main(["selforg", "--seeds", "1", "--seconds", "5.5", "--no-cache", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["schema_version"] == schema.OUTPUT_SCHEMA_VERSION
    for got, table in ((res, schema.SELFORG_JSON_SCHEMA), (res["seeds"][0], schema.SELFORG_SEED_SCHEMA)):
        assert set(schema.schema_keys(table, optional=False)) <= set(got) <= set(schema.schema_keys(table)), \
            set(got) ^ set(schema.schema_keys(table))


def test_a_walk_that_learns_its_springs_writes_their_stiffness(tmp_path, capsys):
    out = tmp_path / "adapted.csv"
    assert cli.main(["walk", "--preset", "adapted", "--seconds", "3.5", "--csv", str(out), "--json", "--quiet"]) == 0
    res = json.loads(capsys.readouterr().out)
    frame = pd.read_csv(out)
    assert list(frame.columns) == schema.schema_columns(optional=True)  # the optional column in its place
    assert res["stiffness_final"] == pytest.approx(frame["stiffness"].iloc[-1], rel=1e-12)
    assert frame["stiffness"].iloc[0] == 145.0 and frame["stiffness"].iloc[-1] != 145.0  # learnt after 3 s
