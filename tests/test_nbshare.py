"""nbval's run handed to the test build (tests/nbshare.py): what passed is shared, and only under the
code and settings it ran with."""

import json
import os
import subprocess
import sys

import nbformat
import pytest

import nbshare

pytestmark = pytest.mark.slow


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
