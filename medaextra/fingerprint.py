"""What a result depends on, as one sha256: the code that computes it and everything else that can change it.

:func:`closure_fingerprint` is the key of a result: the sources of the modules that compute it and of
every ``medaextra`` module they import, transitively (:func:`medaextra.imports.closure`: imports at
module level and inside functions, and each package ``__init__`` on the way), plus what is not
source but can change a result: the lock file (``requirements.txt``) and ``pyproject.toml``, every
shipped data file under ``data/``, the tracker files of ``$MEDAEXTRA_KIEL_DIR`` when it is set (only
those the loader reads, :data:`KIEL_TRACKER_FILES`), the perturbation ``$MEDAEXTRA_PERTURB``
(:func:`medaextra.settings.perturbation`) and the versions of Python, numpy, pandas and pybullet. So
an edit of a figure (``plots/``) or of a chapter's helpers (``notebook.py``) changes the key of no
self-organization seed, while an edit of the controller changes every one.
:func:`code_fingerprint` is the same over *every* source of the package (what ``medaextra
fingerprint`` prints).

The sources are hashed as they were when the process first imported ``medaextra``
(:data:`medaextra.SOURCES_AT_IMPORT`). If one of those a fingerprint covers has changed since (or
any source was deleted), the process may be running older code than the files say, and the
fingerprint raises :class:`StaleCodeError`: restart the process (the Jupyter kernel). A change
outside the closure does not concern the result and is not an error.

A file's digest (and a source's imports) are computed once per process and reused while its path,
size, modification time and inode are unchanged, so a long run of seeds reads the inputs once.
"""

from __future__ import annotations

import hashlib
import os
import platform
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import medaextra
from medaextra import source_digests
from medaextra.imports import closure, package_folder
from medaextra.settings import perturbation

FINGERPRINT_VERSION: int = 1
"""Version of the fingerprint's layout; a change changes every fingerprint."""

FINGERPRINT_PACKAGES: tuple[str, ...] = ("numpy", "pandas", "pybullet")
"""Installed packages whose version is part of every fingerprint (besides Python's)."""

KIEL_TRACKER_FILES: tuple[str, ...] = tuple(f"Tracker{i}.txt" for i in range(1, 7))
"""The files of ``$MEDAEXTRA_KIEL_DIR`` that a fingerprint hashes: those the loader reads
(:data:`medaextra.data.kiel.KIEL_MAPPING`), not a video or anything else beside them."""


class StaleCodeError(ValueError):
    """The package's sources changed after this process imported it."""


_DIGESTS: dict[str, tuple[tuple, bytes]] = {}  # path -> ((size, mtime_ns, inode, device), sha256 digest)


def _file_digest(path: Path) -> bytes:
    """sha256 of a file's bytes, read in chunks, reused while its size, mtime and inode are unchanged."""
    st = path.stat()
    sig = (st.st_size, st.st_mtime_ns, st.st_ino, st.st_dev)
    memo = _DIGESTS.get(str(path))
    if memo is not None and memo[0] == sig:
        return memo[1]
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    _DIGESTS[str(path)] = (sig, h.digest())
    return h.digest()


def _hash_files(h, root: Path, paths: list[Path]) -> None:
    for path in sorted(paths):
        rel = path.relative_to(root).as_posix() if path.is_relative_to(root) else path.as_posix()
        h.update(rel.encode() + b"\0")
        try:
            h.update(_file_digest(path))
        except OSError as exc:  # an unreadable input is part of the state too
            h.update(f"unreadable: {exc.strerror}".encode())


def _package(root: Path | None) -> Path:
    return package_folder() if root is None else Path(root) / "medaextra"


def fingerprint_inputs(root: Path | None = None, modules=None) -> list[Path]:
    """The files a fingerprint hashes: the package's sources (those of the closure of ``modules``
    when given, :func:`closure_fingerprint`), the lock file, the shipped data and the tracker files."""
    pkg = _package(root)
    if modules is None:
        files = [p for p in pkg.rglob("*.py") if "__pycache__" not in p.parts]
    else:
        files = list(closure(modules, pkg).values())
    return files + _other_inputs(pkg.parent)


