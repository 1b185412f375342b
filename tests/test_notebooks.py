"""Notebook hygiene: committed notebooks are clean sources that the book and nbval both use.

nbval itself runs over ``notebooks/`` (``make nbval``); this module checks the committed files.
"""

import json
from pathlib import Path

import pytest
import yaml

from medaextra.notebook import keeps_output

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def load(path):
    return json.loads(path.read_text(encoding="utf-8"))


def toc_files():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    files = [toc["root"]]
    for part in toc.get("parts", []):
        files += [c["file"] for c in part.get("chapters", [])]
    return files


def test_there_are_notebooks():
    assert NOTEBOOKS, "no notebooks found"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_kernel_is_python3(path):
    assert load(path)["metadata"]["kernelspec"]["name"] == "python3"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_only_reference_cells_keep_outputs(path):
    for i, cell in enumerate(load(path)["cells"]):
        if cell["cell_type"] != "code":
            continue
        assert "execution" not in cell.get("metadata", {}), f"{path.name} cell {i}: execution timing metadata stored"
        if keeps_output(cell):
            assert cell.get("execution_count"), f"{path.name} cell {i}: reference cell must keep its execution count"
            assert cell["outputs"], f"{path.name} cell {i}: NBVAL_CHECK_OUTPUT cell has no reference output"
            for out in cell["outputs"]:
                assert out["output_type"] in {"stream", "execute_result"}, f"{path.name} cell {i}: {out['output_type']}"
                assert out.get("name", "stdout") == "stdout", f"{path.name} cell {i}: reference output on stderr"
        else:
            assert cell["outputs"] == [], f"{path.name} cell {i}: stored outputs (strip them)"
            assert cell.get("execution_count") is None, f"{path.name} cell {i}: execution count stored"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_figures_have_captions_and_unique_names(path):
    names = []
    for cell in load(path)["cells"]:
        fig = cell.get("metadata", {}).get("mystnb", {}).get("figure")
        if fig is not None:
            assert fig.get("caption"), f"{path.name}: figure without caption"
            assert fig.get("name", "").startswith("fig-"), f"{path.name}: figure name must start with fig-"
            names.append(fig["name"])
    assert len(names) == len(set(names))


def test_figure_names_unique_across_book():
    names = [c["metadata"]["mystnb"]["figure"]["name"] for p in NOTEBOOKS for c in load(p)["cells"]
             if "figure" in c.get("metadata", {}).get("mystnb", {})]
    assert len(names) == len(set(names))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_first_cell_is_a_title_and_setup_reads_fast_mode(path):
    cells = load(path)["cells"]
    assert cells[0]["cell_type"] == "markdown" and "".join(cells[0]["source"]).startswith("# ")
    setup = next(c for c in cells if c["cell_type"] == "code")
    assert "fast_mode()" in "".join(setup["source"])


def test_every_notebook_is_in_the_toc_and_every_toc_file_exists():
    listed = set(toc_files())
    for path in NOTEBOOKS:
        assert f"notebooks/{path.stem}" in listed, f"{path.name} is not in _toc.yml"
    for entry in listed:
        assert any((ROOT / f"{entry}{ext}").exists() for ext in (".ipynb", ".md")), f"{entry} missing"
