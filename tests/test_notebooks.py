"""Notebook hygiene: committed notebooks are clean sources that the book and nbval both use.

nbval itself runs over ``notebooks/`` (``make nbval``); this module checks the committed files.
"""

import json
import re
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


INTERNAL_DOCUMENTS = re.compile(r"IMPLEMENTATION_NOTES|PROTOTYPE_FINDINGS|ANCHORS|\bissues? #?\d+\b", re.IGNORECASE)


def _readable_sources():
    return ([*sorted((ROOT / "medaextra").rglob("*.py")), *NOTEBOOKS, *sorted((ROOT / "book").glob("*.md")),
             ROOT / "book" / "references.bib", ROOT / "_toc.yml", ROOT / "_config.yml"])


def test_the_book_and_package_cite_nothing_readers_do_not_have():
    """The team's working notes and its issue tracker do not ship; the book says what it needs itself."""
    hits = [f"{p.relative_to(ROOT)}: {m.group(0)}" for p in _readable_sources()
            for m in INTERNAL_DOCUMENTS.finditer(p.read_text(encoding="utf-8"))]
    assert not hits, hits


def _cited_keys():
    text = "".join(p.read_text(encoding="utf-8") for p in [*NOTEBOOKS, *sorted((ROOT / "book").glob("*.md"))])
    keys = set()
    for group in re.findall(r"\{cite(?::[pt])?\}`([^`]+)`", text):
        keys.update(k.strip() for k in group.split(","))
    return keys


def test_every_reference_is_cited_and_every_citation_exists():
    bib = set(re.findall(r"^@\w+\{([^,]+),", (ROOT / "book" / "references.bib").read_text(), re.MULTILINE))
    cited = _cited_keys()
    assert cited <= bib, f"cited but not in references.bib: {sorted(cited - bib)}"
    assert bib <= cited, f"in references.bib but never cited: {sorted(bib - cited)}"
    assert len(bib) >= 14


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_chapter_checks_claims_in_fast_mode_too(path):
    """Each chapter asserts what its prose says (notebook.claim) and not only in the full build."""
    code = ["".join(c["source"]) for c in load(path)["cells"] if c["cell_type"] == "code"]
    claims = [line for cell in code for line in cell.splitlines() if line.lstrip().startswith("claim(")]
    fast = [cell for cell in code if "claim(" in cell and "full_only=True" not in cell.replace(" ", "")]
    assert claims, f"{path.name}: no claim() checks"
    assert fast or any(keeps_output({"cell_type": "code", "source": c}) for c in code), \
        f"{path.name}: every check is full-build only"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_claim_runs_and_the_last_cell_reports_them_all(path):
    """claim() records a failure and goes on; the chapter's last cell raises naming every failed claim.
    A claim in a markdown cell would never run."""
    cells = load(path)["cells"]
    last = cells[-1]
    assert last["cell_type"] == "code" and "".join(last["source"]).startswith("check_claims()"), \
        f"{path.name}: the last cell must be check_claims()"
    for i, cell in enumerate(cells):
        if cell["cell_type"] == "markdown":
            assert "claim(" not in "".join(cell["source"]), f"{path.name} cell {i}: a claim in prose never runs"


def test_a_failing_chapter_does_not_stop_the_book():
    """The build goes on after a failing notebook and fails at the end (-W --keep-going), so one build
    shows every failing chapter."""
    execute = yaml.safe_load((ROOT / "_config.yml").read_text())["execute"]
    assert execute["raise_on_error"] is False and execute["allow_errors"] is False and execute["show_tb"] is True
    makefile = (ROOT / "Makefile").read_text()
    assert makefile.count("-n -W --keep-going") == 2
