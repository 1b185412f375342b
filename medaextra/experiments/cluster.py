"""Where an experiment's seeds run: from the cache, on worker processes, or on a Dask cluster.

:func:`cached_seeds` is the per-seed loop of :func:`medaextra.experiments.selforg.run_seeds` and
:func:`medaextra.experiments.replicates.walk_seeds` (:func:`cached_groups` that of several cells at once,
:func:`medaextra.experiments.selforg.run_cells`): each seed's record from a
:class:`medaextra.cache.ResultCache` when it holds one, the others computed by :func:`compute` and
stored. :func:`compute` maps a function over the seeds on this machine's worker processes
(:func:`medaextra.workers.run_parallel`, ``jobs`` of them) or, with a scheduler (``scheduler=`` or else
``MEDAEXTRA_DASK``, :func:`medaextra.settings.dask_scheduler`), on a Dask cluster: ``"local"`` starts
one for the call with ``jobs`` workers, an address connects to a running one. The seeds are
independent, seeded and synchronous, so the results are the same on either, whatever the number of
workers.

:func:`connect_scheduler` reaches a running scheduler bounded in time whatever answers at the address,
with a clear :class:`ValueError` naming the option and the address for anything that is not a scheduler.
"""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from medaextra.cache import CacheWarning, ResultCache, canonical
from medaextra.settings import DASK_ENV, dask_scheduler
from medaextra.validation import check_finite, invalid
from medaextra.workers import capped_jobs, run_parallel


def cached_seeds(seeds: list[int], compute_seeds: Callable[[list[int]], list], cache: ResultCache | None,
                 namespace: str, key: dict, validate: Callable | None = None) -> list:
    """Each seed's record, in the order of ``seeds``: the cache's (under ``{**key, "seed": seed}``) when
    it holds one that ``validate(seed)`` accepts, else computed.

    ``compute_seeds(todo)`` returns one ``(fingerprint, record)`` per seed of ``todo``: the fingerprint
    of the code that computed it, as the process that ran it has that code (the one ``cache`` is keyed
    by, or None), and a JSON record. A record computed on other code than this process's (the package
    changed during the run, or a remote worker has another checkout) is returned but not stored, with a
    :class:`~medaextra.cache.CacheWarning`. A cache that cannot be written is an error before any seed
    is computed.
    """
    return cached_groups([(key, seeds)], lambda todo: compute_seeds([s for _, s in todo]), cache, namespace,
                         validate)[0]


def cached_groups(groups: list[tuple[dict, list[int]]], compute_items: Callable[[list[tuple[int, int]]], list],
                  cache: ResultCache | None, namespace: str, validate: Callable | None = None,
                  cost: Callable[[int], float] | None = None) -> list[list]:
    """:func:`cached_seeds` of several keys at once: ``groups`` is a list of ``(key, seeds)``; every record
    the cache does not hold is computed in one call ``compute_items(todo)``, ``todo`` a list of
    ``(group index, seed)`` (so that a pool of workers stays busy from the first group to the last instead
    of waiting for each group's slowest seed). ``cost(group index)`` (e.g. the walk's length) orders
    ``todo`` longest first, so that no long task starts last while the other workers idle; the records do
    not depend on the order. Returns each group's records in the order of its seeds."""
    names = [canonical(key) for key, _ in groups]  # two groups of one key share their seeds' records
    found = {(names[g], s): cache.get(namespace, {**key, "seed": s}, validate=validate(s) if validate else None)
             for g, (key, seeds) in enumerate(groups) for s in seeds} if cache else {}
    first = {}  # each missing (key, seed) once, with the first group that asks for it
    for g, (_, seeds) in enumerate(groups):
        for s in seeds:
            if found.get((names[g], s)) is None:
                first.setdefault((names[g], s), (g, s))
    names_todo = sorted(first, key=lambda name: -cost(first[name][0])) if cost else list(first)  # a stable sort
    todo = [first[name] for name in names_todo]
    if cache and todo:
        cache.check_writable()  # before the work: a cache that cannot keep the results is an error now
    fresh = dict(zip(names_todo, compute_items(todo))) if todo else {}
    for (name, s), (fingerprint, record) in fresh.items():
        if cache and fingerprint == cache.fingerprint:
            cache.put(namespace, {**groups[first[(name, s)][0]][0], "seed": s}, record)
        elif cache:
            warnings.warn(f"seed {s} ran on other code than this process (the package changed during the run, or "
                          "a Dask worker runs another version): its result is not cached", CacheWarning, stacklevel=3)
    return [[found[(names[g], s)] if found.get((names[g], s)) is not None else fresh[(names[g], s)][1] for s in seeds]
            for g, (_, seeds) in enumerate(groups)]


