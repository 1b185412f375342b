"""A result cache that cannot lie: JSON entries keyed by their inputs *and* the code that made them.

Long experiments keep one entry per seed (:mod:`medaextra.experiments.selforg`,
:mod:`medaextra.experiments.replicates`). An entry is found by a key, the sha256 of

* a namespace (what was computed, e.g. ``"selforg.run_seed"``),
* the inputs (a JSON object: the parameters and the seed),
* the fingerprint of the code that computes it (:mod:`medaextra.fingerprint`): each experiment passes
  :func:`closure_fingerprint` of its own module, the sources of that module and of every
  ``medaextra`` module it imports, transitively, plus the lock file and ``pyproject.toml``, the
  shipped data under ``data/``, the tracker files of ``$MEDAEXTRA_KIEL_DIR`` when it is set, the
  perturbation ``$MEDAEXTRA_PERTURB`` and the versions of Python, numpy, pandas and pybullet. An edit
  of a figure (``plots/``), of a chapter's helpers (``notebook.py``) or of a notebook changes no key
  of a self-organization seed; an edit of the controller, the simulator or the gait analysis it runs
  changes every one. Without a fingerprint a cache uses :func:`code_fingerprint`, the same over every
  source of the package,
* the entry schema version.

The sources are hashed as they were when the process first imported ``medaextra``
(:data:`medaextra.SOURCES_AT_IMPORT`). If one that the fingerprint covers has changed since, the
process may be running older code than the files say, and the fingerprint raises
:class:`StaleCodeError`: restart the process (the Jupyter kernel) to run and cache the new code.
Results computed in worker processes carry the worker's fingerprint (of the same modules) and are
stored only if it is the caller's.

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
import stat
import tempfile
import warnings
from pathlib import Path

import numpy as np

from medaextra.fingerprint import (  # noqa: F401 - the fingerprints are part of the cache's interface
    FINGERPRINT_PACKAGES,
    KIEL_TRACKER_FILES,
    StaleCodeError,
    closure_fingerprint,
    code_fingerprint,
    fingerprint_inputs,
)
from medaextra.paths import atomic_target
from medaextra.settings import CACHE_ENV

SCHEMA_VERSION: int = 1
"""Version of the entry layout; a change makes every older entry a miss."""


MAX_ENTRY_BYTES: int = 32 * 2**20
"""Largest cache entry :meth:`ResultCache.get` reads, bytes. A self-organization seed of 40 s weighs
tens of kB and one of an hour (:data:`medaextra.validation.MAX_SECONDS`) a few MB; anything larger
is not an entry this package wrote."""


class CacheError(ValueError):
    """The cache folder cannot be used; the message names it."""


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
        The fingerprint of the code whose results it keeps, e.g. :func:`closure_fingerprint` of the
        experiment's module; default :func:`code_fingerprint` of the running package (every source).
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
