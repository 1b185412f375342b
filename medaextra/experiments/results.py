"""Typed results of the self-organization study: one :class:`SeedResult` per run, one
:class:`SelforgResult` per cell of seeds.

Each seed's gait is analysed twice (:mod:`medaextra.analysis.gait`): on the *commanded* lift-offs
(:attr:`SeedResult.commanded`) and on the *measured* footfalls (:attr:`SeedResult.measured`); both are a
:class:`GaitView`. Everything is JSON-ready: :meth:`SeedResult.to_json` is the flat record the result
cache keeps and ``medaextra selforg --json`` prints (the measured view's keys prefixed ``contact_``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import ClassVar, Literal

import numpy as np

from medaextra.analysis.clusters import cluster_pattern, largest_cluster
from medaextra.cache import json_ready
from medaextra.experiments.record_schema import check_record

Events = Literal["commanded", "measured"]
PREFIX: dict[str, str] = {"commanded": "", "measured": "contact_"}
"""Key prefix of each view in the flat JSON record."""

CLEAN_TARGET: float = 0.95
"""Share of a leg's cycles with exactly one swing at which its footfalls count as clean."""


@dataclass(frozen=True)
class GaitView:
    """One gait analysis of a run (:meth:`medaextra.analysis.gait.GaitAnalysis.summary`), JSON-ready
    (None where a value is undefined).

    Attributes
    ----------
    locked : bool
    gait_class, template, direction : str
    class_distance : float or None (cycles to the nearest template)
    convergence_cycles : int or None; convergence_s : float or None
    mean_phases : list of 6 float or None (cycles, relative to LH, over the last window)
    max_window_std_rad, period_cv : float or None (of the last window)
    duty, steps_per_cycle : list of 6
    cycles : int
    phases : list of (6,) lists (every reference cycle's event phases)
    recovery : dict or None (:func:`medaextra.analysis.gait.recovery`, perturbed runs only)
    """

    locked: bool
    gait_class: str
    template: str
    class_distance: float | None
    convergence_cycles: int | None
    convergence_s: float | None
    mean_phases: list
    max_window_std_rad: float | None
    period_cv: float | None
    duty: list
    direction: str
    steps_per_cycle: list
    cycles: int
    phases: list
    recovery: dict | None = None

    SUMMARY: ClassVar[tuple[str, ...]] = ("locked", "gait_class", "template", "class_distance", "convergence_cycles",
                                          "convergence_s", "mean_phases", "max_window_std_rad", "period_cv", "duty",
                                          "direction", "steps_per_cycle", "cycles")

    @classmethod
    def of(cls, analysis, recovery: dict | None = None) -> GaitView:
        return cls(**analysis.summary(), phases=json_ready(analysis.phases), recovery=recovery)

    @property
    def pattern(self) -> np.ndarray | None:
        """The mean phase vector (6,) as floats (NaN where undefined), or None when there is none."""
        return None if self.mean_phases is None else np.array([np.nan if v is None else v for v in self.mean_phases])


