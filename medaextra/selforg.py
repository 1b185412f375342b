"""Does a gait organize itself? Many seeds, run in parallel, judged by :mod:`medaextra.gait`.

:func:`run_seeds` walks the robot from random initial CPG phases once per seed (closed loop, see
:func:`medaextra.experiments.walk`), analyses each run's lift-off phases and aggregates across seeds
(:func:`medaextra.gait.emergence`). Seeds are independent, so the results are the same whatever the
number of workers. Workers are joblib processes (``jobs``), or a Dask cluster through joblib's Dask
backend (``scheduler="local"`` starts a local cluster; an address such as ``"tcp://host:8786"``
connects to a running one). Results per seed can be cached on disk with ``joblib.Memory``
(``cache_dir``; the book uses ``.cache/selforg`` or ``$MEDAEXTRA_CACHE_DIR``).
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from medaextra import gait
from medaextra.validation import invalid


@dataclass(frozen=True, kw_only=True)
class SelforgParams:
    """One cell of the self-organization study.

    Attributes
    ----------
    preset : str
        Controller preset (:func:`medaextra.controller.preset`): ``selforg`` (default) or ``corrected``.
    alpha : float or None
        Feedback strength; None = the dual-rate learner; 0 = the uncoupled control.
    mi : float or None
        CPG MI (None: the preset's).
    seconds : float
        Simulated time per seed.
    events : ``"commanded"`` or ``"contact"``
        Lift-offs from the commanded stance (:func:`commanded_stance`: the CPG state's phase passing
        the leg's duty factor) or from measured foot contact.
    compliant : bool
        Spring + damper joints (``Actuation(mode="spring")``) instead of the stiff position servo.
    damper_reference : ``"feedforward"`` or ``"zero"``
        What the compliant joints' damper tracks (:class:`medaextra.sim.Actuation`).
    overrides : tuple of (field, value)
        Further :class:`medaextra.controller.ControllerParams` changes (ablations).
    perturbation : tuple of (kind, leg, at_s)
        Knocks and disabled legs (:class:`medaextra.experiments.Perturbation`); each seed then also
        reports ``recovery`` (:func:`medaextra.gait.recovery`, a disabled leg left out) and its speed
        after the first perturbation. The reference leg LH cannot be disabled.
    """

    preset: str = "selforg"
    alpha: float | None = 0.03  # controller.SELFORG_ALPHA
    mi: float | None = None
    seconds: float = 40.0
    events: str = "commanded"
    compliant: bool = True
    damper_reference: str = "feedforward"
    overrides: tuple = ()
    perturbation: tuple = ()

    def __post_init__(self) -> None:
        for item in self.perturbation:
            pert = self._perturbation(item)
            if pert.at_s >= self.seconds:
                raise invalid("SelforgParams", "perturbation", item, f"a time before the end ({self.seconds} s)")
            if pert.kind == "disable" and pert.leg == "LH":
                raise invalid("SelforgParams", "perturbation", item, "a leg other than LH (the reference leg)")
        if self.events not in ("commanded", "contact"):
            raise invalid("SelforgParams", "events", self.events, "'commanded' or 'contact'")
        if self.seconds <= 5.0:
            raise invalid("SelforgParams", "seconds", self.seconds, "> 5 s (feedback starts at 3 s)")

    @staticmethod
    def _perturbation(item):
        from medaextra.experiments import Perturbation

        if not isinstance(item, (tuple, list)) or len(item) != 3:
            raise invalid("SelforgParams", "perturbation", item, "(kind, leg, at_s) triples")
        return Perturbation(kind=item[0], leg=item[1], at_s=float(item[2]))

    def perturbations(self) -> tuple:
        return tuple(self._perturbation(item) for item in self.perturbation)

    def controller_params(self):
        from medaextra.controller import preset

        p = preset(self.preset, alpha=self.alpha)
        if self.alpha is None:
            p = replace(p, alpha=None)
        if self.mi is not None:
            p = replace(p, mi=self.mi)
        return replace(p, **dict(self.overrides)) if self.overrides else p

    def sim_params(self):
        from medaextra.sim import Actuation, SimParams

        return SimParams(actuation=Actuation(mode="spring" if self.compliant else "position",
                                             damper_reference=self.damper_reference))


def run_seed(params: SelforgParams, seed: int) -> dict:
    """Walk once from the seed's random initial phases; return the per-seed summary (JSON-ready)."""
    from medaextra.experiments import walk

    from medaextra.controller import Controller

    cp = params.controller_params()
    ctl = Controller(cp)
    perts = params.perturbations()
    rec = walk(cp, seconds=params.seconds, seed=seed, sim=params.sim_params(), network=ctl.network,
               perturbations=perts)
    commanded = commanded_stance(rec.cpg, ctl)
    seq = commanded if params.events == "commanded" else rec.contact
    a = gait.analyse(seq, rec.t, onset_s=cp.learning_start_s)
    other = gait.analyse(rec.contact if params.events == "commanded" else commanded, rec.t,
                         onset_s=cp.learning_start_s)
    m = rec.metrics()
    extra = {}
    if perts:
        from medaextra.records import BODY_LENGTH_M

        first = min(p.at_s for p in perts)
        ignore = tuple(p.index for p in perts if p.kind == "disable")
        extra["recovery"] = gait.recovery(a, first, ignore=ignore)
        after = rec.t >= first
        before = (rec.t >= cp.learning_start_s) & ~after
        extra["speed_before_bl_s"] = _speed(rec, before) / BODY_LENGTH_M
        extra["speed_after_bl_s"] = _speed(rec, after) / BODY_LENGTH_M
    return {
        "seed": int(seed), "locked": a.locked, "gait_class": a.gait_class, "template": a.template,
        "class_distance": float(a.class_distance), "convergence_cycles": a.convergence_cycle,
        "convergence_s": a.convergence_s, "speed_bl_s": m["speed_bl_s"], "fell": m["fell"],
        "heading_change_deg": m["heading_change_deg"], "mean_phases": [float(v) for v in a.mean_phases],
        "max_window_std_rad": float(a.window_std[-1].max()) if len(a.window_std) else float("inf"),
        "period_cv": float(a.window_cv[-1]) if len(a.window_cv) else float("inf"),
        "duty": [float(v) for v in a.duty], "direction": a.direction,
        "phases": a.phases.tolist(), "cycle_starts": a.starts.tolist(),
        "locked_other_events": other.locked, "alpha_final": m["alpha_final"],
        "cost_of_transport": m["cost_of_transport"], "distance_m": m["distance_m"], **extra,
    }


def _speed(rec, mask: np.ndarray) -> float:
    """Path speed (net displacement / time) over the ticks in ``mask``, m/s."""
    idx = np.flatnonzero(mask)
    if len(idx) < 2:
        return float("nan")
    d = rec.base_pos[idx[-1], :2] - rec.base_pos[idx[0], :2]
    return float(np.linalg.norm(d) / (rec.t[idx[-1]] - rec.t[idx[0]]))


def commanded_stance(cpg: np.ndarray, ctl) -> np.ndarray:
    """Commanded stance per tick and leg: the network's phase of the CPG state below the leg's duty
    factor (phase 0 is touch-down in the corrected trajectories). Shape (m, 6), bool."""
    return ctl.network.phase(cpg) < ctl.duty


def _cached(cache_dir):
    if cache_dir is None:
        return run_seed
    from joblib import Memory

    return Memory(str(cache_dir), verbose=0).cache(run_seed)


def default_cache_dir() -> Path:
    """``$MEDAEXTRA_CACHE_DIR`` or ``.cache/selforg`` in the repository."""
    from medaextra.notebook import repository_root

    env = os.environ.get("MEDAEXTRA_CACHE_DIR")
    return Path(env) if env else repository_root() / ".cache" / "selforg"


@dataclass(frozen=True)
class SelforgResult:
    """Per-seed summaries (sorted by seed) and the aggregate of :func:`medaextra.gait.emergence`."""

    params: SelforgParams
    seeds: list[dict]
    aggregate: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        keep = ("seed", "locked", "gait_class", "convergence_cycles", "convergence_s", "speed_bl_s", "fell",
                "recovery", "speed_after_bl_s")  # the last two with a perturbation only
        return {"params": {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self.params).items()},
                "seeds": [{k: s[k] for k in keep if k in s} for s in self.seeds], **self.aggregate}


def aggregate(seeds: list[dict]) -> dict:
    """fraction_locked, majority_class (among locked seeds with a classified pattern; "unclassified" is
    not a class), majority_fraction (of all seeds),
    cluster_fraction (largest group of seeds whose mean phase vectors agree within 0.1 cycle, mirrors
    included, locked or not), median convergence of the locked seeds, mean speed."""
    n = len(seeds)
    locked = [s for s in seeds if s["locked"]]
    classes = [s["gait_class"] for s in locked if s["gait_class"] != "unclassified"]  # not a shared pattern
    majority = max(sorted(set(classes)), key=classes.count) if classes else None
    conv = [s["convergence_cycles"] for s in locked]
    cluster = gait.largest_cluster([np.asarray(s["mean_phases"], float) for s in seeds if "mean_phases" in s])
    return {"fraction_locked": len(locked) / n if n else 0.0, "majority_class": majority,
            "cluster_fraction": len(cluster) / n if n else 0.0,
            "cluster_seeds": [seeds[i]["seed"] for i in cluster] if cluster else [],
            "majority_fraction": classes.count(majority) / n if n and majority else 0.0,
            "median_convergence_cycles": float(np.median(conv)) if conv else None,
            "mean_speed_bl_s": float(np.mean([s["speed_bl_s"] for s in seeds])) if n else None,
            "falls": int(sum(bool(s["fell"]) for s in seeds))}


def run_seeds(params: SelforgParams, seeds, jobs: int = 1, scheduler: str | None = None,
              cache_dir: Path | str | None = None) -> SelforgResult:
    """Run every seed (in parallel) and aggregate.

    Parameters
    ----------
    jobs : int
        joblib workers (processes); ignored with a Dask ``scheduler``.
    scheduler : None, ``"local"`` or a Dask scheduler address
        Run through joblib's Dask backend instead.
    cache_dir : path, optional
        Cache per-seed results there (joblib.Memory).
    """
    from joblib import Parallel, delayed, parallel_config

    seeds = sorted(int(s) for s in seeds)
    if not seeds:
        raise invalid("run_seeds", "seeds", seeds, "at least one seed")
    fn = _cached(cache_dir)
    if scheduler is None:
        out = Parallel(n_jobs=jobs)(delayed(fn)(params, s) for s in seeds) if jobs != 1 else [fn(params, s)
                                                                                           for s in seeds]
    else:
        from distributed import Client, LocalCluster

        if scheduler == "local":
            with LocalCluster(n_workers=max(1, jobs), threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster, Client(cluster):
                with parallel_config(backend="dask"):
                    out = Parallel()(delayed(fn)(params, s) for s in seeds)
        else:
            with Client(scheduler), parallel_config(backend="dask"):
                out = Parallel()(delayed(fn)(params, s) for s in seeds)
    out = sorted(out, key=lambda s: s["seed"])
    return SelforgResult(params=params, seeds=out, aggregate=aggregate(out))
