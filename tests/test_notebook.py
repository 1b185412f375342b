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


def test_joined_and_span_format_numbers_for_prose():
    import numpy as np

    from medaextra.notebook import joined, span
    assert joined([1.234, 4.5], ".1f") == "1.2 / 4.5"
    assert joined(np.array([30.0, 0.0, -40.0]), "+.0f") == "+30 / +0 / -40"
    assert joined([3, 4], "d", sep=", ") == "3, 4"
    assert span([0.2, 0.15, 0.31], ".2f") == "0.15-0.31"
    assert span(np.array([0.5, 0.25]), ".0%", "–") == "25%–50%"


def test_glue_fields_glues_a_record_by_name(monkeypatch):
    import numpy as np

    from medaextra import notebook
    glued = []
    monkeypatch.setattr(notebook, "glue", lambda name, value, fmt=None: glued.append((name, value, fmt)))
    notebook.glue_fields({"a": 1.25, "legs": np.array([1.0, 2.0]), "text": "as is", "unused": 3},
                         {"a": ".1f", "legs": ".1f", "text": None})
    assert glued == [("a", 1.25, ".1f"), ("legs", "1.0 / 2.0", None), ("text", "as is", None)]

    class Result:
        tau = 2.0
    glued.clear()
    notebook.glue_fields(Result(), {"tau": "g"})
    assert glued == [("tau", 2.0, "g")]


def test_readable_headers_name_the_unit():
    import pandas as pd

    from medaextra.notebook import readable, readable_name
    assert readable_name("forward_speed_m_s") == "forward speed [m/s]"
    assert readable_name("speed_bl_s") == "speed [BL/s]"
    assert readable_name("max_static_torque_nm") == "max static torque [N m]"
    assert readable_name("physics_dt_ms") == "physics dt [ms]"
    assert readable_name("on_floor_fraction") == "on floor fraction"
    assert readable_name("fell") == "fell" and readable_name("_m") == " m"
    frame = readable(pd.DataFrame({"distance_m": [1.0], "fell": [False]}))
    assert list(frame.columns) == ["distance [m]", "fell"]


def test_embed_video_passes_the_recorder_its_arguments(monkeypatch):
    import numpy as np

    from medaextra import notebook
    from medaextra.plots.video import encode

    def recorder(frames, path, fps):
        return encode([np.zeros((32, 48, 3), np.uint8)] * frames, path, fps=fps), frames

    clip = notebook.embed_video(recorder, 3, fps=5)
    assert clip.size_bytes > 0 and clip.result[1] == 3