def _other_inputs(repo: Path) -> list[Path]:
    files = [p for p in (repo / "requirements.txt", repo / "pyproject.toml") if p.is_file()]
    data = repo / "data"
    if data.is_dir():
        files += [p for p in data.rglob("*") if p.is_file()]
    kiel = os.environ.get("MEDAEXTRA_KIEL_DIR", "").strip()
    if kiel and Path(kiel).expanduser().is_dir():
        folder = Path(kiel).expanduser()
        files += [folder / name for name in KIEL_TRACKER_FILES if (folder / name).is_file()]
    return files


def code_fingerprint(root: Path | None = None) -> str:
    """sha256 (hex) of every source of the package and of the other inputs (see the module docstring).

    ``root`` is a repository root whose files are hashed as they are now; by default the running
    package, whose sources are taken as this process imported them.

    Raises
    ------
    StaleCodeError
        (default ``root`` only) A source of the package has changed since this process imported it.
    """
    if root is not None:
        repo = Path(root)
        return _fingerprint(repo, source_digests(repo / "medaextra"))
    now = source_digests()
    return _fingerprint(package_folder().parent, _as_imported(now, set(now) | set(medaextra.SOURCES_AT_IMPORT)))


def closure_fingerprint(modules, root: Path | None = None) -> str:
    """sha256 (hex) of what the results of ``modules`` can depend on: the sources of their import
    closure and the other inputs (see the module docstring).

    Parameters
    ----------
    modules : iterable of str
        Module names, e.g. ``["medaextra.experiments.selforg"]`` (none: the other inputs only).
    root : path, optional
        A repository root whose files are hashed as they are now; by default the running package,
        whose sources are taken as this process imported them.

    Raises
    ------
    ValueError
        A name is not a module of the package.
    StaleCodeError
        (default ``root`` only) A source of the closure has changed since this process imported it,
        or a source of the package was deleted.
    """
    pkg = _package(root)
    files = {p.relative_to(pkg).as_posix(): p for p in closure(modules, pkg).values()}
    now = {rel: _digest_or_none(path) for rel, path in files.items()}
    if root is None:
        gone = {rel for rel in medaextra.SOURCES_AT_IMPORT if not (pkg / rel).is_file()}
        now = _as_imported(now, set(files) | gone)
    return _fingerprint(pkg.parent, now)


def closure_sources(modules, root: Path | None = None) -> dict[str, str]:
    """The sources (path in the package -> sha256) that :func:`closure_fingerprint` of ``modules``
    covers, as they are now (to tell which of them changed)."""
    pkg = _package(root)
    return {path.relative_to(pkg).as_posix(): _digest_or_none(path) or "unreadable"
            for path in closure(modules, pkg).values()}


def _digest_or_none(path: Path) -> str | None:
    try:
        return _file_digest(path).hex()
    except OSError:
        return None


def _as_imported(now: dict[str, str | None], names: set[str]) -> dict[str, str]:
    """The digests of the sources ``names`` as this process imported them; :class:`StaleCodeError` if any
    differs from ``now`` (changed, new or deleted)."""
    at_import = medaextra.SOURCES_AT_IMPORT
    changed = sorted(name for name in names if at_import.get(name) != now.get(name))
    if changed:
        raise StaleCodeError(f"medaextra's sources changed after this process imported them ({', '.join(changed[:5])}): "
                             "restart the process (the Jupyter kernel) so that the code that runs is the code on disk")
    return {name: at_import[name] for name in names}


def _fingerprint(repo: Path, sources: dict[str, str]) -> str:
    h = hashlib.sha256(f"schema {FINGERPRINT_VERSION}\0".encode())
    for rel, digest in sorted(sources.items()):
        h.update(f"medaextra/{rel}\0{digest}\0".encode())
    _hash_files(h, repo, _other_inputs(repo))
    h.update(f"perturbation {perturbation()!r}\0".encode())  # a perturbed result is another result
    h.update(f"python {platform.python_version()} {platform.machine()}\0".encode())
    for pkg in FINGERPRINT_PACKAGES:
        try:
            h.update(f"{pkg} {version(pkg)}\0".encode())
        except PackageNotFoundError:
            h.update(f"{pkg} missing\0".encode())
    return h.hexdigest()
