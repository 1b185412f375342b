"""One controller on many seeds: what each walk shows, one row per seed (chapters 07 and 08).

Chapters 07 and 08 reproduce single thesis runs as figures; what their prose concludes from them is
checked here over seeds, because one chaotic walk is not the same walk on another CPU. Each seed's row
(:func:`seed_row`) is cached under the controller, the length, the seed and the code it runs (this module
and all it imports, :func:`medaextra.cache.closure_fingerprint`; :class:`medaextra.cache.ResultCache`),
and the seeds run on worker processes or a Dask cluster, as in :func:`medaextra.experiments.selforg.run_seeds`
(:func:`medaextra.experiments.cluster.compute`).
"""

from __future__ import annotations

from dataclasses import asdict
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd

from medaextra.analysis.gait import cpg_cycles, phase_coherence
from medaextra.cache import ResultCache, StaleCodeError, closure_fingerprint, json_ready
from medaextra.control.controller import ControllerParams
from medaextra.control.cpg import period
from medaextra.experiments.cluster import cached_groups, compute
from medaextra.experiments.walk import walk, walk_label
from medaextra.legs import LEGS
from medaextra.sim.trace import Trace, touchdowns
from medaextra.validation import check_instance, check_seeds, invalid

CACHE_NAMESPACE = "replicates.seed_row"
MAX_SEEDS: int = 200
LATE_S: float = 10.0
"""The late window of a walk (its last seconds) for the error and the α that a run ends with."""
SEGMENTS: dict[str, tuple[int, int]] = {"fore": (0, 3), "mid": (1, 4), "hind": (2, 5)}
"""Each leg pair's indices in LEGS order (right, left)."""


def _nanmean(values) -> float:
    """Mean of the finite values (NaN, without a warning, for none)."""
    a = np.asarray(values, float)
    a = a[np.isfinite(a)]
    return float(a.mean()) if a.size else float("nan")


def seed_row(trace: Trace, params: ControllerParams) -> dict:
    """What one walk shows, as flat numbers (after the feedback onset ``params.learning_start_s``).

    Keys: the trace's :meth:`~medaextra.sim.trace.Trace.metrics` (``distance_m``, ``speed_bl_s``,
    ``heading_change_deg``, ``fell``, ...), ``heading_rate_deg_s`` (|heading change| per second after
    the onset, NaN when the walk fell), ``touchdowns_per_cycle`` (measured contact's touch-downs per leg and CPG cycle),
    ``contact_fraction``, ``agreement`` (share of ticks where measured contact equals the commanded
    stance, FP > 0.5), ``coherence_min`` / ``coherence_max`` (of each leg's CPG phase against RF's over
    the last third, :func:`medaextra.analysis.gait.phase_coherence`), ``period_s`` and ``jitter_s``
    (mean CPG period and cycle-to-cycle standard deviation after 5 s, mean over legs), ``period_<seg>_s``
    per leg pair, ``alpha_<LEG>`` (mean α over the last :data:`LATE_S` s, after the onset), ``alpha_<seg>``
    (its pair mean), ``error_late`` (mean prediction error over the same window) and
    ``fore_fti_min_deg`` (the lowest RF FTi target after 1 s).
    """
    onset = params.learning_start_s
    after = trace.t > onset
    seconds = float(trace.t[-1])
    cycle_s = period(params.mi) * trace.dt
    n_cycles = max(seconds - onset, trace.dt) / cycle_s
    contact = trace["contact"]
    row = {k: v for k, v in trace.metrics().items() if k != "cost_of_transport"}
    rate = trace.heading_rate_deg_s(onset)
    row["heading_rate_deg_s"] = np.nan if rate is None else rate
    row["touchdowns_per_cycle"] = float(touchdowns(contact[after]).mean() / n_cycles)
    row["contact_fraction"] = float(contact[after].mean())
    row["agreement"] = float((contact[after] == (trace["fp"][after] > 0.5)).mean())
    coherence = phase_coherence(trace["cpg"], trace.t, 2 * seconds / 3, seconds + trace.dt)[0][1:]
    row["coherence_min"], row["coherence_max"] = float(coherence.min()), float(coherence.max())
    cycles = cpg_cycles(trace["cpg"], trace.t, trace.dt, after_s=5.0)
    row["period_s"], row["jitter_s"] = _nanmean(cycles[:, 0]), _nanmean(cycles[:, 1])
    late = trace.t > max(seconds - LATE_S, onset)  # the last LATE_S s, and never before the feedback onset
    alpha = trace["alpha"][late].mean(axis=0)
    for seg, (i, j) in SEGMENTS.items():
        row[f"period_{seg}_s"] = _nanmean(cycles[[i, j], 0])
        row[f"alpha_{seg}"] = float(alpha[[i, j]].mean())
    row.update({f"alpha_{leg}": float(a) for leg, a in zip(LEGS, alpha)})
    row["error_late"] = float(trace["error"][late].mean())
    row["fore_fti_min_deg"] = float(np.degrees(trace["network_targets"][trace.t > 1.0, 0, 2].min()))
    return {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in row.items()}