@dataclass(frozen=True)
class SeedResult:
    """One run of the study: its two gait views, how it walked, and the learner's prediction error.

    Attributes
    ----------
    seed : int
    commanded, measured : GaitView
    speed_bl_s, distance_m, heading_change_deg : float
    fell : bool
    alpha_final : list of 6 float
    cost_of_transport : float or None
    cycle_starts : list of float (the commanded view's reference cycles, s)
    locked_variants : dict of str -> bool
        The measured view's lock under other footfall definitions
        (:func:`medaextra.experiments.selforg.footfall_variants`).
    error_rate, error_per_cycle_ticks, error_rate_shifted : float or None; error_lag_ticks : int or None
        The forward model's prediction error (:func:`medaextra.experiments.selforg.error_timing`).
    speed_before_bl_s, speed_after_bl_s : float or None (perturbed runs: path speed before and after)
    clean_share : list of 6 float or None
        Per leg, the share of its commanded cycles after the feedback onset with exactly one measured
        swing (the foot off for at least 80 ms; :func:`medaextra.analysis.footfalls.swings_per_cycle`).
    contact_duty_factor, commanded_duty_factor : list of 6 float or None
        Measured (footfalls) and commanded stance share per leg after the feedback onset.
    tcs : float or None
        Median tripod coordination strength of the measured footfalls after the feedback onset
        (:func:`medaextra.analysis.footfalls.tripod_coordination`; None without a tripod step).
    stiffness_final : float or None
        The joint springs' stiffness at the end, N m/rad on the 18-kg scene (None without the stiffness
        learner, :mod:`medaextra.control.impedance`).
    heading_rate_deg_s : float or None
        How fast the body turned after the feedback onset: the yaw's change from the onset to the end,
        in absolute value, over that time, deg/s (``heading_change_deg`` counts from the release, and so
        includes the turns of the uncoordinated steps before the onset); None when the seed fell.
    undefined : list of str (keys whose value was NaN or infinite, now None)
    """

    seed: int
    commanded: GaitView
    measured: GaitView
    speed_bl_s: float | None
    fell: bool
    heading_change_deg: float | None
    alpha_final: list
    cost_of_transport: float | None
    distance_m: float | None
    cycle_starts: list
    locked_variants: dict
    error_rate: float | None = None
    error_per_cycle_ticks: float | None = None
    error_lag_ticks: int | None = None
    error_rate_shifted: float | None = None
    speed_before_bl_s: float | None = None
    speed_after_bl_s: float | None = None
    clean_share: list | None = None
    contact_duty_factor: list | None = None
    commanded_duty_factor: list | None = None
    tcs: float | None = None
    stiffness_final: float | None = None
    heading_rate_deg_s: float | None = None
    undefined: list = ()

    def view(self, events: Events) -> GaitView:
        return self.commanded if events == "commanded" else self.measured

    def to_json(self) -> dict:
        """The flat record: the commanded view under plain keys, the measured one prefixed ``contact_``."""
        out = {"seed": self.seed}
        for events in ("commanded", "measured"):
            v, pre = self.view(events), PREFIX[events]
            out.update({pre + k: getattr(v, k) for k in GaitView.SUMMARY})
            out[pre + "phases"] = v.phases
            if v.recovery is not None:
                out[pre + "recovery"] = v.recovery
        perturbed = self.commanded.recovery is not None
        for f in fields(self):
            if f.name in ("seed", "commanded", "measured", "locked_variants", "undefined"):
                continue
            if f.name in ("speed_before_bl_s", "speed_after_bl_s") and not perturbed:
                continue
            out[f.name] = getattr(self, f.name)
        out["contact_locked_variants"] = self.locked_variants
        out["undefined"] = list(self.undefined)
        return json_ready(out)

    @classmethod
    def from_json(cls, d: dict, seed: int | None = None, complete: bool = False) -> SeedResult:
        """The result of a flat record (:meth:`to_json`), checked against its schema first.

        Raises
        ------
        ValueError
            A value of the wrong type or outside its physical range, a record without its seed, or
            (``seed`` given) one of another seed; with ``complete``, a record that lacks a key a run
            always writes (:func:`medaextra.experiments.record_schema.check_record`). The result cache
            treats such an entry as absent.
        """
        check_record(d, seed=seed, complete=complete)
        views = {}
        for events in ("commanded", "measured"):
            pre = PREFIX[events]
            views[events] = GaitView(**{k: d.get(pre + k) for k in GaitView.SUMMARY}, phases=d.get(pre + "phases") or [],
                                     recovery=d.get(pre + "recovery"))
        rest = {f.name: d.get(f.name) for f in fields(cls)
                if f.name not in ("seed", "commanded", "measured", "locked_variants", "undefined")}
        return cls(seed=int(d["seed"]), **views, locked_variants=d.get("contact_locked_variants") or {},
                   undefined=list(d.get("undefined") or []), **rest)


@dataclass(frozen=True)
class Agreement:
    """How the seeds of one cell agree, for one view.

    Attributes
    ----------
    fraction_locked : float
    majority_class : str or None (among locked seeds with a classified pattern)
    majority_fraction : float (its share of all seeds)
    cluster_fraction : float
        The largest group of seeds whose mean phase vectors agree within 0.1 cycle (mirrors included,
        locked or not), as a share of all seeds.
    cluster_seeds : list of int
    median_convergence_cycles : float or None (of the locked seeds)
    """

    fraction_locked: float
    majority_class: str | None
    majority_fraction: float
    cluster_fraction: float
    cluster_seeds: list
    median_convergence_cycles: float | None

    @classmethod
    def of(cls, seeds: list[SeedResult], events: Events) -> Agreement:
        n = len(seeds)
        views = [s.view(events) for s in seeds]
        locked = [v for v in views if v.locked]
        classes = [v.gait_class for v in locked if v.gait_class != "unclassified"]
        majority = max(sorted(set(classes)), key=classes.count) if classes else None
        conv = [v.convergence_cycles for v in locked if v.convergence_cycles is not None]
        patterns = [v.pattern for v in views if v.pattern is not None]
        cluster = largest_cluster(patterns) if len(patterns) == n else []
        return cls(fraction_locked=len(locked) / n if n else 0.0, majority_class=majority,
                   majority_fraction=classes.count(majority) / n if n and majority else 0.0,
                   cluster_fraction=len(cluster) / n if n else 0.0, cluster_seeds=[seeds[i].seed for i in cluster],
                   median_convergence_cycles=float(np.median(conv)) if conv else None)


