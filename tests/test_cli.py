import json
import subprocess
import sys

import pandas as pd
import pytest

from medaextra import cli
from medaextra.control.presets import EMERGENT_ALPHA
from medaextra.data import synthetic
from medaextra.experiments import selforg


def run(*args):
    return subprocess.run([sys.executable, "-m", "medaextra", *args], capture_output=True, text=True, timeout=120)


def test_module_help_lists_subcommands():
    r = run("--help")
    assert r.returncode == 0
    for word in ("morphology", "env", "notebooks"):
        assert word in r.stdout


def test_morphology_json():
    r = run("morphology", "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["body_length_m"] == 0.4265
    assert set(data["legs"]) == {"RF", "RM", "RH", "LF", "LM", "LH"}
    assert abs(data["mass_models"]["thesis"]["total_kg"] - 18.0242) < 1e-4  # §2.4


def test_bad_input_exits_2_with_one_line(tmp_path, capsys):
    code = cli.main(["notebooks", "refresh", str(tmp_path / "missing.ipynb")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "missing.ipynb: no such notebook" in err


def test_console_script_is_installed():
    import shutil
    exe = shutil.which("medaextra") or str(__import__("pathlib").Path(sys.executable).with_name("medaextra"))
    r = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.startswith("medaextra ")


def test_traces_summary_json():
    r = run("traces", "summary", "--json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)
    assert [row["leg"] for row in rows] == ["RF", "RM", "RH"]
    keys = {"leg", "stride_mm", "lift_mm", "lateral_excursion_mm", "swing_s", "duty_factor", "n_frames_used", "source"}
    for row in rows:
        assert set(row) == keys and "synthetic" in row["source"]
    assert abs(rows[1]["duty_factor"] - 0.77) < 0.03


def test_traces_summary_bad_input_names_file(tmp_path):
    synthetic.write_synthetic_set(tmp_path)
    (tmp_path / "Tracker2.txt").write_text("x,z\r\n1,2\r\n")
    r = run("traces", "summary", str(tmp_path), "--json")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().count("\n") == 0
    assert "Tracker2.txt:1: header is 'x,z', expected 'x,y'" in r.stderr


def test_cpg_period_cli():
    r = run("cpg", "period", "--mi", "0.1")
    assert r.returncode == 0 and r.stdout.strip() == "44.68"
    r = run("cpg", "period", "--mi", "0.005")
    assert r.returncode == 2 and "does not oscillate" in r.stderr and r.stderr.count("\n") == 1


def test_robot_urdf_to_stdout_and_file(tmp_path, capsys):
    assert cli.main(["robot", "urdf", "--masses", "insect"]) == 0
    assert capsys.readouterr().out.startswith('<?xml version="1.0"?>')
    out = tmp_path / "m.urdf"
    assert cli.main(["robot", "urdf", "--out", str(out)]) == 0
    assert "medaextra_thesis" in out.read_text()
    assert cli.main(["robot", "urdf", "--out", str(tmp_path / "missing" / "m.urdf")]) == 2
    assert "no such directory" in capsys.readouterr().err
    assert cli.main(["robot", "urdf", "--masses", "granite"]) == 2
    assert "unknown mass model 'granite'" in capsys.readouterr().err


def test_robot_check_json(capsys):
    assert cli.main(["robot", "check", "--json", "--targets", "20", "--ticks", "100"]) == 0
    res = json.loads(capsys.readouterr().out)
    for key in ("ik_fk_max_error_m", "standing_height_m", "static_torque_nm", "replay_foot_error_mm",
                "steps_per_s_closed_loop", "steps_per_s_bare", "ratio"):
        assert key in res
    assert res["ik_fk_max_error_m"] < 1e-6
    assert set(res["static_torque_nm"]) == {"thesis", "insect"}
    assert list(res["replay_foot_error_mm"]) == ["RF", "RM", "RH", "LF", "LM", "LH"]


def test_robot_tick_json(capsys):
    assert cli.main(["robot", "tick", "--json", "--preset", "thesis", "--seconds", "1", "--repeats", "1"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["preset"] == "thesis" and res["ticks"] == 100
    assert 0.0 < res["ratio"] < 1.0
    assert cli.main(["robot", "tick", "--seconds", "0.1"]) == 2
    assert "--seconds" in capsys.readouterr().err


def test_rbf_train_json(capsys):
    assert cli.main(["rbf", "train", "--json", "--preset", "thesis"]) == 0
    res = json.loads(capsys.readouterr().out)["thesis"]
    assert res["window"] == 8 and res["window_scan"]["thesis_window"] == 8
    assert 0 <= res["window_scan"]["best_window"] < 60
    rf = res["legs"]["RF"]
    assert set(rf) == {"TC", "CTr", "FTi", "contact"}
    assert rf["TC"]["rmse_closed"] <= rf["TC"]["rmse_delta"] and rf["TC"]["epochs"] >= 1
    assert res["wall_s"] > 0


def test_rbf_train_write_and_out_conflict(capsys, tmp_path):
    assert cli.main(["rbf", "train", "--write", "--out", str(tmp_path)]) == 2
    assert "not both" in capsys.readouterr().err


def test_mi_sweep_json_and_csv(capsys, tmp_path):
    out = tmp_path / "sweep.csv"
    assert cli.main(["mi-sweep", "--json", "--seconds", "1", "--mi", "0.1", "0.2", "--csv", str(out)]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [(r["mi"], r["leg"]) for r in rows[:2]] == [(0.1, "RF"), (0.1, "RM")] and len(rows) == 12
    assert all(r["rmse_mm"] > 0 and r["period_s"] > 0 for r in rows)
    assert out.is_file()
    assert cli.main(["mi-sweep", "--mi", "0.004"]) == 2
    assert "MI in (0.00818, 1]" in capsys.readouterr().err


def test_walk_json_and_csv(capsys, tmp_path):
    out = tmp_path / "walk.csv"
    assert cli.main(["walk", "--preset", "corrected", "--alpha", "0.1", "--seconds", "1.5", "--seed", "2",
                     "--json", "--csv", str(out), "--quiet"]) == 0
    res = json.loads(capsys.readouterr().out)
    for key in ("distance_m", "forward_speed_m_s", "speed_bl_s", "heading_change_deg", "fell", "alpha_final"):
        assert key in res
    assert len(res["alpha_final"]) == 6
    header = out.read_text().splitlines()[0]
    columns = header.split(",")
    assert columns[0] == "t" and {"foot_force_RF", "contact_RF", "alpha_LH", "cpg1_RF", "cpg2_RF", "base_x"} <= set(columns)
    assert cli.main(["walk", "--alpha", "strong", "--seconds", "1", "--quiet"]) == 2
    assert "--alpha = 'strong' is invalid" in capsys.readouterr().err


@pytest.mark.slow
def test_selforg_json(capsys):
    assert cli.main(["selforg", "--seeds", "2", "--alpha", "0", "--seconds", "6", "--no-cache", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert [s["seed"] for s in res["seeds"]] == [1, 2]
    for key in ("seed", "locked", "gait_class", "convergence_cycles", "convergence_s", "speed_bl_s", "fell",
                "contact_locked", "contact_class", "contact_convergence_cycles", "contact_mean_phases"):
        assert key in res["seeds"][0]
    assert len(res["seeds"][0]["contact_mean_phases"]) == 6
    for key in ("fraction_locked", "majority_class", "majority_fraction", "median_convergence_cycles",
                "contact_fraction_locked", "contact_majority_class", "contact_majority_fraction",
                "contact_median_convergence_cycles"):
        assert key in res
    assert cli.main(["selforg", "--seeds", "0"]) == 2
    assert res["preset"] == "selforg" and res["rule"] == "local"
    for key in ("clean_share", "contact_duty_factor", "commanded_duty_factor"):
        assert len(res["seeds"][0][key]) == 6
    assert len(res["clean_share"]) == len(res["duty_error"]) == 6


def test_selforg_rule_weights_swing_and_soft_feet_reach_the_cell(capsys):
    args = ["selforg", "--seeds", "1", "--seconds", "6", "--no-cache", "--json", "--rule", "tegotae", "--neighbour",
            "0.01", "--weights", "0.1,0.7,0.2", "--swing", "0.2", "--mi", "0.1", "--soft-feet", "--friction", "1.0"]
    assert cli.main(args) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["rule"] == "tegotae"
    assert dict(map(tuple, res["params"]["overrides"])) == {
        "feedback.rule": "tegotae", "feedback.neighbour_gain": 0.01, "feedback.anterior_weight": 0.1,
        "feedback.posterior_weight": 0.7, "feedback.contralateral_weight": 0.2, "swing_s": 0.2}
    assert dict(map(tuple, res["params"]["sim_overrides"])) == {
        "foot_stiffness_n_m": 2e4, "foot_damping_n_s_m": 600.0, "foot_friction": 1.0}
    assert abs(sum(res["seeds"][0]["commanded_duty_factor"]) / 6 - 0.55) < 0.05  # 1 - 0.2 s / 0.45 s


def test_selforg_knock_reports_recovery(capsys):
    assert cli.main(["selforg", "--seeds", "1", "--seconds", "8", "--knock", "LF@6", "--no-cache", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["params"]["perturbation"] == [["knock", "LF", 6.0]]
    rec = res["seeds"][0]["recovery"]
    assert {"pre_locked", "returned_cycles", "relocked_cycles", "final_distance"} <= set(rec)
    assert cli.main(["selforg", "--seeds", "1", "--knock", "LF30"]) == 2
    assert "--knock = 'LF30' is invalid" in capsys.readouterr().err
    assert cli.main(["selforg", "--seeds", "1", "--disable", "LH@10"]) == 2
    assert "reference leg" in capsys.readouterr().err


@pytest.mark.slow
def test_selforg_emergent_preset_and_its_uncoupled_control(capsys):
    base = ["selforg", "--preset", "emergent", "--seeds", "1", "--seconds", "6", "--no-cache", "--json"]
    assert cli.main(base) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["preset"] == "emergent" and res["rule"] == "tegotae"
    assert res["params"]["alpha"] == EMERGENT_ALPHA and res["params"]["mi"] is None
    seed = res["seeds"][0]
    assert len(seed["contact_duty_factor"]) == 6 and seed["alpha_final"] == [EMERGENT_ALPHA] * 6
    assert cli.main(base + ["--alpha", "0"]) == 0
    control = json.loads(capsys.readouterr().out)
    assert control["params"]["alpha"] == 0.0 and control["seeds"][0]["alpha_final"] == [0.0] * 6
    assert cli.main(base + ["--alpha", "adaptive", "--mi", "0.15"]) == 0
    adaptive = json.loads(capsys.readouterr().out)["seeds"][0]["alpha_final"]
    assert all(0.005 <= a <= 0.1 for a in adaptive) and len(set(adaptive)) == 1  # one shared error-budget gain


def test_walk_emergent_writes_the_measured_contacts(capsys, tmp_path):
    out = tmp_path / "emergent.csv"
    assert cli.main(["walk", "--preset", "emergent", "--seed", "3", "--seconds", "4", "--csv", str(out),
                     "--json", "--quiet"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["alpha_final"] == [EMERGENT_ALPHA] * 6
    frame = pd.read_csv(out)
    for leg in ("RF", "LH"):
        contact = frame[f"contact_{leg}"]  # the controller's: the filtered measured force above threshold
        assert (contact == frame[f"foot_contact_{leg}"]).mean() > 0.85  # the raw one, a few ticks earlier
        assert set(frame[f"contact_{leg}"]) == {0, 1}


def test_walk_video_is_written_and_bad_video_options_fail_before_the_walk(capsys, tmp_path):
    import imageio_ffmpeg

    out = tmp_path / "walk.mp4"
    assert cli.main(["walk", "--preset", "emergent", "--seconds", "1.2", "--video", str(out), "--video-from", "0.7",
                     "--video-fps", "10", "--quiet"]) == 0
    reader = imageio_ffmpeg.read_frames(str(out))
    next(reader)
    assert sum(1 for _ in reader) == 6  # 0.7 .. 1.2 s at 10 frames per second
    assert "wrote" in capsys.readouterr().err
    assert cli.main(["walk", "--seconds", "1", "--video", str(tmp_path / "walk.gif"), "--quiet"]) == 2
    assert "must end in .mp4 or .webm" in capsys.readouterr().err
    assert cli.main(["walk", "--seconds", "1", "--video", str(out), "--quiet"]) == 2  # exists, no --force
    assert "already exists" in capsys.readouterr().err
    assert cli.main(["walk", "--seconds", "1", "--video", str(tmp_path / "x.mp4"), "--video-from", "2", "--quiet"]) == 2
    assert "--video-from" in capsys.readouterr().err and not (tmp_path / "x.mp4").exists()


def test_selforg_mechanism_and_set_reach_the_cell(capsys):
    args = ["selforg", "--mechanism", "Cruse's rules", "--seeds", "1", "--seconds", "6", "--no-cache", "--json",
            "--set", "coordination.cruse_gain=0.5", "--set", "gate.timeout_s=0.25"]
    assert cli.main(args) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["preset"] == "emergent" and res["mechanism"] == "Cruse's rules" and res["coordination"] == "cruse"
    overrides = dict(map(tuple, res["params"]["overrides"]))
    assert overrides["coordination.rule"] == "cruse" and overrides["coordination.cruse_gain"] == 0.5
    assert overrides["gate.timeout_s"] == 0.25 and "tcs" in res["seeds"][0]
    assert cli.main(["selforg", "--mechanism", "Cruse's rules", "--preset", "thesis", "--seeds", "1"]) == 2
    assert "--preset = 'thesis' is invalid with --mechanism" in capsys.readouterr().err
    for bad, named in (("coordination.rule=walknet", "CoordinationParams.rule = 'walknet'"),
                       ("nofield=1", "'nofield'"), ("gate.timeout_s", "--set = 'gate.timeout_s' is invalid"),
                       ("gate.timeout_s=[1]", "must be a number")):
        assert cli.main(["selforg", "--seeds", "1", "--seconds", "6", "--no-cache", "--set", bad]) == 2
        assert named in capsys.readouterr().err


def test_sim_set_reaches_the_simulator_half_and_names_a_bad_field(capsys):
    args = ["selforg", "--mechanism", "Cruse's rules", "--seeds", "1", "--seconds", "6", "--no-cache", "--json",
            "--friction", "0.8", "--sim-set", "actuation.spring_nm_per_rad=80", "--sim-set", "foot_friction=1.0"]
    assert cli.main(args) == 0
    res = json.loads(capsys.readouterr().out)
    sim = [tuple(x) for x in res["params"]["sim_overrides"]]
    assert sim == [("foot_friction", 0.8), ("actuation.spring_nm_per_rad", 80), ("foot_friction", 1.0)]  # in order: the last wins
    cell = selforg.Cell(preset="emergent", sim_overrides=tuple(sim)).sim_params()
    assert cell.actuation.spring_nm_per_rad == 80 and cell.foot_friction == 1.0 and cell.foot_stiffness_n_m > 0
    for bad, named in (("nofield=1", "'nofield'"), ("actuation.spring_nm_per_rad", "--sim-set = 'actuation.spring_nm_per_rad' is invalid"),
                       ("actuation.spring_nm_per_rad=-5", "spring_nm_per_rad"), ("foot_friction=[1]", "must be a number")):
        assert cli.main(["selforg", "--seeds", "1", "--seconds", "6", "--no-cache", "--sim-set", bad]) == 2
        assert named in capsys.readouterr().err


def test_the_coordinated_preset_runs_its_rules_with_its_own_alpha(capsys):
    base = ["selforg", "--preset", "coordinated", "--seeds", "1", "--seconds", "6", "--no-cache", "--json"]
    assert cli.main(base) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["coordination"] == "cruse" and res["params"]["alpha"] == 0.0 and res["rule"] == "local"
