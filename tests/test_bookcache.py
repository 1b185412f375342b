"""Which chapters a book build executes again: those whose imported modules (or other inputs) changed, no others."""

import json
import shutil
from pathlib import Path

import pytest

from medaextra import bookcache as B
from medaextra import cli
from medaextra.fingerprint import code_fingerprint
from tests.conftest import copy_repo

nbformat = pytest.importorskip("nbformat")
jupyter_cache = pytest.importorskip("jupyter_cache")

ROOT = Path(__file__).resolve().parent.parent

CHAPTERS = {
    "a": "%matplotlib inline\nfrom medaextra.plots.emergence import plot_budget\n",  # draws with plots.emergence
    "b": "from medaextra.legs import LEGS\nprint(LEGS)\n",  # only the leg order
}


def _notebook(path: Path, code: str) -> None:
    cell = nbformat.v4.new_code_cell(code, execution_count=1)
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text="ran\n")]
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# A chapter"), cell]), path)


@pytest.fixture
def book(tmp_path):
    """A copy of the package, its data and lock file, and a book of an intro and two chapters."""
    repo = copy_repo(tmp_path)
    (repo / "intro.md").write_text("# Intro\n\nProse only.\n")
    for name, code in CHAPTERS.items():
        _notebook(repo / "notebooks" / f"{name}.ipynb", code)
    (repo / "_toc.yml").write_text("format: jb-book\nroot: intro\nchapters:\n  - file: notebooks/a\n"
                                   "  - file: notebooks/b\n")
    return repo


def _executed(repo: Path) -> None:
    """What the build does for each chapter that is not in the cache: execute it and cache it."""
    cache = jupyter_cache.get_cache(str(repo / "_build" / ".jupyter_cache"))
    cached = {Path(r.uri).name for r in cache.list_cache_records()}
    for name in CHAPTERS:
        if f"{name}.ipynb" not in cached:
            cache.cache_notebook_file(str(repo / "notebooks" / f"{name}.ipynb"), check_validity=False)


def _records(repo: Path) -> list[str]:
    cache = jupyter_cache.get_cache(str(repo / "_build" / ".jupyter_cache"))
    return sorted(Path(r.uri).name for r in cache.list_cache_records())


def _edit(path: Path) -> None:
    path.write_text(path.read_text() + "\n# an edit\n")


def test_the_pages_and_what_they_import(book):
    pages = B.toc_pages(book / "_toc.yml")
    assert [p.relative_to(book).as_posix() for p in pages] == ["intro.md", "notebooks/a.ipynb", "notebooks/b.ipynb"]
    assert B.page_modules(pages[1], book / "medaextra") == ["medaextra.plots.emergence"]  # the magic is skipped
    assert B.page_modules(pages[0]) == []
    md = book / "page.md"
    md.write_text("# P\n\n```{code-cell} python3\n:tags: [hide-input]\nfrom medaextra.notebook import glue\n```\n\n"
                  "````{code-cell} ipython3\n---\ntags: [remove-cell]\n---\nimport medaextra.legs\n````\n\n"
                  "```python\nimport medaextra.cli  # not a code cell: never runs\n```\n")
    assert B.page_modules(md) == ["medaextra.legs", "medaextra.notebook"]
    _notebook(book / "broken.ipynb", "x = (\n")
    assert B.page_modules(book / "broken.ipynb") is None  # cannot be read: counts as importing everything


