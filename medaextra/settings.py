"""What the environment sets: fast mode for the book's tests, the folder of real Kiel recordings, the
result cache, a perturbation, and where the seeds of an experiment run.

``MEDAEXTRA_FAST``      shorter runs (the test suite's notebooks); see :func:`fast_mode`
``MEDAEXTRA_KIEL_DIR``  a folder of real Kiel tracker files (default: the synthetic stand-in)
``MEDAEXTRA_CACHE_DIR`` where experiments keep per-seed results (:func:`default_cache_dir`)
``MEDAEXTRA_PERTURB``   a relative perturbation that stands in for another CPU (:func:`perturbation`)
``MEDAEXTRA_JOBS``      worker processes when a call asks for none (:func:`jobs`; default: the cores)
``MEDAEXTRA_DASK``      ``local`` or a Dask scheduler's address: experiments send their seeds there
                        when a call names no scheduler (:func:`dask_scheduler`; default: worker processes)
"""

from __future__ import annotations

import math
import os
import re
import zlib
from pathlib import Path

import numpy as np

from medaextra.paths import repository_root

FAST_ENV = "MEDAEXTRA_FAST"
"""Environment variable that switches notebooks to short runs (tests, CI)."""


_TRUE = {"1", "true", "yes", "on"}


_FALSE = {"", "0", "false", "no", "off"}


def fast_mode(environ: dict[str, str] | None = None) -> bool:
    """Whether ``MEDAEXTRA_FAST`` asks for short runs.

    Accepts ``1/true/yes/on`` and ``0/false/no/off`` (any case) or unset.

    Raises
    ------
    ValueError
        For any other value, naming the variable and the value.
    """
    return _switch(FAST_ENV, environ)


def _switch(name: str, environ: dict[str, str] | None) -> bool:
    env = os.environ if environ is None else environ
    raw = env.get(name, "")
    value = raw.strip().lower()
    if value in _TRUE:
        return True
    if value in _FALSE:
        return False
    raise ValueError(f"{name}={raw!r} is invalid: use 1/true/yes/on or 0/false/no/off")


PROGRESS_ENV = "MEDAEXTRA_PROGRESS"
"""Environment variable that makes a chapter's kernel log each cell's start and time to the build's log
(:mod:`medaextra.progress`; the Makefile's book builds set it)."""


def progress_mode(environ: dict[str, str] | None = None) -> bool:
    """Whether ``MEDAEXTRA_PROGRESS`` asks for cell progress lines (values as :func:`fast_mode`'s)."""
    return _switch(PROGRESS_ENV, environ)


KIEL_DIR_ENV = "MEDAEXTRA_KIEL_DIR"
"""Environment variable naming a folder of real Kiel tracker files."""


CACHE_ENV = "MEDAEXTRA_CACHE_DIR"
"""Environment variable naming the cache folder (the Makefile sets one for tests, one for the book)."""


def default_cache_dir() -> Path:
    """``$MEDAEXTRA_CACHE_DIR``, or ``.cache/test`` (fast mode) / ``.cache/book`` in the repository."""
    env = os.environ.get(CACHE_ENV, "").strip()
    if env:
        return Path(env).expanduser()
    return repository_root() / ".cache" / ("test" if fast_mode() else "book")


PERTURB_ENV = "MEDAEXTRA_PERTURB"
"""Environment variable: the relative size of the perturbation of :func:`perturbed` (unset or 0: none)."""


PERTURB_MAX: float = 1e-3
"""The largest perturbation accepted: this is a stand-in for rounding, not a parameter change."""


PERTURB_SEED: int = 20261217
"""Seed of the perturbations' directions (one generator per stream, :func:`perturbed`)."""


def perturbation(environ: dict[str, str] | None = None) -> float:
    """The relative perturbation ``MEDAEXTRA_PERTURB`` asks for: 0 (unset or empty) up to :data:`PERTURB_MAX`.

    On another CPU the BLAS kernels and numpy's vectorised ``exp``/``tanh`` round differently, and a
    chaotic walk grows those 1e-16 .. 1e-11 differences into percent-level ones within seconds. The
    perturbation makes such a difference on purpose, on any machine: it moves the trained network
    weights and the controller's initial state by this relative amount (:func:`perturbed`). A build
    under it must keep every claim (claims are about statistics over seeds); it is part of every cache
    key (:func:`medaextra.cache.code_fingerprint`).

    Raises
    ------
    ValueError
        For a value that is not a number in [0, PERTURB_MAX], naming the variable and the value.
    """
    env = os.environ if environ is None else environ
    raw = env.get(PERTURB_ENV, "")
    if not raw.strip():
        return 0.0
    try:
        value = float(raw)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and 0.0 <= value <= PERTURB_MAX):
        raise ValueError(f"{PERTURB_ENV}={raw!r} is invalid: use a relative size between 0 and {PERTURB_MAX:g} "
                         "(e.g. 1e-9, the size of the differences between CPUs)")
    return value


