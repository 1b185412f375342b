"""The cell log of the book build: lines in the build's log, never in a cell's output."""

import json
import os
import subprocess
import sys
from types import SimpleNamespace

import pytest

from medaextra import progress
from medaextra.settings import PROGRESS_ENV, progress_mode


class _Events:
    def __init__(self):
        self.hooks = {}

    def register(self, name, fn):
        self.hooks.setdefault(name, []).append(fn)


def _shell():
    return SimpleNamespace(events=_Events())


def test_first_line_is_the_first_non_empty_line_cut_to_width():
    assert progress.first_line("\n  \n  x = 1  \ny = 2") == "x = 1"
    assert progress.first_line("a" * 100, width=10) == "aaaaaaa..."
    assert len(progress.first_line("b" * 100)) == progress.SHOWN_CHARS
    assert progress.first_line("") == ""


def test_a_cell_gets_a_start_and_an_end_line_numbered_in_running_order():
    lines, now = [], iter([10.0, 13.25, 20.0, 20.5])
    shell = _shell()
    log = progress.CellLog(write=lines.append, clock=lambda: next(now)).register(shell)
    assert shell.events.hooks == {"pre_run_cell": [log.pre_run_cell], "post_run_cell": [log.post_run_cell]}
    log.pre_run_cell(SimpleNamespace(raw_cell="pulsed = run()\nmore()"))
    log.post_run_cell(SimpleNamespace(success=True))
    log.pre_run_cell(SimpleNamespace(raw_cell="1 / 0"))
    log.post_run_cell(SimpleNamespace(success=False))
    assert lines == ["medaextra: cell 1 starts: pulsed = run()\n", "medaextra: cell 1 took 3.2 s\n",
                     "medaextra: cell 2 starts: 1 / 0\n", "medaextra: cell 2 took 0.5 s (it raised)\n"]
    log.post_run_cell(SimpleNamespace(success=True))  # no start seen: nothing
    assert len(lines) == 4


def test_log_cells_registers_once_per_shell_and_not_outside_ipython(monkeypatch):
    import IPython

    shell = _shell()
    first = progress.log_cells(shell)
    assert progress.log_cells(shell) is first and len(shell.events.hooks["pre_run_cell"]) == 1
    assert first.cell == 1 and first.start is not None  # the cell that registered it ends with a line too
    monkeypatch.setattr(IPython, "get_ipython", lambda: None)  # plain Python: no shell running
    assert progress.log_cells() is None
    running = _shell()
    monkeypatch.setattr(IPython, "get_ipython", lambda: running)  # in a kernel: the running shell by default
    assert progress.log_cells() is progress.log_cells(running) and "post_run_cell" in running.events.hooks


@pytest.mark.parametrize("value, expected", [("", False), ("0", False), ("1", True), ("On", True)])
def test_progress_mode_values(value, expected):
    assert progress_mode({PROGRESS_ENV: value}) is expected


def test_progress_mode_rejects_unknown_value_naming_it():
    with pytest.raises(ValueError, match="MEDAEXTRA_PROGRESS='later' is invalid"):
        progress_mode({PROGRESS_ENV: "later"})


def _notebook(path):
    sources = ["import medaextra.notebook", "x = 1 + 1\nprint(x)", "y = 2"]
    cells = [{"cell_type": "code", "id": f"c{i}", "metadata": {}, "outputs": [], "execution_count": None,
              "source": src} for i, src in enumerate(sources)]
    path.write_text(json.dumps({"cells": cells, "metadata": {}, "nbformat": 4, "nbformat_minor": 5}))


@pytest.mark.parametrize("on", [True, False])
def test_a_kernel_writes_the_lines_to_the_build_log_and_not_into_the_outputs(tmp_path, on):
    src, out = tmp_path / "nb.ipynb", tmp_path / "out.ipynb"
    _notebook(src)
    env = {k: v for k, v in os.environ.items() if k != "PYTEST_CURRENT_TEST"}  # the kernel as in a build
    env[PROGRESS_ENV] = "1" if on else "0"
    run = subprocess.run([sys.executable, "-m", "jupyter", "nbconvert", "--to", "notebook", "--execute", str(src),
                          "--output", str(out)], env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    if on:
        assert "medaextra: cell 1 took" in run.stderr  # the set-up cell, timed from the import
        assert "medaextra: cell 2 starts: x = 1 + 1" in run.stderr and "medaextra: cell 2 took" in run.stderr
        assert "medaextra: cell 3 starts: y = 2" in run.stderr and "medaextra: cell 4" not in run.stderr
    else:
        assert "medaextra: cell" not in run.stderr
    outputs = [o for c in json.loads(out.read_text())["cells"] for o in c["outputs"]]
    assert ["".join(o.get("text", "")) for o in outputs] == ["2\n"]  # the cell's own output only
