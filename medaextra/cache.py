"""A result cache that cannot lie: JSON entries keyed by their inputs *and* the code that made them.

Long experiments (:mod:`medaextra.experiments.selforg`) keep one entry per seed. An entry is found by a key, the
sha256 of

* a namespace (what was computed, e.g. ``"selforg.run_seed"``),
* the inputs (a JSON object: the parameters and the seed),
* :func:`code_fingerprint`: every source file of the package, the lock file (``requirements.txt``)
  and ``pyproject.toml``, every shipped data file under ``data/``, the tracker files of
  ``$MEDAEXTRA_KIEL_DIR`` when it is set, the perturbation ``$MEDAEXTRA_PERTURB``
  (:func:`medaextra.settings.perturbation`), and the versions of Python, numpy, pandas and pybullet,
* the entry schema version.

The sources are hashed as they were when the process first imported ``medaextra``
(:data:`medaextra.SOURCES_AT_IMPORT`). If they have changed since, the process may be running older
code than the files say, and :func:`code_fingerprint` raises :class:`StaleCodeError`: restart the
process (the Jupyter kernel) to run and cache the new code. Results computed in worker processes
carry the worker's fingerprint and are stored only if it is the caller's.

The fingerprint is computed once per process and file: a file's digest is reused while its path,
size, modification time and inode are unchanged, so a long run of seeds reads the inputs once. Of
``$MEDAEXTRA_KIEL_DIR`` only the tracker files the loader reads are hashed
(:data:`KIEL_TRACKER_FILES`), not a video or anything else beside them.

The entry itself is a JSON file that repeats its schema version, key, namespace, inputs and
fingerprint and carries a sha256 checksum over all of them and the result. :meth:`ResultCache.get`
returns a result only if every one of these matches what was asked for; a moved, copied,
truncated or foreign entry (a pickle, say) is treated as absent and recomputed (with a
:class:`CacheWarning`). Nothing is ever unpickled: entries are parsed with :func:`json.loads` only.
Results must be JSON data without NaN or infinity (:func:`json_ready` makes them so).

What the checksum protects, and what not: it detects accidental damage (a truncated or partly
overwritten file, an entry copied to another key) and files that this module did not write. It is
not a signature: anyone who can write into the cache folder can edit a result *and* recompute the
checksum, and such an entry is served. What an edit can do is bounded by the result schema that
the caller passes to :meth:`ResultCache.get` (for the self-organization study
:meth:`medaextra.experiments.results.SeedResult.from_json`: types, required fields, physical ranges
and the seed itself); an entry that fails it is treated as absent. Keep the cache folder as private
as the results it holds.

The cache folder is input too, and treated so: only regular files of at most
:data:`MAX_ENTRY_BYTES` are read (symbolic links, FIFOs, devices and directories at an entry's path
are ignored, and replaced by :meth:`ResultCache.put` where that is safe), and an entry that is not
JSON (or nested too deeply to parse) is a miss. :meth:`ResultCache.check_writable` tells before a
long computation whether its results can be kept; a write that fails later (a full disk) warns and
loses only the cache entry, never the result.
"""

from __future__ import annotations

import errno
import hashlib
import json
import math
import os
import platform
import stat
import tempfile
import warnings
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np

import medaextra
from medaextra import source_digests
from medaextra.paths import atomic_target
from medaextra.settings import CACHE_ENV, perturbation

SCHEMA_VERSION: int = 1
"""Version of the entry layout; a change makes every older entry a miss."""


FINGERPRINT_PACKAGES: tuple[str, ...] = ("numpy", "pandas", "pybullet")


KIEL_TRACKER_FILES: tuple[str, ...] = tuple(f"Tracker{i}.txt" for i in range(1, 7))
"""The files of ``$MEDAEXTRA_KIEL_DIR`` that :func:`code_fingerprint` hashes: those the loader reads
(:data:`medaextra.data.kiel.KIEL_MAPPING`), not a video or anything else beside them."""


MAX_ENTRY_BYTES: int = 32 * 2**20
"""Largest cache entry :meth:`ResultCache.get` reads, bytes. A self-organization seed of 40 s weighs
tens of kB and one of an hour (:data:`medaextra.validation.MAX_SECONDS`) a few MB; anything larger
is not an entry this package wrote."""


class CacheError(ValueError):
    """The cache folder cannot be used; the message names it."""


class StaleCodeError(CacheError):
    """The package's sources changed after this process imported it."""


def _package_root() -> Path:
    return Path(__file__).resolve().parent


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