def perturbed(values: np.ndarray, stream: str, scale: float | np.ndarray | None = None) -> np.ndarray:
    """``values`` moved by the relative perturbation :func:`perturbation` (a new array; ``values`` itself
    when there is none).

    Each element moves by ``rel * scale * z`` with ``z`` standard normal from a generator seeded by
    :data:`PERTURB_SEED` and ``stream`` (a name, e.g. ``"network weights"``), so the same stream gets
    the same direction in every process. ``scale`` defaults to each element's own magnitude (a
    relative change); pass 1 for states that can be exactly 0 (CPG outputs, O(1)).

    Parameters
    ----------
    values : array, any shape
    stream : str
    scale : float or array broadcastable to ``values``, optional
    """
    rel = perturbation()
    if rel == 0.0:
        return values
    a = np.asarray(values, float)
    rng = np.random.default_rng([PERTURB_SEED, zlib.crc32(stream.encode())])
    z = rng.standard_normal(a.shape)
    return a + rel * (np.abs(a) if scale is None else np.asarray(scale, float)) * z


JOBS_ENV = "MEDAEXTRA_JOBS"
"""Environment variable: worker processes for a call that asks for none (unset or empty: the cores)."""


MAX_JOBS: int = 1024
"""The most worker processes :data:`JOBS_ENV` may ask for (the command line's ``--jobs`` takes as many)."""


def jobs(environ: dict[str, str] | None = None) -> int | None:
    """The worker processes ``MEDAEXTRA_JOBS`` asks for: 1 to :data:`MAX_JOBS`, or None when it is unset or
    empty (then :func:`medaextra.workers.default_jobs` uses the cores this process may run on). A number
    above the cores is lowered to them where the workers start (:func:`medaextra.workers.capped_jobs`).

    Raises
    ------
    ValueError
        For anything but a whole number in [1, MAX_JOBS], naming the variable and the value.
    """
    env = os.environ if environ is None else environ
    raw = env.get(JOBS_ENV, "")
    value = raw.strip()
    if not value:
        return None
    if not (re.fullmatch(r"[0-9]+", value) and 1 <= int(value) <= MAX_JOBS):
        raise ValueError(f"{JOBS_ENV}={raw!r} is invalid: use a whole number of worker processes from 1 to "
                         f"{MAX_JOBS} (unset or empty: as many as the cores)")
    return int(value)


DASK_ENV = "MEDAEXTRA_DASK"
"""Environment variable: the Dask scheduler that experiments send their seeds to (unset or empty: none)."""


DASK_SCHEMES: tuple[str, ...] = ("tcp", "tls", "ws", "wss", "ucx")
"""The address schemes :data:`DASK_ENV` accepts (no scheme means ``tcp``, as for Dask itself)."""


_ADDRESS = re.compile(r"(?:(?P<scheme>[a-z]+)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(?P<port>[0-9]{1,5})/?")


def dask_scheduler(environ: dict[str, str] | None = None) -> str | None:
    """Where ``MEDAEXTRA_DASK`` sends the seeds of :func:`medaextra.experiments.selforg.run_seeds` and
    :func:`medaextra.experiments.replicates.walk_seeds` when a call names no scheduler: None (unset or
    empty: worker processes of this machine), ``"local"`` (a Dask cluster started for the call) or a
    scheduler's address ``[scheme://]host:port`` (scheme one of :data:`DASK_SCHEMES`), as given.

    Only the form is checked here; whether a scheduler answers there is checked when the seeds are sent
    (:func:`medaextra.experiments.cluster.connect_scheduler`).

    Raises
    ------
    ValueError
        For another value, naming the variable and the value.
    """
    env = os.environ if environ is None else environ
    raw = env.get(DASK_ENV, "")
    value = raw.strip()
    if not value:
        return None
    if value.lower() == "local":
        return "local"
    match = _ADDRESS.fullmatch(value)
    if not (match and (match["scheme"] or "tcp") in DASK_SCHEMES and 1 <= int(match["port"]) <= 65535):
        raise ValueError(f"{DASK_ENV}={raw!r} is invalid: use 'local' or a Dask scheduler address such as "
                         f"tcp://host:8786 (schemes {', '.join(DASK_SCHEMES)}; unset or empty: worker processes)")
    return value
