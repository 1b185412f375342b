"""Executing the book's notebooks before the build, several at once (``make book``'s step after
:mod:`medaextra.bookcache`).

Jupyter Book executes the notebooks it finds no cached outputs for one after the other, while it reads
them; most chapters keep both cores busy with their seeds, but their own serial parts (the drawn walks,
videos, tables and figures) leave one idle. :func:`execute` runs those notebooks first, ``jobs`` at a
time, each in its own process and kernel with this process's environment, the longest first
(:data:`FIRST`), and adds each that ran without an error to the Jupyter cache as Jupyter Book's cache
mode does itself: the same executor (:func:`jupyter_cache.executors.utils.single_nb_execution`), in the
notebook's folder, with the book's cell timeout, stored with
``cache_notebook_bundle(..., check_validity=False)``. The build then reads them from the cache. A
notebook that fails is not stored: the build executes it again and reports its error as usual, so the
outputs and the failures of a build are the same with or without this step.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from medaextra.bookcache import toc_pages
from medaextra.validation import invalid
from medaextra.workers import available_cores, run_parallel

FIRST: tuple[str, ...] = ("notebooks/10_emergence.ipynb", "notebooks/12_coordination.ipynb",
                          "notebooks/09_self_organized_gait.ipynb", "notebooks/07_online_adaptation.ipynb",
                          "notebooks/08_gait.ipynb")
"""The chapters that take longest in full mode (on 2 cores about 13, 12, 6 and 4 minutes, then 1), started
first in this order; chapter 08 after 07, whose seeds it reads from the result cache."""


def pending(cache_dir: Path, pages) -> list[Path]:
    """The notebooks (``.ipynb``) among ``pages`` whose code the Jupyter cache at ``cache_dir`` has no
    executed record of (MyST Markdown pages are left to the build)."""
    import nbformat
    from jupyter_cache import get_cache

    cache = get_cache(str(cache_dir))
    out = []
    for page in pages:
        page = Path(page)
        if page.suffix != ".ipynb":
            continue
        try:
            cache.match_cache_notebook(nbformat.read(page, as_version=4))
        except KeyError:
            out.append(page)
    return out


def ordered(pages, root: Path) -> list[Path]:
    """``pages`` with those of :data:`FIRST` first (in its order), the others after them as given."""
    rank = {name: i for i, name in enumerate(FIRST)}
    key = {p: rank.get(Path(p).resolve().relative_to(Path(root).resolve()).as_posix(), len(FIRST)) for p in pages}
    return sorted(pages, key=lambda p: key[p])


def _execute(item: tuple) -> tuple[str, str | None, float, str | None]:
    """One notebook executed as Jupyter Book executes it: (path, the executed notebook as text or None,
    seconds, the error's traceback or None)."""
    import nbformat
    from jupyter_cache.executors.utils import single_nb_execution

    path, timeout = item
    nb = nbformat.read(path, as_version=4)
    result = single_nb_execution(nb, cwd=str(Path(path).parent), allow_errors=False, timeout=timeout,
                                 meta_override=True)
    if result.err is not None:
        return path, None, result.time, result.exc_string
    return path, nbformat.writes(nb), result.time, None


def execute(cache_dir: Path, pages, root: Path, jobs: int = 2, timeout: int = 3600, echo=print) -> dict:
    """Execute every :func:`pending` notebook, ``jobs`` at a time (at most the cores), and store those that
    ran without an error in the Jupyter cache at ``cache_dir``.

    Returns
    -------
    dict
        Notebook path -> seconds it took, or the error's traceback (str) for one that failed.
    """
    import nbformat
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise invalid("book-execute", "jobs", jobs, "a whole number >= 1")
    todo = ordered(pending(cache_dir, pages), root)
    if not todo:
        echo("book: every notebook's outputs are in the cache")
        return {}
    jobs = min(jobs, available_cores(), len(todo))
    echo(f"book: executing {len(todo)} notebook(s), {jobs} at a time: "
         + ", ".join(Path(p).name for p in todo))
    start = time.perf_counter()
    cache = get_cache(str(cache_dir))
    out = {}
    for path, text, seconds, error in run_parallel(_execute, [(str(p), timeout) for p in todo], jobs=jobs):
        if error is None:
            cache.cache_notebook_bundle(CacheBundleIn(nbformat.reads(text, as_version=4), str(Path(path).resolve()),
                                                      data={"execution_seconds": seconds}),
                                        check_validity=False, overwrite=True)
            echo(f"book: executed {path} in {seconds:.0f} s")
            out[path] = seconds
        else:
            echo(f"book: {path} failed after {seconds:.0f} s: the build executes it again and reports the error")
            out[path] = error
    echo(f"book: notebooks executed in {time.perf_counter() - start:.0f} s")
    return out


def command(args: argparse.Namespace) -> int:
    """``medaextra book-execute``: :func:`execute` before a build (the build reports any failure)."""
    import yaml

    toc = Path(args.toc)
    if not toc.is_file():
        raise FileNotFoundError(f"{toc}: no table of contents (run it in the book's folder, or give --toc)")
    root = toc.resolve().parent
    config = root / "_config.yml"
    settings = yaml.safe_load(config.read_text(encoding="utf-8")) if config.is_file() else {}
    timeout = int(((settings or {}).get("execute") or {}).get("timeout", 3600))
    execute(Path(args.cache), toc_pages(toc), root, jobs=args.jobs, timeout=timeout)
    return 0