def fingerprint_inputs(root: Path | None = None) -> list[Path]:
    """The files :func:`code_fingerprint` hashes (package sources, lock file, shipped data, tracker folder)."""
    pkg = _package_root() if root is None else Path(root) / "medaextra"
    repo = pkg.parent
    files = [p for p in pkg.rglob("*.py") if "__pycache__" not in p.parts]
    return files + _other_inputs(repo)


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
    """sha256 (hex) of everything that can change a computed result (see the module docstring).

    ``root`` is a repository root whose files are hashed as they are now; by default the running
    package, whose sources are taken as this process imported them.

    Raises
    ------
    StaleCodeError
        (default ``root`` only) The package's sources have changed since this process imported it.
    """
    if root is not None:
        repo = Path(root)
        return _fingerprint(repo, source_digests(repo / "medaextra"))
    at_import = medaextra.SOURCES_AT_IMPORT
    now = source_digests()
    changed = sorted(k for k, v in now.items() if at_import.get(k) != v)
    changed += sorted(set(at_import) - set(now))
    if changed:
        raise StaleCodeError(f"medaextra's sources changed after this process imported them ({', '.join(changed[:5])}): "
                             "restart the process (the Jupyter kernel) so that the code that runs is the code on disk")
    return _fingerprint(_package_root().parent, at_import)


def _fingerprint(repo: Path, sources: dict[str, str]) -> str:
    h = hashlib.sha256(f"schema {SCHEMA_VERSION}\0".encode())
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


def json_ready(value):
    """``value`` as plain JSON data: numpy scalars and arrays become Python numbers and lists,
    tuples become lists, and NaN or infinity becomes None (``null``)."""
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if value is None or isinstance(value, str):
        return value
    raise TypeError(f"json_ready: {type(value).__name__} is not JSON data")


