"""Loading Kiel tracker files: every bad input names the file (and line)."""

import shutil

import pytest

from medaextra import settings
from medaextra.data import kiel as K
from medaextra.data import synthetic
from medaextra.data.kiel import TraceError, TraceWarning


@pytest.fixture()
def kiel(tmp_path):
    """A fresh copy of the synthetic stand-in to break."""
    synthetic.write_synthetic_set(tmp_path)
    return tmp_path


def write(path, text, crlf=True):
    path.write_bytes(text.replace("\n", "\r\n" if crlf else "\n").encode())
    return path


def test_missing_file_is_named(kiel):
    (kiel / "Tracker5.txt").unlink()
    with pytest.raises(TraceError, match=r"missing tracker file\(s\) Tracker5\.txt"):
        K.load_trackers(kiel)


def test_missing_folder(tmp_path):
    with pytest.raises(TraceError, match="tracker folder not found"):
        K.load_trackers(tmp_path / "nope")


def test_wrong_header_names_file_and_line(tmp_path):
    p = write(tmp_path / "T.txt", "a,b\n1,2\n3,4\n")
    with pytest.raises(TraceError, match=r"T\.txt:1: header is 'a,b', expected 'x,y'"):
        K.read_tracker_file(p)


@pytest.mark.parametrize("row, match", [
    ("1,abc", r"T\.txt:3: non-numeric value in '1,abc'"),
    ("nan,2", r"T\.txt:3: NaN or infinite value in 'nan,2'"),
    ("1,2,3", r"T\.txt:3: expected 2 values 'x,y', got '1,2,3'"),
])
def test_bad_rows_name_file_and_line(tmp_path, row, match):
    p = write(tmp_path / "T.txt", f"x,y\n1,2\n{row}\n5,6\n")
    with pytest.raises(TraceError, match=match):
        K.read_tracker_file(p)


def test_empty_row_inside_data(tmp_path):
    p = write(tmp_path / "T.txt", "x,y\n1,2\n\n5,6\n")
    with pytest.raises(TraceError, match=r"T\.txt:3: empty row inside the data"):
        K.read_tracker_file(p)


def test_trace_that_never_moves(tmp_path):
    p = write(tmp_path / "T.txt", "x,y\n" + "10,20\n" * 960)
    with pytest.raises(TraceError, match=r"never moves \(960 identical rows\): tracking failed"):
        K.read_tracker_file(p)


def test_views_of_different_length_name_both_files(kiel):
    lines = (kiel / "Tracker4.txt").read_bytes().split(b"\r\n")
    (kiel / "Tracker4.txt").write_bytes(b"\r\n".join(lines[:911]) + b"\r\n")
    with pytest.warns(TraceWarning, match="910 frames"):
        with pytest.raises(TraceError, match=r"RH: Tracker1\.txt has 960 frames but Tracker4\.txt has 910"):
            K.load_trackers(kiel)


def test_bad_mapping(kiel):
    with pytest.raises(TraceError, match="RF has no dorsal file"):
        K.load_trackers(kiel, {"Tracker3.txt": ("RF", "lateral")})
    with pytest.raises(TraceError, match="leg must be RF/RM/RH"):
        K.load_trackers(kiel, {"Tracker3.txt": ("LF", "lateral")})


def test_user_mapping_with_other_file_names(kiel):
    for i in range(1, 7):
        shutil.copy(kiel / f"Tracker{i}.txt", kiel / f"cam{i}.csv")
    mapping = {f"cam{i}.csv": K.KIEL_MAPPING[f"Tracker{i}.txt"] for i in range(1, 7)}
    ts = K.load_trackers(kiel, mapping)
    assert ts.legs == ("RF", "RM", "RH")


def test_lf_line_endings_and_bom_are_accepted(tmp_path):
    p = tmp_path / "T.txt"
    p.write_bytes(b"\xef\xbb\xbfx,y\n1,2\n3,4.5\n")
    with pytest.warns(TraceWarning, match="3 frames|2 frames"):
        t = K.read_tracker_file(p)
    assert t.x.tolist() == [1.0, 3.0] and t.y.tolist() == [2.0, 4.5]


def test_suspicious_input_warns(tmp_path):
    p = write(tmp_path / "T.txt", "x,y\n" + "".join(f"{i},{-5 if i == 3 else 10}\n" for i in range(960)))
    with pytest.warns(TraceWarning, match="outside the 1920x1080 image"):
        K.read_tracker_file(p)
    p.write_bytes(b"x,y\r\n1,2\n3,4\r\n" + b"5,6\r\n" * 958)
    with pytest.warns(TraceWarning, match="mixed CRLF and LF"):
        K.read_tracker_file(p)


def test_real_folder_from_environment(kiel, monkeypatch):
    monkeypatch.setenv(settings.KIEL_DIR_ENV, str(kiel))
    folder, label = K.default_kiel_dir()
    assert folder == kiel and label.startswith("real Kiel recording")
    monkeypatch.setenv(settings.KIEL_DIR_ENV, str(kiel / "missing"))
    with pytest.raises(TraceError, match="MEDAEXTRA_KIEL_DIR=.*no such folder"):
        K.default_kiel_dir()
    monkeypatch.delenv(settings.KIEL_DIR_ENV)
    assert "synthetic" in K.default_kiel_dir()[1]


def test_one_file_used_for_two_legs_or_views_is_refused(kiel):
    (kiel / "copy").mkdir()
    mapping = {"Tracker1.txt": ("RH", "lateral"), "./Tracker1.txt": ("RH", "dorsal")}  # two names, one file
    with pytest.raises(TraceError, match="'Tracker1.txt' and './Tracker1.txt' are the same file"):
        K.load_trackers(kiel, mapping=mapping)
    shutil.copy(kiel / "Tracker3.txt", kiel / "Tracker2.txt")  # RM lateral is a copy of RF lateral
    with pytest.raises(TraceError, match="Tracker2.txt.*Tracker3.txt|Tracker3.txt.*Tracker2.txt") as err:
        K.load_trackers(kiel)
    assert "identical" in str(err.value)
