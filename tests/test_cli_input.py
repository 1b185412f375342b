"""Hostile input on every command: a named error, exit status 2, no traceback, nothing lost.

Each test is a regression test for one finding of the input audit. Commands that would simulate
for minutes are given a long ``--seconds``: they must fail before the simulation starts, well inside
the subprocess timeout.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from medaextra import cli
from medaextra.control import premotor
from medaextra.data import kiel, synthetic
from medaextra.experiments import selforg

LONG = "3000"  # simulated seconds that would take many minutes: the error must come first


def run(*args, env=None, timeout=90):
    return subprocess.run([sys.executable, "-m", "medaextra", *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


def refused(r, *fragments):
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr and r.stdout == ""
    for f in fragments:
        assert f in r.stderr, (f, r.stderr)


# ---- data loss ----------------------------------------------------------------------------

def test_synthesize_does_not_overwrite_other_files_without_force(tmp_path):
    real = tmp_path / "Thies_Traj"
    real.mkdir()
    (real / "Tracker1.txt").write_bytes(b"x,y\r\n1,2\r\n")
    refused(run("traces", "synthesize", "--out", str(real)), "Tracker1.txt", "--force")
    assert (real / "Tracker1.txt").read_bytes() == b"x,y\r\n1,2\r\n" and len(list(real.iterdir())) == 1
    assert run("traces", "synthesize", "--out", str(real), "--force").returncode == 0
    assert (real / "Tracker1.txt").read_bytes() == synthetic.synthetic_files()["Tracker1.txt"]
    assert run("traces", "synthesize", "--out", str(real)).returncode == 0  # same bytes: nothing lost


def test_synthesize_creates_only_the_last_folder(tmp_path):
    refused(run("traces", "synthesize", "--out", str(tmp_path / "typo" / "deeper")), "no such directory")
    assert not (tmp_path / "typo").exists()
    assert run("traces", "synthesize", "--out", str(tmp_path / "new")).returncode == 0


def test_the_writer_refuses_fifos_devices_links_and_folders(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    link = tmp_path / "link.urdf"
    link.symlink_to(tmp_path / "target.urdf")
    for target, why in ((fifo, "not a regular file"), ("/dev/null", "not a regular file"),
                        (link, "symbolic link"), (tmp_path, "is a directory")):
        refused(run("robot", "urdf", "--out", str(target), "--force"), why)
    assert fifo.exists() and not (tmp_path / "target.urdf").exists() and Path("/dev/null").is_char_device()


def test_an_existing_output_needs_force(tmp_path):
    out = tmp_path / "robot.urdf"
    out.write_text("keep")
    refused(run("robot", "urdf", "--out", str(out)), "already exists", "--force")
    assert out.read_text() == "keep"
    assert run("robot", "urdf", "--out", str(out), "--force").returncode == 0 and out.read_text() != "keep"


# ---- results lost late: refused before any simulation --------------------------------------

@pytest.mark.parametrize("args", [
    ("walk", "--seconds", LONG, "--csv", "{dir}"),
    ("mi-sweep", "--seconds", LONG, "--csv", "{dir}"),
    ("walk", "--seconds", LONG, "--csv", "/sys/medaextra.csv"),  # a folder that takes no new files
    ("mi-sweep", "--seconds", LONG, "--mi", "0.1", "0.006"),  # one bad MI in a list
])
def test_bad_outputs_and_lists_fail_before_the_simulation(tmp_path, args):
    r = run(*(a.format(dir=tmp_path) for a in args))
    refused(r)
    assert any(w in r.stderr for w in ("is a directory", "cannot write", "0.006"))


# ---- numbers: every option named, no tracebacks --------------------------------------------

@pytest.mark.parametrize("command", [("walk",), ("mi-sweep",), ("selforg",)])
@pytest.mark.parametrize("seconds", ["0", "-1", "0.001", "inf", "nan", "1e9", "abc"])
def test_bad_seconds(command, seconds):
    refused(run(*command, "--seconds", seconds), "--seconds", repr(seconds))


@pytest.mark.parametrize("args,named", [
    (("selforg", "--seeds", "1e9"), "--seeds"), (("selforg", "--seeds", "0"), "--seeds"),
    (("selforg", "--seeds", "1000000000"), "--seeds"), (("selforg", "--jobs", "0"), "--jobs"),
    (("robot", "check", "--targets", "100000000"), "--targets"), (("robot", "check", "--ticks", "-1"), "--ticks"),
    (("robot", "check", "--ticks", "0"), "--ticks"), (("walk", "--seed", "-3"), "--seed"),
    (("walk", "--alpha", "nan"), "--alpha"), (("selforg", "--neighbour", "inf"), "--neighbour"),
    (("selforg", "--knock", "LF@inf"), "--knock"), (("selforg", "--mi", "nan"), "--mi"),
    (("cpg", "period", "--mi", "nan"), "--mi"), (("walk", "--masses", "lead"), "masses = 'lead'"),
    (("selforg", "--rule", "tegotae", "--weights", "1,2"), "--weights"),
    (("selforg", "--rule", "tegotae", "--weights", "a,b,c"), "--weights"),
    (("selforg", "--rule", "tegotae", "--weights", "0.7,-0.1,0.2"), "--weights"),
    (("selforg", "--weights", "0.7,0.1,0.2"), "--rule tegotae"), (("selforg", "--rule", "owaki"), "--rule"),
    (("selforg", "--swing", "nan"), "--swing"), (("selforg", "--friction", "0"), "--friction"),
    (("selforg", "--swing", "0.5", "--mi", "0.2"), "swing_s"),
])
def test_bad_numbers_are_named(args, named):
    refused(run(*args), named)


def test_cpg_period_just_above_the_old_threshold():
    refused(run("cpg", "period", "--mi", "0.006"), "does not oscillate", "MI > 0.00818")
    r = run("cpg", "period", "--mi", "0.0083")
    assert r.returncode == 0 and float(r.stdout) > 500


def test_a_cache_dir_that_is_a_file(tmp_path):
    f = tmp_path / "not_a_dir"
    f.write_text("x")
    r = run("selforg", "--seeds", "1", "--seconds", LONG, env=dict(os.environ, MEDAEXTRA_CACHE_DIR=str(f)))
    refused(r, "not a directory", str(f))


def test_an_unreachable_dask_scheduler_is_a_clean_error():

    with pytest.raises(ValueError, match=r"run_seeds\.scheduler = 'tcp://127\.0\.0\.1:1'"):
        selforg.run_seeds(selforg.Cell(seconds=6.0), [1], scheduler="tcp://127.0.0.1:1", timeout_s=1.0)


def test_jobs_above_the_cores_are_capped_with_a_note(capsys):
    assert cli.main(["selforg", "--seeds", "1", "--seconds", "6", "--jobs", "64", "--no-cache"]) == 0
    assert "lowered to" in capsys.readouterr().err


def test_jobs_default_to_medaextra_jobs_capped_with_a_note_that_names_it(capsys, monkeypatch):
    monkeypatch.delenv("MEDAEXTRA_DASK", raising=False)
    monkeypatch.setenv("MEDAEXTRA_JOBS", "64")
    assert cli.main(["selforg", "--seeds", "1", "--seconds", "6", "--no-cache"]) == 0
    assert "MEDAEXTRA_JOBS=64 lowered to" in capsys.readouterr().err
    shown = " ".join(run("selforg", "--help").stdout.split())
    assert "(default: $MEDAEXTRA_JOBS, else every available core;" in shown and "default: $MEDAEXTRA_DASK" in shown


@pytest.mark.parametrize("name,value", [("MEDAEXTRA_JOBS", "abc"), ("MEDAEXTRA_JOBS", "0"),
                                        ("MEDAEXTRA_JOBS", "2.5"), ("MEDAEXTRA_DASK", "http://host:8786")])
def test_bad_worker_settings_are_named_before_any_seed(name, value):
    env = {k: v for k, v in os.environ.items() if k not in ("MEDAEXTRA_JOBS", "MEDAEXTRA_DASK")}
    refused(run("selforg", "--seeds", "2", "--seconds", LONG, "--no-cache", env={**env, name: value}),
            f"{name}={value!r} is invalid")


# ---- invalid output ------------------------------------------------------------------------

def test_json_output_is_strict_even_when_values_are_undefined():
    r = run("selforg", "--seeds", "1", "--seconds", "6", "--knock", "LF@5.999", "--no-cache", "--json")
    assert r.returncode == 0, r.stderr
    def no_constants(name):
        raise AssertionError(f"{name} in JSON output")
    out = json.loads(r.stdout, parse_constant=no_constants)
    seed = out["seeds"][0]
    assert seed["speed_after_bl_s"] is None and "speed_after_bl_s" in seed["undefined"]


# ---- Ctrl-C --------------------------------------------------------------------------------

@pytest.mark.slow
def test_ctrl_c_stops_cleanly():
    import select

    # as from a terminal: a shell that starts a job in the background (`cmd &`) ignores SIGINT for it,
    # and a Python started with SIGINT ignored never raises KeyboardInterrupt
    proc = subprocess.Popen([sys.executable, "-m", "medaextra", "walk", "--seconds", LONG],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen, deadline = b"", time.time() + 120
    while b"tick" not in seen and time.time() < deadline:  # the progress bar: imports done, simulating
        ready, _, _ = select.select([proc.stderr], [], [], 1.0)
        if ready:
            seen += os.read(proc.stderr.fileno(), 4096)
    assert b"tick" in seen, "the walk never started"
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    err = (seen + err).decode()
    assert proc.returncode == 130 and "interrupted" in err and "Traceback" not in err


# ---- tracker files -------------------------------------------------------------------------

def _set(tmp_path):
    d = tmp_path / "rec"
    d.mkdir(parents=True)
    synthetic.write_synthetic_set(d)
    return d


def test_unreadable_tracker_files_are_named(tmp_path, monkeypatch):

    d = _set(tmp_path)
    real = Path.read_bytes

    def denied(self):
        if self.name == "Tracker2.txt":
            raise PermissionError(13, "Permission denied", str(self))
        return real(self)

    monkeypatch.setattr(Path, "read_bytes", denied)
    with pytest.raises(kiel.TraceError, match=r"Tracker2\.txt: cannot read the tracker file \(Permission denied\)"):
        kiel.load_trackers(d)


def test_swapped_views_and_backward_traces_are_errors(tmp_path):
    d = _set(tmp_path)
    for a, b in (("Tracker1.txt", "Tracker4.txt"), ("Tracker2.txt", "Tracker5.txt"), ("Tracker3.txt", "Tracker6.txt")):
        ta, tb = (d / a).read_bytes(), (d / b).read_bytes()
        (d / a).write_bytes(tb)
        (d / b).write_bytes(ta)
    refused(run("traces", "summary", str(d)), "swapped")
    d2 = _set(tmp_path / "b")
    lines = (d2 / "Tracker1.txt").read_text().splitlines()
    flipped = ["x,y"] + [f"{2000 - float(l.split(',')[0])!r},{l.split(',')[1]}" for l in lines[1:]]
    (d2 / "Tracker1.txt").write_text("\r\n".join(flipped) + "\r\n")
    refused(run("traces", "summary", str(d2)), "Tracker1.txt", "backward")


def test_a_truncated_last_line_is_an_error(tmp_path):
    d = _set(tmp_path)
    data = (d / "Tracker3.txt").read_bytes()
    (d / "Tracker3.txt").write_bytes(data.rstrip(b"\r\n")[:-3])
    refused(run("traces", "summary", str(d)), "Tracker3.txt", "truncated")
    (d / "Tracker3.txt").write_bytes(data.rstrip(b"\r\n"))  # complete, only the final line break missing
    assert run("traces", "summary", str(d)).returncode == 0


def test_an_empty_mapping_is_an_error(tmp_path):

    with pytest.raises(kiel.TraceError, match="at least one leg"):
        kiel.load_trackers(_set(tmp_path), mapping={})


def test_warnings_are_printed_when_the_analysis_then_fails(tmp_path):
    d = _set(tmp_path)
    (d / "Tracker1.txt").write_text("\r\n".join((d / "Tracker1.txt").read_text().splitlines()[:-3]) + "\r\n")
    (d / "Tracker6.txt").write_text("x,z\r\n1,2\r\n")
    r = run("traces", "summary", str(d))
    refused(r, "warning:", "Tracker1.txt: 957 frames", "Tracker6.txt:1: header")


def test_a_corrupted_network_file_is_named(tmp_path):
    from medaextra.paths import DATA_DIR

    good = (DATA_DIR / "derived" / "rbf_thesis.npz").read_bytes()
    for i, damaged in enumerate((good[: len(good) // 2], good[:200] + bytes(b ^ 0x5A for b in good[200:260]) + good[260:])):
        path = tmp_path / f"bad{i}.npz"
        path.write_bytes(damaged)
        with pytest.raises(ValueError, match=rf"bad{i}\.npz: not a readable premotor network file"):
            premotor.load(path)


def test_a_robot_under_negative_gravity_is_refused_and_a_flying_robot_flagged():
    import numpy as np

    from medaextra.sim.physics import SimParams
    from medaextra.sim.world import Simulator

    with pytest.raises(ValueError, match=r"SimParams\.gravity_m_s2 = -9\.81"):
        SimParams(gravity_m_s2=-9.81)
    with Simulator(SimParams(mode="free", on_failure="flag")) as sim:
        sim.set_base_pose((0.0, 0.0, 3.0))
        obs = sim.step(np.asarray(sim.pose))
        assert obs.failure and "left the ground" in obs.failure


# ---- outputs: the shipped data, one file for two outputs, empty paths, stdout ------------------

def _shipped_bytes():
    return {p.name: p.read_bytes() for p in sorted(synthetic.SYNTHETIC_DIR.iterdir())}


def test_synthesize_with_another_seed_does_not_replace_the_shipped_set():
    from medaextra.paths import DATA_DIR

    before, manifest = _shipped_bytes(), (DATA_DIR / "MANIFEST.csv").read_bytes()
    refused(run("traces", "synthesize", "--seed", "5"), "--seed 5", "--force", "--out")
    assert _shipped_bytes() == before and (DATA_DIR / "MANIFEST.csv").read_bytes() == manifest


def test_synthesize_with_the_shipped_seed_needs_no_force(monkeypatch, capsys):
    calls = []
    monkeypatch.setattr(synthetic, "regenerate_shipped", lambda seed: calls.append(seed) or [])  # write nothing
    assert cli.main(["traces", "synthesize"]) == 0 and calls == [synthetic.DEFAULT_SEED]
    assert cli.main(["traces", "synthesize", "--seed", "5"]) == 2 and calls == [synthetic.DEFAULT_SEED]
    assert "--force" in capsys.readouterr().err
    assert cli.main(["traces", "synthesize", "--seed", "5", "--force"]) == 0 and calls[-1] == 5


def test_video_and_csv_naming_one_file_are_refused_before_the_walk(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sub").mkdir()
    for video, csv in (("x.mp4", "x.mp4"), ("x.mp4", "sub/../x.mp4"), (str(tmp_path / "x.mp4"), "./x.mp4")):
        refused(run("walk", "--seconds", LONG, "--video", video, "--csv", csv, "--force"), "--csv and --video",
                "same file")
    assert not (tmp_path / "x.mp4").exists()


@pytest.mark.parametrize("args, named", [
    (("walk", "--seconds", LONG, "--video", ""), "--video = ''"),
    (("walk", "--seconds", LONG, "--csv", ""), "--csv = ''"),
    (("walk", "--seconds", LONG, "--video", " "), "--video = ' '"),
    (("mi-sweep", "--seconds", LONG, "--csv", ""), "--csv = ''"),
    (("rbf", "train", "--out", ""), "--out = ''"),
    (("robot", "urdf", "--out", ""), "--out = ''"),
    (("traces", "synthesize", "--out", ""), "--out = ''"),
])
def test_empty_output_paths_are_errors(args, named, tmp_path):
    before = set(Path.cwd().iterdir())
    refused(run(*args), named, "empty path")
    assert set(Path.cwd().iterdir()) == before


def test_robot_urdf_to_dash_writes_stdout(tmp_path):
    r = subprocess.run([sys.executable, "-m", "medaextra", "robot", "urdf", "--out", "-"], capture_output=True,
                       text=True, timeout=90, cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.startswith("<?xml") and not (tmp_path / "-").exists()


@pytest.mark.parametrize("fps", ["30", "60", "3", "12.5"])
def test_a_video_rate_that_does_not_divide_the_control_rate_is_refused(fps, tmp_path):
    refused(run("walk", "--seconds", LONG, "--video", str(tmp_path / "w.mp4"), "--video-fps", fps),
            "--video-fps", "100 Hz", "20, 25, 50")
    assert not (tmp_path / "w.mp4").exists()


# ---- options that would be silently ignored ----------------------------------------------------

@pytest.mark.parametrize("args, named", [
    (("--rule", "tegotae", "--weights", "0.7,0.1,0.2"), "--rule tegotae needs --neighbour"),
    (("--rule", "tegotae"), "--rule tegotae needs --neighbour"),
    (("--rule", "neighbour"), "--rule neighbour needs --neighbour"),
    (("--rule", "local", "--neighbour", "5"), "--neighbour = 5 is invalid with --rule local"),
])
def test_selforg_rule_and_gain_that_would_be_ignored(args, named):
    refused(run("selforg", "--seconds", LONG, "--no-cache", *args), named)


# ---- notebooks, the CPG boundary, closed pipes ---------------------------------------------------

@pytest.mark.parametrize("text", ["{}", "[1]", "not json"])
def test_notebooks_refresh_names_a_file_that_is_no_notebook(tmp_path, text):
    nb = tmp_path / "bad.ipynb"
    nb.write_text(text)
    refused(run("notebooks", "refresh", str(nb)), f"{nb}: not a Jupyter notebook")
    assert nb.read_text() == text


def test_cpg_period_at_the_stated_threshold_is_refused_as_the_message_says():
    refused(run("cpg", "period", "--mi", "0.00818"), "does not oscillate", "MI > 0.00818")
    refused(run("cpg", "period", "--mi", "0.008179"), "MI > 0.00818")


@pytest.mark.parametrize("args", [("env", "--json"), ("robot", "urdf"), ("--help",)])
def test_a_closed_stdout_pipe_ends_quietly(args):
    read, write = os.pipe()
    os.close(read)  # the reader is gone before anything is written (``| head -c 0``)
    try:
        r = subprocess.run([sys.executable, "-m", "medaextra", *args], stdout=write, stderr=subprocess.PIPE,
                           text=True, timeout=90)
    finally:
        os.close(write)
    assert r.returncode in (0, 141), r.stderr
    assert "Traceback" not in r.stderr and "Broken pipe" not in r.stderr and "BrokenPipe" not in r.stderr, r.stderr