def canonical(value) -> str:
    """Compact, key-sorted JSON text of ``value`` (raises on NaN and infinity)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


class ResultCache:
    """JSON result entries in a folder; see the module docstring.

    Parameters
    ----------
    folder : path
        Created (with its parents) on first write; must not be a file.
    fingerprint : str, optional
        Default :func:`code_fingerprint` of the running package.
    """

    def __init__(self, folder: Path | str, fingerprint: str | None = None) -> None:
        self.folder = Path(folder)
        if self.folder.exists() and not self.folder.is_dir():
            raise CacheError(f"{self.folder}: the cache folder is not a directory (set {CACHE_ENV} to a folder "
                             "or remove the file)")
        self.fingerprint = fingerprint or code_fingerprint()
        self.hits = 0
        self.misses = 0
        self.rejected: list[str] = []

    def key(self, namespace: str, inputs: dict) -> str:
        """The entry key of ``inputs`` under ``namespace`` with this cache's fingerprint."""
        return _digest(canonical({"schema": SCHEMA_VERSION, "namespace": namespace, "inputs": inputs,
                                  "fingerprint": self.fingerprint}))

    def path(self, namespace: str, inputs: dict) -> Path:
        key = self.key(namespace, inputs)
        return self.folder / namespace / key[:2] / f"{key}.json"

    def check_writable(self) -> None:
        """Create the folder if needed and write and remove a probe file in it.

        Call it before a long computation whose results go into the cache, so that a cache that cannot
        keep them is an error before the work, not after it.

        Raises
        ------
        CacheError
            The folder cannot be created (a file on its path, say) or written (read-only, full disk);
            the message names the folder.
        """
        hint = f"set {CACHE_ENV} (or --cache-dir) to a writable folder, or run without the cache"
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CacheError(f"{self.folder}: cannot create the cache folder ({exc.strerror or exc}): {hint}") from None
        if not self.folder.is_dir():
            raise CacheError(f"{self.folder}: the cache folder is not a directory: {hint}")
        try:
            fd, probe = tempfile.mkstemp(dir=self.folder, prefix=".write-probe-", suffix=".tmp")
            try:
                os.write(fd, b"probe\n")
                os.fsync(fd)
            finally:
                os.close(fd)
                os.unlink(probe)
        except OSError as exc:
            raise CacheError(f"{self.folder}: the cache folder is not writable ({exc.strerror or exc}): {hint}") from None

    def get(self, namespace: str, inputs: dict, validate=None):
        """The stored result for ``inputs``, or None (no entry, or one that fails any check).

        ``validate``, if given, is called with the stored result and must raise :class:`ValueError`
        (or :class:`TypeError`) for a result that does not fit its schema; such an entry is treated as
        absent (a :class:`CacheWarning`), like any other that fails a check.
        """
        path = self.path(namespace, inputs)
        try:
            st = os.lstat(path)
        except (FileNotFoundError, NotADirectoryError):
            return None
        except OSError as exc:
            return self._reject(path, f"unreadable ({exc.strerror or exc})")
        if not stat.S_ISREG(st.st_mode):
            return self._reject(path, f"not a regular file ({_kind(st.st_mode)})")
        if st.st_size > MAX_ENTRY_BYTES:
            return self._reject(path, f"{st.st_size} bytes, more than an entry can weigh ({MAX_ENTRY_BYTES})")
        try:
            fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
            with os.fdopen(fd, "rb") as fh:
                if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):  # replaced between lstat and open
                    return self._reject(path, "not a regular file")
                data = fh.read(MAX_ENTRY_BYTES + 1)
        except FileNotFoundError:
            return None
        except OSError as exc:
            return self._reject(path, f"unreadable ({exc.strerror or exc})")
        if len(data) > MAX_ENTRY_BYTES:
            return self._reject(path, f"more than {MAX_ENTRY_BYTES} bytes, more than an entry can weigh")
        try:
            entry = json.loads(data.decode("utf-8"))
        except UnicodeDecodeError as exc:
            return self._reject(path, f"unreadable ({exc.reason})")
        except (ValueError, RecursionError):  # RecursionError: nested deeper than the parser goes
            return self._reject(path, "not JSON")
        if not isinstance(entry, dict):
            return self._reject(path, "not a JSON object")
        expected = {"schema": SCHEMA_VERSION, "key": path.stem, "namespace": namespace, "inputs": inputs,
                    "fingerprint": self.fingerprint}
        for field, value in expected.items():
            if entry.get(field) != value:
                return self._reject(path, f"its {field} does not match")
        try:
            body = canonical(_body(entry))
        except (ValueError, TypeError, RecursionError):
            return self._reject(path, "not strict JSON data")
        if "result" not in entry or entry.get("checksum") != _digest(body):
            return self._reject(path, "its checksum does not match its content")
        if validate is not None:
            try:
                validate(entry["result"])
            except (ValueError, TypeError, KeyError, AttributeError, RecursionError) as exc:
                return self._reject(path, f"its result does not fit the schema ({exc})")
        return entry["result"]

    def put(self, namespace: str, inputs: dict, result) -> Path | None:
        """Store ``result`` (JSON data) for ``inputs``; returns the entry's path.

        A symbolic link, FIFO or device at the entry's path is removed first (never followed); a
        directory there is left alone. When the entry cannot be written (that directory, a read-only
        folder, a full disk) a :class:`CacheWarning` says so and None is returned: the caller keeps
        its result, only the cache entry is lost.
        """
        path = self.path(namespace, inputs)
        entry = {"schema": SCHEMA_VERSION, "key": path.stem, "namespace": namespace, "inputs": inputs,
                 "fingerprint": self.fingerprint, "result": result}
        entry["checksum"] = _digest(canonical(_body(entry)))
        text = json.dumps(entry, indent=1, allow_nan=False)  # keeps the result's key order
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            try:
                st = os.lstat(path)
            except FileNotFoundError:
                st = None
            if st is not None and stat.S_ISDIR(st.st_mode):
                return self._not_stored(path, "a directory is in the way")
            if st is not None and not stat.S_ISREG(st.st_mode):
                os.unlink(path)  # a link, FIFO or device: removing it never touches what it points to
            with atomic_target(path) as tmp:
                tmp.write_text(text, encoding="utf-8")
        except (OSError, ValueError) as exc:  # ValueError: medaextra.paths.OutputError (a target that appeared)
            why = getattr(exc, "strerror", None) or str(exc)
            if getattr(exc, "errno", None) == errno.ENOSPC:
                why = "the disk is full"
            return self._not_stored(path, why)
        return path

    def _not_stored(self, path: Path, why: str) -> None:
        warnings.warn(f"cache entry {path} not written ({why}): the result is kept but not cached",
                      CacheWarning, stacklevel=3)
        return None

    def _reject(self, path: Path, why: str):
        self.rejected.append(f"{path}: {why}")
        warnings.warn(f"cache entry {path} ignored and recomputed: {why}", CacheWarning, stacklevel=3)
        return None


class CacheWarning(UserWarning):
    """A cache entry was found but rejected (it will be recomputed), or could not be written."""


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISLNK, "a symbolic link"), (stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a file"


def _body(entry: dict) -> dict:
    return {k: v for k, v in entry.items() if k != "checksum"}