@dataclass(frozen=True)
class SelforgResult:
    """One cell of the study: its parameters and its seeds (sorted), with the agreement between seeds.

    ``params`` is a :class:`medaextra.experiments.selforg.Cell`.
    """

    params: object
    seeds: list[SeedResult]

    def agreement(self, events: Events = "measured") -> Agreement:
        return Agreement.of(self.seeds, events)

    @property
    def aggregate(self) -> dict:
        """The agreement of both views (measured keys prefixed ``contact_``), the mean speed and the falls."""
        out = {}
        for events in ("commanded", "measured"):
            out.update({PREFIX[events] + k: v for k, v in asdict(self.agreement(events)).items()})
        speeds = [s.speed_bl_s for s in self.seeds if s.speed_bl_s is not None]
        out["mean_speed_bl_s"] = float(np.mean(speeds)) if speeds else None
        out["falls"] = int(sum(bool(s.fell) for s in self.seeds))
        out.update(self.footfall_summary())
        return out

    def footfall_summary(self) -> dict:
        """How clean the measured steps are over the seeds: per leg the mean share of cycles with exactly
        one swing (``clean_share``, 6 values), the share of seeds in which every leg steps cleanly in at
        least :data:`CLEAN_TARGET` of its cycles (``clean_seeds``), and per leg the mean measured minus commanded duty
        factor (``duty_error``, 6 values)."""
        rows = [s for s in self.seeds if s.clean_share is not None and None not in s.clean_share]
        if not rows:
            return {"clean_share": None, "clean_seeds": None, "duty_error": None}
        share = np.array([s.clean_share for s in rows], float)
        err = np.array([np.subtract(s.contact_duty_factor, s.commanded_duty_factor) for s in rows], float)
        return {"clean_share": share.mean(axis=0).tolist(), "clean_seeds": float(np.mean(share.min(axis=1) >= CLEAN_TARGET)),
                "duty_error": err.mean(axis=0).tolist()}

    SEED_KEYS: ClassVar[tuple[str, ...]] = (
        "seed", "locked", "gait_class", "convergence_cycles", "convergence_s", "mean_phases",
        "contact_locked", "contact_gait_class", "contact_convergence_cycles", "contact_convergence_s",
        "contact_mean_phases", "contact_steps_per_cycle", "speed_bl_s", "heading_change_deg", "heading_rate_deg_s", "fell",
        "alpha_final", "clean_share", "contact_duty_factor", "commanded_duty_factor", "tcs", "stiffness_final", "undefined",
        "recovery", "contact_recovery", "speed_before_bl_s", "speed_after_bl_s")  # the last four: perturbed runs
    """Per-seed keys of :meth:`to_json` (with ``contact_class`` added)."""

    def to_json(self) -> dict:
        """Parameters, per-seed summaries and the aggregate as strict JSON data (no NaN, no infinity)."""
        seeds = []
        for s in self.seeds:
            flat = s.to_json()
            row = {k: flat[k] for k in self.SEED_KEYS if k in flat}
            row["contact_class"] = flat.get("contact_gait_class")
            seeds.append(row)
        params = asdict(self.params)
        if hasattr(self.params, "resolved_alpha"):  # the alpha it ran with: a number or "adaptive", never null
            params["alpha"] = self.params.resolved_alpha
        return json_ready({"params": params, "seeds": seeds, **self.aggregate})

    # ---- what the study's tables show ----
    def mean_heading_deg(self) -> float:
        """Mean absolute heading change over the seeds, deg."""
        return float(np.mean([abs(s.heading_change_deg) for s in self.seeds if s.heading_change_deg is not None]))

    def straight_fraction(self, max_rate_deg_s: float = 1.0) -> float:
        """Share of seeds that turned by less than ``max_rate_deg_s`` degrees per second after the feedback
        onset (:attr:`SeedResult.heading_rate_deg_s`; a seed without it, one that fell, counts as not straight)."""
        return float(np.mean([s.heading_rate_deg_s is not None and s.heading_rate_deg_s < max_rate_deg_s
                              for s in self.seeds]))

    def locked_in_cluster(self, events: Events = "measured") -> float:
        """Share of all seeds that are in the largest cluster and locked on it."""
        members = set(self.agreement(events).cluster_seeds)
        return sum(s.view(events).locked for s in self.seeds if s.seed in members) / len(self.seeds)

    def cluster_mean(self, events: Events = "measured") -> np.ndarray | None:
        """Circular mean of the cluster's phase vectors (6,), cycles relative to LH, each seed's vector in
        the orientation (its own or its left-right mirror image) nearer the cluster's centre
        (:func:`~medaextra.analysis.clusters.cluster_pattern`); None without a cluster."""
        if not self.agreement(events).cluster_seeds:
            return None
        return cluster_pattern([s.view(events).pattern for s in self.seeds])

    def median_class_distance(self, events: Events = "measured") -> float:
        d = [s.view(events).class_distance for s in self.seeds if s.view(events).class_distance is not None]
        return float(np.median(d)) if d else float("nan")

    def sensitivity(self) -> dict[str, float]:
        """Share of seeds locked on the measured footfalls under each footfall definition."""
        out = {"as defined": self.agreement("measured").fraction_locked}
        for name in self.seeds[0].locked_variants if self.seeds else ():
            out[name] = float(np.mean([s.locked_variants[name] for s in self.seeds]))
        return out

    def stiffness_final(self) -> np.ndarray:
        """Final joint stiffness of every seed that learnt one, shape (seeds,), N m/rad (18-kg scene)."""
        return np.array([s.stiffness_final for s in self.seeds if s.stiffness_final is not None], float)

    def alpha_final(self) -> np.ndarray:
        """Final alpha of every seed and leg, shape (seeds, 6)."""
        return np.array([s.alpha_final for s in self.seeds], float)

    def error_summary(self) -> dict[str, float]:
        """The learner's prediction error over the seeds: rate, ticks of mismatch per cycle, best shift
        (median) and the rate left at that shift."""
        s = [x for x in self.seeds if x.error_rate is not None]
        return {"error rate": float(np.mean([x.error_rate for x in s])),
                "mismatch per cycle [ticks]": float(np.mean([x.error_per_cycle_ticks for x in s
                                                              if x.error_per_cycle_ticks is not None])),
                "best shift [ticks]": float(np.median([x.error_lag_ticks for x in s])),
                "error rate at that shift": float(np.mean([x.error_rate_shifted for x in s]))}

    def recovery_summary(self) -> dict:
        """After the perturbation, per view: share locked before, share returned to the pattern before
        and median cycles to it, share relocked and median cycles to it; path speeds before and after."""
        row = {}
        for events in ("commanded", "measured"):
            r = [s.view(events).recovery for s in self.seeds]
            ret = [x["returned_cycles"] for x in r if x["returned_cycles"] is not None]
            rel = [x["relocked_cycles"] for x in r if x["relocked_cycles"] is not None]
            row.update({f"{events}: locked before": float(np.mean([x["pre_locked"] for x in r])),
                        f"{events}: returned": len(ret) / len(r),
                        f"{events}: median cycles to return": float(np.median(ret)) if ret else None,
                        f"{events}: relocked": len(rel) / len(r),
                        f"{events}: median cycles to relock": float(np.median(rel)) if rel else None})
        for key in ("speed_before_bl_s", "speed_after_bl_s"):
            v = [getattr(s, key) for s in self.seeds if getattr(s, key) is not None]
            row[f"path speed {key.split('_')[1]} [BL/s]"] = float(np.mean(v)) if v else None
        row["falls"] = sum(bool(s.fell) for s in self.seeds)
        return row

    def row(self) -> dict:
        """The study table's row of this cell (both views, motion)."""
        out = {}
        for events in ("commanded", "measured"):
            a = self.agreement(events)
            mean = self.cluster_mean(events)
            out.update({f"{events}: locked": a.fraction_locked, f"{events}: cluster": a.cluster_fraction,
                        f"{events}: locked in the cluster": self.locked_in_cluster(events),
                        f"{events}: majority class": a.majority_class or "-", f"{events}: in it": a.majority_fraction,
                        f"{events}: median convergence [cycles]": a.median_convergence_cycles,
                        f"{events}: cluster mean (RF RM RH LF LM)":
                            "-" if mean is None else " ".join(f"{v:.2f}" for v in mean[:5]),
                        f"{events}: median distance to nearest template": self.median_class_distance(events)})
        agg = self.aggregate
        out.update({"speed [BL/s]": agg["mean_speed_bl_s"], "mean |heading change| [deg]": self.mean_heading_deg(),
                    "straight": self.straight_fraction(), "falls": agg["falls"]})
        return out
