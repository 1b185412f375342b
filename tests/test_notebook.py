import numpy as np
import pytest

from medaextra import notebook


@pytest.mark.parametrize("value, expected", [
    (None, False), ("", False), ("0", False), ("no", False), ("OFF", False),
    ("1", True), ("true", True), (" Yes ", True), ("on", True),
])
def test_fast_mode_values(value, expected):
    env = {} if value is None else {"MEDAEXTRA_FAST": value}
    assert notebook.fast_mode(env) is expected


def test_fast_mode_rejects_unknown_value_naming_it():
    with pytest.raises(ValueError, match=r"MEDAEXTRA_FAST='maybe' is invalid"):
        notebook.fast_mode({"MEDAEXTRA_FAST": "maybe"})


def test_glue_returns_value_outside_a_build():
    assert notebook.glue("x", 1.23456, ".2f") == 1.23456
    notebook.glue_all({"a": 1, "b": (2.0, ".1f")})  # plain values and (value, format) pairs


def test_environment_report_lists_versions_and_commit(root):
    rep = notebook.environment_report()
    assert rep.loc["numpy", "value"] == np.__version__
    commit = rep.loc["git commit", "value"]
    assert commit == "unknown" or len(commit.split("-")[0]) == 40


def test_strip_outputs_keeps_only_reference_cells():
    nb = {"cells": [
        {"cell_type": "code", "source": "print(1)", "outputs": [{"output_type": "stream"}], "execution_count": 3},
        {"cell_type": "code", "source": ["# NBVAL_CHECK_OUTPUT\n", "print(2)"],
         "outputs": [{"output_type": "execute_result", "execution_count": 4}], "execution_count": 4},
        {"cell_type": "markdown", "source": "text"},
    ], "metadata": {}}
    notebook.strip_outputs(nb)
    assert nb["cells"][0]["outputs"] == [] and nb["cells"][0]["execution_count"] is None
    assert nb["cells"][1]["outputs"] == [{"output_type": "execute_result", "execution_count": 4}]
    assert nb["cells"][1]["execution_count"] == 4


def test_claims_are_all_reported_at_the_chapter_end(monkeypatch, capsys):
    from medaextra.notebook import check_claims, claim

    monkeypatch.setenv("MEDAEXTRA_FAST", "0")
    assert claim(True, "it holds")
    check_claims()  # nothing failed: no error
    assert not claim(False, "the sky is green")   # recorded, the chapter goes on
    assert not claim(False, "water runs uphill", full_only=True)
    assert "claim failed: the chapter claims that the sky is green" in capsys.readouterr().err
    with pytest.raises(AssertionError, match=r"(?s)2 claim\(s\).*sky is green.*\n- .*water runs uphill") as info:
        check_claims()
    assert "its own numbers do not show it" in str(info.value)
    check_claims()  # reported once, then cleared
    monkeypatch.setenv("MEDAEXTRA_FAST", "1")
    assert claim(False, "only the full build can show this", full_only=True)  # skipped in fast mode
    check_claims()


def test_embed_video_inlines_the_clip_and_leaves_nothing_behind(monkeypatch):
    import numpy as np

    from medaextra import notebook
    from medaextra.plots.video import encode

    seen = []

    def make(path):
        seen.append(path)
        return encode([np.zeros((32, 48, 3), np.uint8)] * 3, path, fps=5)

    clip = notebook.embed_video(make)
    assert clip._repr_html_().startswith("<video") and clip.size_bytes > 0
    assert clip.result == seen[0] and not seen[0].exists()
    monkeypatch.setenv("MEDAEXTRA_FAST", "1")
    assert notebook.video_settings()["fps"] < 20
    monkeypatch.setenv("MEDAEXTRA_FAST", "0")
    assert notebook.video_settings() == {"fps": 20.0, "width": 384, "height": 224}


@pytest.mark.parametrize("text", ["{}", "[]", "no json"])
def test_refresh_names_a_file_that_is_no_notebook(tmp_path, text):
    nb = tmp_path / "bad.ipynb"
    nb.write_text(text)
    with pytest.raises(ValueError, match=f"{nb}: not a Jupyter notebook"):
        notebook.refresh_reference_outputs(nb)
    assert nb.read_text() == text
