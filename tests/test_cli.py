import json
import subprocess
import sys

from medaextra import cli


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
    assert abs(data["mass_models"]["thesis"]["total_kg"] - 18.0242) < 1e-4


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
