"""nbval's run handed to the test build (tests/nbshare.py): what passed is shared, and only under the
code and settings it ran with."""

import hashlib
import json
import os
import subprocess
import sys

import nbformat
import pytest

import nbshare



def _notebook(path, *sources):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [nbformat.v4.new_markdown_cell("# a chapter")] + [nbformat.v4.new_code_cell(s) for s in sources]
    nbformat.write(nb, str(path))
    return nb


def _nbval(root, share, *notebooks, env):
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "tests.nbshare", "--nbval-lax", "--nbval-current-env",
           "--nb-share", str(share), "-p", "no:cacheprovider", "--rootdir", str(notebooks[0].parent),
           *map(str, notebooks)]
    return subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=300)


@pytest.mark.slow
def test_a_passing_notebook_is_shared_with_its_outputs_and_a_failing_one_is_not(root, tmp_path, monkeypatch):
    env = {**os.environ, "MEDAEXTRA_FAST": "1", "MEDAEXTRA_KIEL_DIR": "", "MEDAEXTRA_CACHE_DIR": str(tmp_path / "c")}
    env.pop("MEDAEXTRA_LIVE", None)
    good = tmp_path / "nb" / "good.ipynb"
    good.parent.mkdir()
    src = _notebook(good, "x = 6 * 7\nprint('x is', x)", "from IPython.display import display\ndisplay({'a': 1}, raw=False)\nx")
    bad = _notebook(tmp_path / "nb" / "bad.ipynb", "y = 1", "1 / 0")
    share = tmp_path / "share"
    run = _nbval(root, share, good, tmp_path / "nb" / "bad.ipynb", env=env)
    assert run.returncode == 1 and "ZeroDivisionError" in run.stdout, run.stdout[-2000:]
    assert sorted(p.name for p in share.iterdir()) == ["good.ipynb", "manifest.json"]
    listed = json.loads((share / nbshare.MANIFEST).read_text())["notebooks"]
    assert listed == {"good.ipynb": hashlib.sha256((share / "good.ipynb").read_bytes()).hexdigest()}
    shared = nbformat.read(str(share / "good.ipynb"), as_version=4)
    code = [c for c in shared.cells if c.cell_type == "code"]
    assert [c.execution_count for c in code] == [1, 2]
    assert code[0].outputs[0]["text"] == "x is 42\n"
    assert code[1].outputs[-1]["output_type"] == "execute_result" and code[1].outputs[-1]["data"]["text/plain"] == "42"
    assert [c.source for c in code] == [c.source for c in src.cells if c.cell_type == "code"]

    for k in nbshare.ENV_KEYS:  # the build's settings equal nbval's: the notebook goes into the cache
        if env.get(k) is None:
            monkeypatch.delenv(k, raising=False)
        else:
            monkeypatch.setenv(k, env[k])
    from jupyter_cache import get_cache

    cache = tmp_path / "jcache"
    assert nbshare.seed(share, cache, good.parent) == ["good.ipynb"]
    _, merged = get_cache(str(cache)).merge_match_into_notebook(nbformat.read(str(good), as_version=4))
    assert [c.cell_type for c in merged.cells] == ["markdown", "code", "code"]
    assert merged.cells[1].outputs[0]["text"] == "x is 42\n"
    with pytest.raises(KeyError):  # the failing notebook is not there: the build executes it (and fails)
        get_cache(str(cache)).match_cache_notebook(bad)

    changed = nbformat.read(str(good), as_version=4)
    changed.cells[1].source = "x = 6 * 8"
    with pytest.raises(KeyError):  # a notebook edited since nbval ran does not match its entry
        get_cache(str(cache)).match_cache_notebook(changed)

    monkeypatch.setenv("MEDAEXTRA_FAST", "0")  # other settings than nbval's: nothing is seeded
    assert nbshare.seed(share, tmp_path / "jcache2", good.parent) == []
    monkeypatch.setenv("MEDAEXTRA_FAST", "1")
    manifest = json.loads((share / nbshare.MANIFEST).read_text())
    manifest["fingerprint"] = "0" * 64  # other code than nbval's: nothing is seeded
    (share / nbshare.MANIFEST).write_text(json.dumps(manifest))
    assert nbshare.seed(share, tmp_path / "jcache3", good.parent) == []
    assert nbshare.seed(tmp_path / "no-such-folder", tmp_path / "jcache4", good.parent) == []


def _share(tmp_path, monkeypatch):
    """A share folder as nbval leaves it: one notebook, a manifest of the conditions now and its digest."""
    for k in nbshare.ENV_KEYS:
        monkeypatch.delenv(k, raising=False)
    src = tmp_path / "nb"
    src.mkdir()
    _notebook(src / "good.ipynb", "print('hi')")
    share = tmp_path / "share"
    share.mkdir()
    text = (src / "good.ipynb").read_text()
    (share / "good.ipynb").write_text(text)
    manifest = {**nbshare.conditions(), "notebooks": {"good.ipynb": hashlib.sha256(text.encode()).hexdigest()}}
    (share / nbshare.MANIFEST).write_text(json.dumps(manifest))
    return share, src, manifest


def test_seed_takes_only_the_notebooks_the_manifest_lists_with_their_digest(tmp_path, monkeypatch, capsys):
    share, src, manifest = _share(tmp_path, monkeypatch)
    assert nbshare.seed(share, tmp_path / "j1", src) == ["good.ipynb"]
    nb = nbformat.read(str(share / "good.ipynb"), as_version=4)
    nb.cells[1].outputs = [nbformat.v4.new_output("stream", name="stdout", text="forged\n")]
    nbformat.write(nb, str(share / "good.ipynb"))  # outputs that nbval did not produce
    assert nbshare.seed(share, tmp_path / "j2", src) == []
    assert "differs from what nbval wrote" in capsys.readouterr().err
    del manifest["notebooks"]  # a manifest whose conditions match but that lists no notebooks
    (share / nbshare.MANIFEST).write_text(json.dumps(manifest))
    assert nbshare.seed(share, tmp_path / "j3", src) == []
    assert "does not list the notebooks" in capsys.readouterr().err


@pytest.mark.parametrize("text", ["{not json", "[" * 200_000, "\xff\xfe", "[1, 2]"])
def test_a_manifest_that_is_not_json_seeds_nothing_with_one_message(tmp_path, monkeypatch, capsys, text):
    share, src, _ = _share(tmp_path, monkeypatch)
    (share / nbshare.MANIFEST).write_bytes(text.encode("latin-1"))
    assert nbshare.seed(share, tmp_path / "j", src) == []
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("nbshare: ") and "executes every notebook" in err


def test_the_seed_command_on_a_broken_manifest_prints_one_line_and_no_traceback(tmp_path, monkeypatch):
    share, src, _ = _share(tmp_path, monkeypatch)
    (share / nbshare.MANIFEST).write_text("[" * 200_000)
    run = subprocess.run([sys.executable, "tests/nbshare.py", "seed", str(share), str(tmp_path / "j"), str(src)],
                         cwd=nbshare.Path(nbshare.__file__).resolve().parent.parent, capture_output=True, text=True,
                         timeout=120)
    assert run.returncode == 0 and "Traceback" not in run.stderr, run.stderr
    assert "cannot be read" in run.stderr and "0 notebook(s)" in run.stdout
