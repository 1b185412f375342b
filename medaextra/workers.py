"""Worker processes that live and die with the process that started them.

:func:`run_parallel` maps a function over items in a pool of ``spawn``-started processes:

* each worker asks the kernel to kill it when its parent dies (Linux ``PR_SET_PDEATHSIG``), so a
  ``kill -9`` of the command leaves no orphan computing for minutes;
* workers ignore Ctrl-C; the parent turns Ctrl-C (and, through :func:`terminate_on_sigterm`,
  SIGTERM) into :class:`KeyboardInterrupt`, terminates the pool at once and re-raises;
* ``jobs`` defaults to :func:`default_jobs` (``MEDAEXTRA_JOBS``, else the cores) and is capped at the
  cores this process may use (:func:`available_cores`);
* the pool is kept for the next call with the same ``jobs`` (a notebook runs dozens of cells of a few
  seeds each: starting workers, importing the package and preparing a controller in them cost about a
  second a call). A failing or interrupted call ends it; :func:`shutdown` ends it on demand, and it ends
  with the process.

Results come back in the order of the items, whatever the number of workers.

A script that calls :func:`run_parallel` (or anything built on it, such as
:func:`medaextra.experiments.selforg.run_seeds`, whose default uses every core) at module level, without an
``if __name__ == "__main__":`` guard, would start workers that import the script, start workers, ...
for ever (``spawn`` runs the main module again in every worker). That is refused with a
:class:`RuntimeError` saying so: before any worker starts when the script's source shows the unguarded
call (:func:`unguarded_main_call`), inside a worker that is still importing the main module, and in
the parent as soon as a worker exits unexpectedly (the pool would otherwise wait for ever).
"""

from __future__ import annotations

import ast
import atexit
import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager

from medaextra import settings

_PR_SET_PDEATHSIG = 1


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # not Linux
        return max(1, os.cpu_count() or 1)


def default_jobs() -> int:
    """Worker processes for a call that asks for none (``jobs=None``): ``MEDAEXTRA_JOBS``
    (:func:`medaextra.settings.jobs`), else the cores this process may use (:func:`available_cores`).

    Raises
    ------
    ValueError
        ``MEDAEXTRA_JOBS`` is set to something other than a whole number from 1 to 1024.
    """
    asked = settings.jobs()
    return available_cores() if asked is None else asked


def capped_jobs(jobs: int | None = None) -> tuple[int, str | None]:
    """``jobs`` (None: :func:`default_jobs`) limited to :func:`available_cores`; the second value is a note
    when it was lowered, naming where the number came from (``--jobs`` or ``MEDAEXTRA_JOBS``)."""
    asked = f"--jobs {jobs}" if jobs is not None else f"{settings.JOBS_ENV}={settings.jobs()}"
    jobs = default_jobs() if jobs is None else jobs
    cores = available_cores()
    if jobs > cores:
        return cores, f"{asked} lowered to {cores}: this machine gives the process {cores} core(s)"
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


GUARD_HINT: str = ('put the code that starts the computation under `if __name__ == "__main__":` '
                   "(worker processes are started with 'spawn', which imports the main module again in each "
                   "worker; see the multiprocessing guide, 'Safe importing of main module')")


def unguarded_main_call() -> str | None:
    """Where the main script calls this code at module level outside ``if __name__ == "__main__":``
    (``"script.py:12"``), or None (guarded, not called from the main script's top level, or no source
    to tell). Only main modules that ``spawn`` runs again in each worker are looked at."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    name = getattr(spec, "name", None)
    path = getattr(main, "__file__", None)
    if main is None or not path or (name is not None and (name == "__main__" or name.endswith(".__main__"))):
        return None  # an interactive session, -c, or a package's __main__: spawn does not run it again
    if os.path.splitext(os.path.basename(path))[0] == "ipython":
        return None
    frame, line = sys._getframe(1), None
    while frame is not None:
        if frame.f_globals is vars(main) and frame.f_code.co_name == "<module>":
            line = frame.f_lineno
        frame = frame.f_back
    if line is None:
        return None  # not called while the main module runs its top level
    try:
        with open(path, encoding="utf-8") as fh:
            tree = ast.parse(fh.read(), filename=path)
    except (OSError, SyntaxError, ValueError, UnicodeDecodeError):
        return None
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and _is_main_test(node.test):
            if node.body[0].lineno <= line <= (node.body[-1].end_lineno or node.body[-1].lineno):
                return None
    return f"{path}:{line}"


def _is_main_test(test: ast.AST) -> bool:
    if not (isinstance(test, ast.Compare) and len(test.ops) == 1 and isinstance(test.ops[0], ast.Eq)):
        return False
    sides = [test.left, test.comparators[0]]
    names = [s.id for s in sides if isinstance(s, ast.Name)]
    values = [s.value for s in sides if isinstance(s, ast.Constant)]
    return names == ["__name__"] and values == ["__main__"]


def _check_not_bootstrapping() -> None:
    """Refuse to start workers from a worker that is still importing the main module, or from a main
    script's unguarded top level (both would start workers for ever)."""
    if getattr(multiprocessing.current_process(), "_inheriting", False):
        raise RuntimeError("medaextra.workers.run_parallel was called while a worker process was importing the "
                           f"main module: {GUARD_HINT}")
    where = unguarded_main_call()
    if where is not None:
        raise RuntimeError(f"medaextra.workers.run_parallel was called at module level of the main script "
                           f"({where}) without a guard: {GUARD_HINT}")


def run_parallel(fn: Callable, items: Iterable, jobs: int | None = None) -> list:
    """``[fn(item) for item in items]`` on up to ``jobs`` worker processes (in item order).

    ``fn`` must be importable (a module-level function). With ``jobs <= 1`` it runs in this process;
    ``jobs=None`` is :func:`default_jobs`.

    Raises
    ------
    RuntimeError
        Called at module level of a script without ``if __name__ == "__main__":`` (see the module
        docstring), or a worker process exited unexpectedly (killed, out of memory, or failed to start).
    """
    items = list(items)
    jobs, _ = capped_jobs(None if jobs is None else max(1, int(jobs)))
    if jobs == 1 or len(items) <= 1:
        return [fn(item) for item in items]
    _check_not_bootstrapping()
    pool = _pool(jobs)
    try:
        return _collect(pool, pool.imap(fn, items, chunksize=1), len(items))
    except BaseException:
        shutdown()  # Ctrl-C, SIGTERM, a failing task or a dead worker: stop every worker now
        raise


def _collect(pool, results, n: int) -> list:
    """The ``n`` results of ``results`` (an imap iterator), stopping if one of the pool's workers dies:
    its task would never come back, and a worker that dies while starting is replaced for ever."""
    started = {p.pid for p in getattr(pool, "_pool", ())}
    out = []
    while len(out) < n:
        try:
            out.append(results.next(timeout=0.25))
        except multiprocessing.TimeoutError:
            now = {p.pid for p in getattr(pool, "_pool", ())}
            if now - started:
                raise RuntimeError("a worker process exited unexpectedly (killed, out of memory, or it failed to "
                                   "start: if a script calls this at module level, "
                                   f"{GUARD_HINT})") from None
    return out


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