def compute(fn: Callable, seeds: list[int], jobs: int | None = None, scheduler: str | None = None,
            timeout_s: float = 10.0, owner: str = "run_seeds") -> list:
    """``[fn(seed) for seed in seeds]`` on worker processes or a Dask cluster, in the order of ``seeds``.

    Parameters
    ----------
    fn : callable
        Importable (a module-level function, or a :func:`functools.partial` of one): it runs in other
        processes.
    seeds : list of int
    jobs : int or None
        Worker processes (:func:`medaextra.workers.run_parallel`, capped at the cores; None:
        :func:`medaextra.workers.default_jobs`), or the workers of a ``"local"`` Dask cluster; not used
        with a scheduler's address.
    scheduler : None, ``"local"`` or a Dask scheduler address
        None: ``MEDAEXTRA_DASK`` if it is set (:func:`medaextra.settings.dask_scheduler`), else the
        worker processes.
    timeout_s : float
        How long to try to reach a scheduler at an address, s.
    owner : str
        The function named in errors (``run_seeds.jobs``, ``walk_seeds.scheduler``, ...).

    Raises
    ------
    ValueError
        A bad ``jobs`` or ``MEDAEXTRA_DASK``, Dask not installed, or no scheduler at the address (naming
        ``MEDAEXTRA_DASK`` when the address came from there).
    """
    if jobs is not None and (not isinstance(jobs, numbers.Integral) or isinstance(jobs, bool) or jobs < 1):
        raise invalid(owner, "jobs", jobs, "None (MEDAEXTRA_JOBS, else the cores) or a whole number >= 1")
    from_env = scheduler is None
    if from_env:
        scheduler = dask_scheduler()
    if scheduler is None:
        return run_parallel(fn, seeds, jobs)
    with _client(scheduler, jobs, timeout_s, owner, from_env) as client:
        return client.gather(client.map(fn, list(seeds), pure=False))


@contextmanager
def _client(scheduler: str, jobs: int | None, timeout_s: float, owner: str, from_env: bool) -> Iterator:
    """A Dask client of ``scheduler``: a cluster started for the block (``"local"``) or a running one."""
    def named(exc: ValueError) -> ValueError:  # the caller passed no scheduler: say where it came from
        if not from_env:
            return exc
        return ValueError(f"{exc} (the scheduler that {DASK_ENV} names; unset it to use worker processes)")

    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise named(invalid(owner, "scheduler", scheduler, "None: Dask is not installed (pip install "
                            "'medaextra[cluster]')")) from None
    if scheduler == "local":
        with LocalCluster(n_workers=capped_jobs(jobs)[0], threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster, set_as_default=False) as client:
            yield client
        return
    try:
        client = connect_scheduler(scheduler, timeout_s, owner=owner)
    except ValueError as exc:
        raise named(exc) from None
    with client:
        yield client


def connect_scheduler(address: str, timeout_s: float, owner: str = "run_seeds"):
    """A :class:`distributed.Client` of the Dask scheduler at ``address``, within about ``timeout_s`` s.

    The peer is asked who it is first (Dask's ``identity`` call, under :func:`asyncio.wait_for` in a
    helper thread that is also given a hard deadline), and a client is made only for a scheduler: a
    peer that is not one (an HTTP server, a listener that never answers) can hold Dask's own handshake
    far past its timeout, or send a frame header that makes it try to allocate exabytes.

    Raises
    ------
    ValueError
        ``<owner>.scheduler`` (or ``<owner>.timeout_s``) named with the reason.
    """
    import asyncio
    import threading

    from distributed import Client

    check_finite(owner, "timeout_s", timeout_s)
    if not 0 < timeout_s <= 600:
        raise invalid(owner, "timeout_s", timeout_s, "in (0, 600] s")
    if not isinstance(address, str) or not address.strip():
        raise invalid(owner, "scheduler", address, "None, 'local' or a Dask scheduler address")

    async def identity():
        from distributed.core import rpc

        async with rpc(address, timeout=timeout_s) as peer:
            return await peer.identity()

    box: dict = {}

    def ask():
        try:
            box["identity"] = asyncio.run(asyncio.wait_for(identity(), timeout_s))
        except BaseException as exc:  # noqa: BLE001 - whatever a bad peer causes means "not a scheduler"
            box["error"] = exc

    helper = threading.Thread(target=ask, name="dask-identity", daemon=True)
    helper.start()
    helper.join(timeout_s + 5.0)

    def fail(why: str):
        return invalid(owner, "scheduler", address, f"the address of a running Dask scheduler ({why})")

    exc = box.get("error")
    if helper.is_alive() or isinstance(exc, (asyncio.TimeoutError, TimeoutError)):
        raise fail(f"no answer within {timeout_s:g} s")
    if exc is not None:
        raise fail(f"{type(exc).__name__}: {str(exc)[:160] or 'no detail'}")
    ident = box.get("identity")
    if not isinstance(ident, dict) or ident.get("type") != "Scheduler":
        kind = ident.get("type") if isinstance(ident, dict) else type(ident).__name__
        raise fail(f"the peer there is {kind!r}, not a scheduler")
    try:
        return Client(address, timeout=f"{timeout_s}s", set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - it answered as a scheduler a moment ago
        raise fail(f"{type(exc).__name__}: {str(exc)[:160] or 'no detail'}") from None
