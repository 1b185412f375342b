"""Worker processes that live and die with the process that started them.

:func:`run_parallel` maps a function over items in a pool of ``spawn``-started processes:

* each worker asks the kernel to kill it when its parent dies (Linux ``PR_SET_PDEATHSIG``), so a
  ``kill -9`` of the command leaves no orphan computing for minutes;
* workers ignore Ctrl-C; the parent turns Ctrl-C (and, through :func:`terminate_on_sigterm`,
  SIGTERM) into :class:`KeyboardInterrupt`, terminates the pool at once and re-raises;
* ``jobs`` is capped at the cores this process may use (:func:`available_cores`);
* the pool is kept for the next call with the same ``jobs`` (a notebook runs dozens of cells of a few
  seeds each: starting workers, importing the package and preparing a controller in them cost about a
  second a call). A failing or interrupted call ends it; :func:`shutdown` ends it on demand, and it ends
  with the process.

Results come back in the order of the items, whatever the number of workers.
"""

from __future__ import annotations

import atexit
import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager

_PR_SET_PDEATHSIG = 1


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # not Linux
        return max(1, os.cpu_count() or 1)


def capped_jobs(jobs: int) -> tuple[int, str | None]:
    """``jobs`` limited to :func:`available_cores`; the second value is a note when it was lowered."""
    cores = available_cores()
    if jobs > cores:
        return cores, f"--jobs {jobs} lowered to {cores}: this machine gives the process {cores} core(s)"
    return jobs, None


def _worker_init(parent_pid: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and terminates the pool
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL("libc.so.6", use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except OSError:  # pragma: no cover - no libc: fall back to the check below only
            pass
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)


def run_parallel(fn: Callable, items: Iterable, jobs: int) -> list:
    """``[fn(item) for item in items]`` on up to ``jobs`` worker processes (in item order).

    ``fn`` must be importable (a module-level function). With ``jobs <= 1`` it runs in this process.
    """
    items = list(items)
    jobs, _ = capped_jobs(max(1, int(jobs)))
    if jobs == 1 or len(items) <= 1:
        return [fn(item) for item in items]
    pool = _pool(jobs)
    try:
        return list(pool.imap(fn, items, chunksize=1))
    except BaseException:
        shutdown()  # Ctrl-C, SIGTERM or a failing task: stop every worker now
        raise


_POOL: dict = {}  # "pool", "jobs", "pid": the kept pool, its size and the process that started it


def _pool(jobs: int):
    """The kept pool of ``jobs`` workers, started when there is none of that size in this process."""
    if _POOL.get("jobs") == jobs and _POOL.get("pid") == os.getpid():
        return _POOL["pool"]
    shutdown()
    ctx = multiprocessing.get_context("spawn")
    _POOL.update(pool=ctx.Pool(jobs, initializer=_worker_init, initargs=(os.getpid(),)), jobs=jobs, pid=os.getpid())
    return _POOL["pool"]


def shutdown() -> None:
    """Stop the kept worker processes of :func:`run_parallel`, if any (the next call starts new ones)."""
    pool, pid = _POOL.pop("pool", None), _POOL.pop("pid", None)
    _POOL.clear()
    if pool is not None and pid == os.getpid():
        pool.terminate()
        pool.join()


atexit.register(shutdown)


class Terminated(KeyboardInterrupt):
    """SIGTERM received (handled like Ctrl-C: stop, clean up, exit)."""


@contextmanager
def terminate_on_sigterm() -> Iterator[None]:
    """Within the block, SIGTERM raises :class:`Terminated` in the main thread (then restored)."""
    def handler(signum, frame):
        raise Terminated(f"signal {signum}")

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