def test_a_module_only_one_chapter_imports_re_executes_only_that_chapter(book):
    pages = B.toc_pages(book / "_toc.yml")
    cache_dir = book / "_build" / ".jupyter_cache"

    def prune(**kw):
        return B.prune(cache_dir, pages, book, code_root=book, **kw)

    assert prune() == {} and not cache_dir.exists()  # the first build: no cache yet, every chapter runs
    record = json.loads((book / B.FINGERPRINTS).read_text())
    assert set(record["pages"]) == {"intro.md", "notebooks/a.ipynb", "notebooks/b.ipynb"}
    assert "plots/emergence.py" in record["pages"]["notebooks/a.ipynb"]["sources"]
    assert record["pages"]["notebooks/b.ipynb"]["sources"] == ["__init__.py", "legs.py"]
    _executed(book)
    assert prune() == {} and _records(book) == ["a.ipynb", "b.ipynb"]  # nothing changed: both from the cache

    _edit(book / "medaextra" / "plots" / "emergence.py")
    _edit(book / "medaextra" / "analysis" / "stats.py")  # imported by neither chapter
    expected = {"notebooks/a.ipynb": "changed: medaextra.plots.emergence"}
    assert prune(dry_run=True) == expected and _records(book) == ["a.ipynb", "b.ipynb"]
    assert prune() == expected and _records(book) == ["b.ipynb"]
    _executed(book)
    assert prune() == {} and _records(book) == ["a.ipynb", "b.ipynb"]  # kept under the new fingerprints

    _edit(book / "medaextra" / "legs.py")  # both import it (a through plots.emergence)
    removed = prune()
    assert set(removed) == {"notebooks/a.ipynb", "notebooks/b.ipynb"} and _records(book) == []
    assert removed["notebooks/b.ipynb"] == "changed: medaextra.legs"
    _executed(book)
    (book / "data" / "derived" / "rbf_corrected.npz").write_bytes(b"other weights")  # not source, still an input
    assert prune() == {p: "the lock file, data, Kiel tracker files, perturbation or versions changed"
                       for p in ("notebooks/a.ipynb", "notebooks/b.ipynb")}


def test_a_cache_of_an_earlier_build_is_trusted_only_on_the_same_code(book):
    pages = B.toc_pages(book / "_toc.yml")
    cache_dir = book / "_build" / ".jupyter_cache"
    _executed(book)
    old = book / B.OLD_FINGERPRINT
    old.write_text(code_fingerprint(book) + "\n")  # as `make book` kept it before per-chapter fingerprints
    assert B.prune(cache_dir, pages, book, code_root=book) == {} and _records(book) == ["a.ipynb", "b.ipynb"]
    assert not old.exists() and (book / B.FINGERPRINTS).is_file()
    (book / B.FINGERPRINTS).unlink()
    old.write_text("0" * 64 + "\n")  # the earlier build ran on other code
    removed = B.prune(cache_dir, pages, book, code_root=book)
    assert set(removed) == {"notebooks/a.ipynb", "notebooks/b.ipynb"} and _records(book) == []
    assert "no fingerprints" in removed["notebooks/a.ipynb"]


def test_a_record_of_no_page_goes_too(book):
    pages = B.toc_pages(book / "_toc.yml")
    cache_dir = book / "_build" / ".jupyter_cache"
    B.prune(cache_dir, pages, book, code_root=book)
    _executed(book)
    assert B.prune(cache_dir, pages[:2], book, code_root=book) == {"notebooks/b.ipynb": B.NOT_A_PAGE}


def test_the_command_says_what_it_re_executes_and_why(book, capsys):
    toc, cache_dir = book / "_toc.yml", book / "_build" / ".jupyter_cache"
    args = ["book-cache", "--toc", str(toc), "--cache", str(cache_dir)]
    assert cli.main(args) == 0
    assert "no Jupyter cache yet" in capsys.readouterr().out
    _executed(book)
    assert cli.main(args) == 0
    assert "come from the cache" in capsys.readouterr().out
    record = json.loads((book / B.FINGERPRINTS).read_text())
    record["sources"]["plots/emergence.py"] = "0" * 64  # as if the last build had run on another plots.emergence
    record["pages"]["notebooks/a.ipynb"]["fingerprint"] = "0" * 64
    (book / B.FINGERPRINTS).write_text(json.dumps(record))
    assert cli.main(args + ["--dry-run"]) == 0
    assert capsys.readouterr().out.strip() == \
        "book: would re-execute notebooks/a.ipynb: changed: medaextra.plots.emergence"
    assert _records(book) == ["a.ipynb", "b.ipynb"]
    assert cli.main(args) == 0 and _records(book) == ["b.ipynb"]
    assert cli.main(["book-cache", "--toc", str(book / "missing.yml")]) == 2
    assert "no table of contents" in capsys.readouterr().err
