"""Which chapters ``make book`` re-executes: each page's cached outputs are kept while what it imports is unchanged.

Jupyter Book's cache (``execute_notebooks: cache``, a jupyter-cache folder such as
``_build/.jupyter_cache``) keys an executed notebook by its own code cells only. What its outputs also
depend on is the code it runs: the ``medaextra`` modules its code cells import (``import medaextra.x``,
``from medaextra.x import y``), their import closure (:func:`medaextra.imports.closure`), and the inputs
that are not source (lock file, shipped data, Kiel tracker files, perturbation, versions; see
:mod:`medaextra.fingerprint`). :func:`prune` keeps, beside the cache, the fingerprint of each page's
closure (a JSON file, :data:`FINGERPRINTS`), and before a build removes from the cache only the
records of the pages whose fingerprint changed, naming the modules that did. A page whose code cells
cannot be parsed counts as importing the whole package. The build must re-read every page
(``jupyter-book build --all``) so that a page whose record was removed is executed again.
"""

from __future__ import annotations

import argparse
import ast
import json
import re
from pathlib import Path

from medaextra.fingerprint import closure_fingerprint, closure_sources, code_fingerprint
from medaextra.imports import PACKAGE_NAME, module_name, module_path, package_folder, tree_imports
from medaextra.paths import atomic_target

FINGERPRINTS = "_build/.fingerprints.json"
"""Where :func:`prune` keeps each page's fingerprint (page path -> fingerprint and modules)."""
OLD_FINGERPRINT = "_build/.fingerprint"
"""The single fingerprint earlier builds kept (:func:`medaextra.fingerprint.code_fingerprint`)."""
FORMAT = 1
NOT_A_PAGE = "not a page of the book"
_CODE_CELL = re.compile(r"^(?P<fence>`{3,}|~{3,})\{code-cell\}[^\n]*\n(?P<body>.*?)^(?P=fence)[ \t]*$", re.M | re.S)


def code_cells(page: Path) -> list[str]:
    """The source of each code cell of a notebook (``.ipynb``) or MyST Markdown page (``{code-cell}``)."""
    page = Path(page)
    text = page.read_text(encoding="utf-8")
    if page.suffix == ".ipynb":
        try:
            cells = json.loads(text)["cells"]
        except (ValueError, KeyError, TypeError):
            raise ValueError(f"{page}: not a notebook (no JSON with a 'cells' list)") from None
        return ["".join(c["source"]) if isinstance(c.get("source"), list) else str(c.get("source", ""))
                for c in cells if isinstance(c, dict) and c.get("cell_type") == "code"]
    out = []
    for match in _CODE_CELL.finditer(text):
        lines = match["body"].splitlines()
        if lines and lines[0].strip() == "---":  # a YAML block of options
            end = next((i for i, line in enumerate(lines[1:], 1) if line.strip() == "---"), len(lines) - 1)
            lines = lines[end + 1:]
        while lines and lines[0].startswith(":"):  # :tags: [...] and other short options
            lines = lines[1:]
        out.append("\n".join(lines))
    return out


def page_modules(page: Path, package: Path | None = None) -> list[str] | None:
    """The ``medaextra`` modules the page's code cells import (sorted), or None when a cell is not
    Python that can be parsed (then the page counts as importing everything)."""
    package = package_folder() if package is None else Path(package)
    found = set()
    for source in code_cells(page):  # IPython's magics and shell lines (%, %%, !) are not Python: left out
        lines = ["" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines()]
        try:
            tree = ast.parse("\n".join(lines))
        except SyntaxError:
            return None
        found |= {name for name, _, _ in tree_imports(tree, package) if module_path(name, package) is not None}
    return sorted(found)


def _all_modules(package: Path) -> list[str]:
    return sorted(module_name(p, package) for p in package.rglob("*.py") if "__pycache__" not in p.parts)


def toc_pages(toc: Path) -> list[Path]:
    """The pages a Jupyter Book table of contents (``_toc.yml``) lists: every ``root`` and ``file``
    entry, with the suffix of the file that exists (``.ipynb`` or ``.md``)."""
    import yaml

    toc = Path(toc)
    out = []

    def walk(node):
        if isinstance(node, dict):
            for key in ("root", "file"):
                if isinstance(node.get(key), str):
                    name = toc.parent / node[key]
                    out.extend(p for p in [name, *(name.with_suffix(s) for s in (".ipynb", ".md"))]
                               if p.suffix in (".ipynb", ".md") and p.is_file())
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(yaml.safe_load(toc.read_text(encoding="utf-8")))
    return list(dict.fromkeys(out))


def fingerprints(pages, root: Path, code_root: Path | None = None) -> dict:
    """Each page's fingerprint (by path relative to ``root``), with the package sources and the other
    inputs they cover (the layout of :data:`FINGERPRINTS`).

    ``code_root`` is a repository whose package is hashed as its files are now (as in
    :func:`medaextra.fingerprint.closure_fingerprint`); by default the running package as imported.
    """
    package = package_folder() if code_root is None else Path(code_root) / PACKAGE_NAME
    every = _all_modules(package)
    out = {"format": FORMAT, "inputs": closure_fingerprint([], code_root),
           "sources": closure_sources(every, code_root), "pages": {}}
    for page in pages:
        modules = page_modules(page, package)
        modules = every if modules is None else modules
        entry = {"fingerprint": closure_fingerprint(modules, code_root),
                 "sources": sorted(closure_sources(modules, code_root))}
        out["pages"][Path(page).resolve().relative_to(Path(root).resolve()).as_posix()] = entry
    return out


