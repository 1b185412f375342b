"""Notebook hygiene: committed notebooks are clean sources that the book and nbval both use.

nbval itself runs over ``notebooks/`` (``make nbval``); this module checks the committed files.
"""

import ast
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
def test_every_cell_has_its_own_id(path):
    """nbformat 4.5 gives each cell an id (a cell without one is a validation warning now, an error in later
    nbformat versions); a cell added by a script must get one too."""
    ids = [cell.get("id") for cell in load(path)["cells"]]
    assert None not in ids, f"{path.name}: cells {[i for i, v in enumerate(ids) if v is None]} have no id"
    assert len(set(ids)) == len(ids), f"{path.name}: cell ids repeat"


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


# ---- thin chapters: a chapter narrates, calls the package, glues and plots --------------------------------

MAX_CODE_LINES: int = 100
"""Lines of code a chapter may have, all its code cells together but its closing ``check_claims()``."""
THIN_RULES: tuple[str, ...] = ("functions", "setup_hidden", "line_lists", "code_lines", "fits_column")
"""The rules of a thin chapter: ``functions`` no ``def`` or ``lambda`` in a code cell (a helper belongs in
the package, with a docstring and a test); ``setup_hidden`` the setup cell (imports, constants) tagged
``hide-input``; ``line_lists`` every cell's source stored as a list of lines, as nbformat writes it;
``code_lines`` at most :data:`MAX_CODE_LINES` lines of code; ``fits_column`` every table and figure fits
the page's content column (checked on the built book, tests/test_book_browser.py)."""

NOT_YET_THIN: dict[str, dict[str, int | bool]] = {}
"""A ratchet, empty now that every chapter is thin: the rules a chapter still being thinned breaks. A number
is a ceiling (``functions``: def and lambda nodes, ``line_lists``: cells not stored as lists of lines,
``code_lines``: lines), so the chapter may only get thinner: lower it as the chapter thins. ``True`` excuses
the rule (``fits_column``: checked on the built book by tests/test_book_browser.py). An exception that is no
longer needed fails its test, so the dict cannot go stale: remove the entry when the chapter meets the rule."""


def code_cells(nb: dict) -> list[str]:
    """The sources of a notebook's code cells, without its closing ``check_claims()`` cell."""
    code = ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code"]
    return code[:-1] if code and code[-1].startswith("check_claims()") else code


def functions_defined(source: str) -> list[str]:
    """``def`` and ``lambda`` in a code cell's source (IPython ``%`` and ``!`` lines dropped), each as
    "def name" or "lambda" with its line."""
    python = "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines())
    return [f"def {node.name} (line {node.lineno})" if not isinstance(node, ast.Lambda) else f"lambda (line {node.lineno})"
            for node in ast.walk(ast.parse(python))
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))]


def is_line_list(source) -> bool:
    """Whether a cell's stored source is a list of lines as nbformat writes it: each ending in its one
    newline, but the last, which has none (a one-line cell is a list of one)."""
    return (isinstance(source, list) and all(isinstance(line, str) and "\n" not in line[:-1] for line in source)
            and all(line.endswith("\n") for line in source[:-1]) and not (source and source[-1].endswith("\n")))


def thin_violations(nb: dict) -> dict[str, int]:
    """How far a notebook (its raw JSON) breaks each rule of :data:`THIN_RULES` that its file shows (all but
    ``fits_column``): the count of offending nodes, cells or lines, 0 where it meets the rule."""
    code = code_cells(nb)
    first = next((c for c in nb["cells"] if c["cell_type"] == "code"), None)
    lines = sum(len(c.splitlines()) for c in code)
    return {
        "functions": sum(len(functions_defined(c)) for c in code),
        "setup_hidden": int(first is None or "hide-input" not in first.get("metadata", {}).get("tags", [])),
        "line_lists": sum(not is_line_list(c["source"]) for c in nb["cells"]),
        "code_lines": lines if lines > MAX_CODE_LINES else 0,
    }