def _one(seconds: float, item: tuple) -> tuple[str | None, dict]:
    """:func:`seed_row` of one walk (``item``: the controller and the seed), as JSON data, with the code
    fingerprint of the process that ran it."""
    params, seed = item
    try:
        fingerprint = closure_fingerprint([__name__])  # the code seed_row runs, as this process has it
    except StaleCodeError:
        fingerprint = None
    return fingerprint, json_ready(seed_row(walk(params, seconds=seconds, seed=seed), params))


def walk_seeds(params: ControllerParams, seeds, seconds: float, jobs: int | None = None,
               scheduler: str | None = None, cache_dir: Path | str | None = None,
               timeout_s: float = 10.0) -> pd.DataFrame:
    """Walk ``params`` once per seed; one :func:`seed_row` per seed (index ``seed``, ascending).

    Parameters
    ----------
    params : ControllerParams
    seeds : iterable of int
        Non-negative, 1 to :data:`MAX_SEEDS` of them; duplicates run once.
    seconds : float
        Each walk's length, s (see :func:`medaextra.experiments.walk.walk`).
    jobs, scheduler, timeout_s
        Where the seeds run, as for :func:`medaextra.experiments.selforg.run_seeds`
        (:func:`medaextra.experiments.cluster.compute`).
    cache_dir : path, optional
        Keep and reuse per-seed rows there.
    """
    check_instance("walk_seeds", "params", params, ControllerParams)
    return _walk_seeds([params], seeds, seconds, jobs, scheduler, cache_dir, timeout_s, "walk_seeds")[0]


def walk_seeds_many(params: dict, seeds, seconds: float, jobs: int | None = None, scheduler: str | None = None,
                    cache_dir: Path | str | None = None, timeout_s: float = 10.0, walked: dict | None = None,
                    walked_seed: int | None = None) -> dict:
    """:func:`walk_seeds` of each controller of ``params`` (key -> ControllerParams) on the same seeds, in
    one go: every walk not in the cache is one task of one pool, so the workers stay busy from the first
    controller to the last. Returns key -> the frame :func:`walk_seeds` returns.

    ``walked`` (key -> Trace) holds walks the caller already has, each ``walk(params[key], seconds,
    walked_seed)`` with the default simulator (the figures' runs of
    :func:`medaextra.experiments.walk.walks`, labelled by their keys): their rows of seed ``walked_seed``
    are computed from these traces instead of walking again. Such rows are not written to the cache (this
    function cannot tell that a trace is that walk); a trace whose label or length does not fit, or a
    ``walked_seed`` that is not one of ``seeds``, is an error."""
    for key, p in params.items():
        check_instance("walk_seeds_many", f"params[{key!r}]", p, ControllerParams)
    given = _given_rows(params, seeds, seconds, walked or {}, walked_seed)
    frames = _walk_seeds(list(params.values()), seeds, seconds, jobs, scheduler, cache_dir, timeout_s,
                         "walk_seeds_many", [given.get(key, {}) for key in params])
    return dict(zip(params, frames))


def _given_rows(params: dict, seeds, seconds: float, walked: dict, seed: int | None) -> dict:
    """key -> {seed: row} of the traces ``walked`` (see :func:`walk_seeds_many`)."""
    if not walked:
        return {}
    if seed is None or seed not in check_seeds("walk_seeds_many", seeds, MAX_SEEDS):
        raise invalid("walk_seeds_many", "walked_seed", seed, "one of the seeds")
    rows = {}
    for key, trace in walked.items():
        check_instance("walk_seeds_many", f"walked[{key!r}]", trace, Trace)
        label = walk_label(key)
        if key not in params or trace.label != label:
            raise invalid("walk_seeds_many", f"walked[{key!r}]", trace.label,
                          f"a walk labelled {label!r} of a key of params")
        if trace.failure is None and abs(float(trace.t[-1]) - seconds) > trace.dt:
            raise invalid("walk_seeds_many", f"walked[{key!r}]", float(trace.t[-1]), f"a walk of {seconds:g} s")
        rows[key] = {seed: json_ready(seed_row(trace, params[key]))}
    return rows


def _walk_seeds(params: list, seeds, seconds: float, jobs, scheduler, cache_dir, timeout_s, owner: str,
                given: list | None = None) -> list:
    seeds = check_seeds(owner, seeds, MAX_SEEDS)
    given = given or [{} for _ in params]  # per controller: seed -> row the caller's trace gave
    cache = ResultCache(cache_dir, fingerprint=closure_fingerprint([__name__])) if cache_dir is not None else None
    fn = partial(_one, float(seconds))
    groups = [({"params": json_ready(asdict(p)), "seconds": float(seconds)}, [s for s in seeds if s not in g])
              for p, g in zip(params, given)]
    out = cached_groups(groups, lambda todo: compute(fn, [(params[g], s) for g, s in todo], jobs, scheduler,
                                                     timeout_s, owner=owner), cache, CACHE_NAMESPACE)
    return [_frame(seeds, [g[s] if s in g else next(it) for s in seeds])
            for g, it in zip(given, map(iter, out))]


def _frame(seeds: list, rows: list) -> pd.DataFrame:
    frame = pd.DataFrame.from_dict(dict(zip(seeds, rows)), orient="index").rename_axis("seed")
    return frame.apply(lambda col: col.astype(bool) if col.name == "fell" else pd.to_numeric(col, errors="coerce"))