def _why(page: str, old: dict | None, new: dict) -> str:
    """Why ``page`` is executed again (its record goes): the modules that changed, or the other inputs."""
    if old is None:
        return "the last build kept no fingerprints of this code (it ran on other code, or before there were any)"
    before = old.get("pages", {}).get(page)
    if before is None:
        return "no fingerprint of the code it ran under (new to the book?)"
    rels = set(before.get("sources", ())) | set(new["pages"][page]["sources"])
    old_src, new_src = old.get("sources", {}), new["sources"]
    changed = sorted(r for r in rels if old_src.get(r) != new_src.get(r) or
                     (r in before.get("sources", ())) != (r in new["pages"][page]["sources"]))
    names = [f"{PACKAGE_NAME}.{r[:-3].replace('/', '.')}".removesuffix(".__init__") for r in changed]
    why = [f"changed: {', '.join(names)}"] if names else []
    if old.get("inputs") != new["inputs"]:
        why.append("the lock file, data, Kiel tracker files, perturbation or versions changed")
    return "; ".join(why) or "its fingerprint changed"


def prune(cache_dir: Path, pages, root: Path, record: Path | None = None, dry_run: bool = False,
          code_root: Path | None = None) -> dict[str, str]:
    """Remove from the Jupyter cache the records of every page whose fingerprint changed; keep the new ones.

    Parameters
    ----------
    cache_dir : path
        The jupyter-cache folder (``_build/.jupyter_cache``); none yet: nothing to remove.
    pages : iterable of path
        The book's executable pages (:func:`toc_pages`).
    root : path
        The book's folder; pages are named relative to it in ``record``.
    record : path, optional
        The fingerprints of the last build; default ``root / FINGERPRINTS``. Without one, the single
        fingerprint of earlier builds (``root / OLD_FINGERPRINT``) vouches for every record when it is
        still :func:`code_fingerprint`; else every record is removed.
    dry_run : bool
        Only tell; remove and write nothing.
    code_root : path, optional
        Hash the package of this repository as it is now (:func:`fingerprints`); default the running one.

    Returns
    -------
    dict
        Page (or a record's path outside the pages) -> why its record was (or would be) removed.
    """
    root = Path(root)
    record = root / FINGERPRINTS if record is None else Path(record)
    new = fingerprints(pages, root, code_root)
    old = _read(record)
    if old is None and (root / OLD_FINGERPRINT).is_file() and \
            (root / OLD_FINGERPRINT).read_text().strip() == code_fingerprint(code_root):
        old = new  # the last build ran on exactly this code and these inputs
    removed: dict[str, str] = {}
    if Path(cache_dir).is_dir():
        try:
            from jupyter_cache import get_cache
        except ImportError:
            raise ValueError("the Jupyter cache needs jupyter-cache (pip install 'medaextra[book]')") from None
        cache = get_cache(str(cache_dir))
        for rec in cache.list_cache_records():
            page = _relative(rec.uri, root)
            if page not in new["pages"]:
                why = NOT_A_PAGE
            elif (old or {}).get("pages", {}).get(page, {}).get("fingerprint") != new["pages"][page]["fingerprint"]:
                why = _why(page, old, new)
            else:
                continue
            removed[page or rec.uri] = why
            if not dry_run:
                _remove(cache, rec.pk)
    if not dry_run:
        record.parent.mkdir(parents=True, exist_ok=True)
        with atomic_target(record) as tmp:
            tmp.write_text(json.dumps(new, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        (root / OLD_FINGERPRINT).unlink(missing_ok=True)  # superseded by the record
    return removed


def _remove(cache, pk: int) -> None:
    """Remove a record and its stored notebook (a record whose notebook is missing: the record)."""
    try:
        cache.remove_cache(pk)
    except KeyError:
        from jupyter_cache.cache.db import NbCacheRecord

        NbCacheRecord.remove_records([pk], cache.db)


def _relative(uri: str, root: Path) -> str | None:
    try:
        return Path(uri).resolve().relative_to(root.resolve()).as_posix()
    except ValueError:
        return None


def _read(path: Path) -> dict | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("format") == FORMAT else None


def command(args: argparse.Namespace) -> int:
    """``medaextra book-cache``: :func:`prune` before a build, saying which pages are executed again and why."""
    toc = Path(args.toc)
    if not toc.is_file():
        raise FileNotFoundError(f"{toc}: no table of contents (run it in the book's folder, or give --toc)")
    cache = Path(args.cache)
    removed = prune(cache, toc_pages(toc), toc.resolve().parent, record=args.fingerprints, dry_run=args.dry_run)
    verb = "would re-execute" if args.dry_run else "re-executing"
    if not cache.is_dir():
        print(f"book: no Jupyter cache yet ({cache}): every notebook is executed")
    for page, why in removed.items():
        print(f"book: removing the cached outputs of {page} ({why})" if why == NOT_A_PAGE else
              f"book: {verb} {page}: {why}")
    if cache.is_dir() and not removed:
        print("book: no notebook's imported modules, data or lock file changed: executed notebooks come from the "
              "cache (a notebook whose own code changed is executed again)")
    return 0
