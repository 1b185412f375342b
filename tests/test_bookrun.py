"""Notebooks executed before the build, several at once: what ran goes into the Jupyter cache as the
build would store it, a failing notebook is left for the build, and the build then executes nothing."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from medaextra import bookrun

nbformat = pytest.importorskip("nbformat")
jupyter_cache = pytest.importorskip("jupyter_cache")


def _notebook(path: Path, *sources: str) -> None:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [nbformat.v4.new_markdown_cell(f"# {path.stem}")] + [nbformat.v4.new_code_cell(s) for s in sources]
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))


@pytest.fixture
def book(tmp_path):
    (tmp_path / "intro.md").write_text("# Intro\n\nProse only.\n")
    _notebook(tmp_path / "notebooks" / "a.ipynb", "import os\nprint('cwd', os.path.basename(os.getcwd()))")
    _notebook(tmp_path / "notebooks" / "b.ipynb", "x = 6 * 7\nx")
    (tmp_path / "_toc.yml").write_text("format: jb-book\nroot: intro\nchapters:\n  - file: notebooks/a\n"
                                       "  - file: notebooks/b\n")
    (tmp_path / "_config.yml").write_text("title: t\nexecute:\n  execute_notebooks: cache\n  timeout: 120\n")
    return tmp_path


def test_the_longest_chapters_start_first_and_08_after_07():
    root = Path("/book")
    pages = [root / "notebooks" / f"{n}.ipynb" for n in ("00_morphology", "07_online_adaptation", "08_gait",
                                                          "10_emergence", "12_coordination")]
    assert [p.stem for p in bookrun.ordered(pages, root)] == ["10_emergence", "12_coordination",
                                                             "07_online_adaptation", "08_gait", "00_morphology"]


@pytest.mark.slow
def test_executed_notebooks_are_cached_as_the_build_caches_them_and_a_failing_one_is_not(book):
    cache_dir = book / "_build" / ".jupyter_cache"
    _notebook(book / "notebooks" / "c.ipynb", "1 / 0")
    pages = [book / "intro.md", *(book / "notebooks" / f"{n}.ipynb" for n in "abc")]
    lines = []
    done = bookrun.execute(cache_dir, pages, book, jobs=2, timeout=120, echo=lines.append)
    assert set(map(Path, done)) == set(pages[1:]) and "ZeroDivisionError" in done[str(pages[3])]
    assert any("c.ipynb failed" in line for line in lines)
    cache = jupyter_cache.get_cache(str(cache_dir))
    _, merged = cache.merge_match_into_notebook(nbformat.read(str(pages[1]), as_version=4))
    assert merged.cells[1].outputs[0]["text"] == "cwd notebooks\n"  # run in the notebook's folder
    assert bookrun.pending(cache_dir, pages) == [pages[3]]  # the failing one is left for the build
    with pytest.raises(ValueError, match="book-execute.jobs"):
        bookrun.execute(cache_dir, pages, book, jobs=0)


@pytest.mark.slow
def test_the_build_reads_what_book_execute_ran(book):
    env = {k: v for k, v in os.environ.items() if not k.startswith("MEDAEXTRA_")}
    run = subprocess.run([sys.executable, "-m", "medaextra", "book-execute"], cwd=book, env=env,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and "executing 2 notebook(s), 2 at a time" in run.stdout, run.stdout + run.stderr
    jb = Path(sys.executable).parent / "jupyter-book"
    build = subprocess.run([str(jb), "build", ".", "--builder", "html"], cwd=book, env=env, capture_output=True,
                           text=True, timeout=600)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    assert "Executing notebook" not in build.stdout and build.stdout.count("Using cached notebook") == 2
    again = subprocess.run([sys.executable, "-m", "medaextra", "book-execute"], cwd=book, env=env,
                           capture_output=True, text=True, timeout=300)
    assert again.returncode == 0 and "every notebook's outputs are in the cache" in again.stdout