def test_thin_chapter_rules_are_checked_as_documented():
    nb = {"cells": [
        {"cell_type": "code", "source": ["%matplotlib inline\n", "x = 1"], "metadata": {}},
        {"cell_type": "markdown", "source": "# one string\nwith a newline", "metadata": {}},
        {"cell_type": "code", "source": ["def f():\n", "    return lambda: 1\n", "!ls"], "metadata": {}},
        {"cell_type": "code", "source": ["check_claims()"], "metadata": {}},
    ]}
    assert thin_violations(nb) == {"functions": 2, "setup_hidden": 1, "line_lists": 1, "code_lines": 0}
    assert functions_defined(nb["cells"][2]["source"][0] + nb["cells"][2]["source"][1]) == ["def f (line 1)", "lambda (line 2)"]
    assert not is_line_list(["a\n", "b\n"]) and not is_line_list(["a\nb"]) and is_line_list([]) and is_line_list(["a"])
    nb["cells"][0]["metadata"]["tags"] = ["hide-input"]
    nb["cells"][0]["source"] = ["x = 1\n"] * (MAX_CODE_LINES - 4) + ["x = 1"]  # and 3 lines in cell 2
    assert thin_violations(nb) == {"functions": 2, "setup_hidden": 0, "line_lists": 1, "code_lines": 0}
    nb["cells"][0]["source"][-1] += "\n"
    nb["cells"][0]["source"] += ["y = 2"]
    assert thin_violations(nb)["code_lines"] == MAX_CODE_LINES + 1  # check_claims() is not counted


def test_not_yet_thin_names_only_chapters_and_rules_that_exist():
    names = {p.name for p in NOTEBOOKS}
    for name, rules in NOT_YET_THIN.items():
        assert name in names, f"NOT_YET_THIN: no notebook {name}"
        assert set(rules) <= set(THIN_RULES), f"NOT_YET_THIN[{name!r}]: unknown rules {set(rules) - set(THIN_RULES)}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_chapter_is_thin(path):
    """Each chapter narrates, calls, glues and plots (:data:`THIN_RULES`), but for what :data:`NOT_YET_THIN`
    still excuses, within its ceiling; an excuse that is no longer needed fails."""
    nb = load(path)
    excused = NOT_YET_THIN.get(path.name, {})
    problems = []
    for rule, found in thin_violations(nb).items():
        allowed = excused.get(rule)
        if allowed is None:
            if found:
                problems.append(f"{rule}: {found}")
        elif not found:
            problems.append(f"{rule}: met now; remove it from NOT_YET_THIN[{path.name!r}]")
        elif allowed is not True and found > allowed:
            problems.append(f"{rule}: {found}, more than the {allowed} NOT_YET_THIN[{path.name!r}] allows")
    if "functions" not in excused:
        problems += [f"functions: cell {i}: {f}" for i, c in enumerate(code_cells(nb)) for f in functions_defined(c)]
    assert not problems, f"{path.name} is not thin: " + "; ".join(problems)


def shown_claim_values(nb: dict) -> list[int]:
    """Code cells a reader sees whose last statement is a bare ``claim(...)``: Jupyter would show its return
    value (``True``) under the cell."""
    shown = []
    for i, c in enumerate(nb["cells"]):
        tags = c.get("metadata", {}).get("tags", [])
        if c["cell_type"] != "code" or "remove-cell" in tags or "remove-output" in tags:
            continue
        source = "".join(c["source"])
        python = "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines())
        body = ast.parse(python).body
        last = body[-1] if body else None
        if (isinstance(last, ast.Expr) and isinstance(last.value, ast.Call)
                and getattr(last.value.func, "id", None) == "claim" and not source.rstrip().endswith(";")):
            shown.append(i)
    return shown


def test_a_cell_ending_in_a_claim_is_caught_and_a_semicolon_silences_it():
    nb = {"cells": [{"cell_type": "code", "metadata": {}, "source": ["x = 1\n", "claim(x == 1, \"one\")"]},
                    {"cell_type": "code", "metadata": {}, "source": ["claim(True, \"t\");"]},
                    {"cell_type": "code", "metadata": {"tags": ["remove-cell"]}, "source": ["claim(True, \"t\")"]}]}
    assert shown_claim_values(nb) == [0]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_cell_shows_a_claims_return_value(path):
    cells = shown_claim_values(json.loads(path.read_text()))
    assert not cells, f"{path.name}: cells {cells} end with claim(...) and would show 'True': end the line with ';'"
