"""Does a gait organize itself? Many seeds, run in parallel, judged by :mod:`medaextra.analysis.gait`.

:func:`run_seeds` walks the robot from random initial CPG phases once per seed (closed loop, see
:func:`medaextra.experiments.walk.walk`), analyses each run twice, on the commanded lift-offs and on the
measured footfalls (:class:`medaextra.experiments.results.SeedResult`), and gathers the seeds of a
cell (:class:`medaextra.experiments.results.SelforgResult`). Seeds are independent, so the
results are the same whatever the number of workers: local worker processes
(:mod:`medaextra.workers`, as many as the cores unless ``jobs`` or ``MEDAEXTRA_JOBS`` says otherwise),
or a Dask cluster (``scheduler="local"`` starts one; an address such as ``"tcp://host:8786"`` connects to
a running one; ``MEDAEXTRA_DASK`` names one for every call that names none). Per-seed results are kept in a
:class:`medaextra.cache.ResultCache` (``cache_dir``; the book uses :func:`medaextra.settings.default_cache_dir`), keyed
by what a seed depends on (:func:`canonical_params`), the seed and the fingerprint of the code that computes a seed (this module and all it
imports, :func:`medaextra.cache.closure_fingerprint`) and of the data, so changed code is never answered
from an old result, while an edit of a figure or a chapter recomputes no seed.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields, replace
from functools import partial
from pathlib import Path

import numpy as np

from medaextra.analysis.footfalls import (
    CLEAN_SWING_S,
    FootfallParams,
    clean_share,
    duty_factor,
    footfalls,
    swings_per_cycle,
    tripod_coordination,
)
from medaextra.analysis.gait import analyse, analyse_footfalls, recovery
from medaextra.body.masses import MASS_MODELS
from medaextra.body.robot import BODY_LENGTH_M
from medaextra.cache import ResultCache, StaleCodeError, closure_fingerprint, json_ready
from medaextra.control.controller import ADAPTIVE
from medaextra.control.presets import PRESETS, preset, sim_changes, with_overrides
from medaextra.control.cpg import MIN_OSCILLATING_MI
from medaextra.control.networks import network_for
from medaextra.experiments.cluster import cached_groups, compute
from medaextra.experiments.results import SeedResult, SelforgResult
from medaextra.experiments.walk import Perturbation, summary, walk
from medaextra.sim.physics import SimParams
from medaextra.sim.terrain import TERRAINS  # noqa: F401 (re-exported: the grounds a cell can walk on)
from medaextra.validation import (
    MAX_SECONDS,
    check_bool,
    check_choice,
    check_finite,
    check_in_range,
    check_instance,
    check_seeds,
    invalid,
    is_real,
    replaced,
)




@dataclass(frozen=True, kw_only=True)
class Cell:
    """One experiment, the only way the book names one: a preset, what is changed on either half (the
    controller and the simulator), how long each seed walks and how its footfalls are read. Run it on
    seeds with :func:`run_seeds`; what a seed depends on (the resolved controller and simulator parameters,
    the length, perturbations, footfall settings: :func:`canonical_params`) is the cache key.

    Attributes
    ----------
    preset : str
        A preset of :data:`medaextra.control.presets.REGISTRY` (its controller and the simulator it is
        meant for): ``selforg`` (default), ``emergent`` (chapter 10, on compliant feet), ``coordinated``
        and ``scheduled`` (chapter 12), ``corrected`` or ``thesis``.
    alpha : float, ADAPTIVE or None
        Feedback strength. None (default): the preset's own; a number: fixed (0: the uncoupled control,
        for ``emergent`` every load-driven coupling off, :func:`medaextra.control.presets.uncoupled`);
        :data:`medaextra.control.controller.ADAPTIVE`: adapted by the preset's ``adaptation`` rule.
    mi : float or None
        CPG MI (None: the preset's).
    seconds : float
        Simulated time per seed, s (more than 5, at most an hour).
    compliant : bool
        Spring + damper joints (``Actuation(mode="spring")``) instead of the stiff position servo.
    damper_reference : ``"feedforward"`` or ``"zero"``
        What the compliant joints' damper tracks (:class:`medaextra.sim.physics.Actuation`).
    terrain : ``"plane"``, ``"slope"`` or ``"rough"``
        The ground (:mod:`medaextra.sim.terrain`): the thesis's floor, a 5° uphill :class:`~medaextra.sim.terrain.Slope`,
        or :class:`~medaextra.sim.terrain.Rough` blocks up to 1 cm (their defaults).
    masses : str
        Mass model (:data:`medaextra.body.masses.MASS_MODELS`).
    sim_overrides : tuple of (field, value)
        :class:`medaextra.sim.physics.SimParams` changes on top of the preset's, dotted for a group's field
        (``("actuation.spring_nm_per_rad", 100.0)``), for instance ``(("foot_friction", 1.0),)`` or
        compliant feet (:data:`medaextra.control.presets.SOFT_FEET`); JSON scalars.
    overrides : tuple of (field, value)
        Further :class:`medaextra.control.controller.ControllerParams` changes (ablations), dotted for a
        group's field (``("gate.mode", "none")``, :func:`~medaextra.control.presets.with_overrides`);
        values are JSON scalars so that a cell can be keyed and cached.
    perturbation : tuple of (kind, leg, at_s)
        Knocks and disabled legs (:class:`medaextra.experiments.walk.Perturbation`); each seed then also
        reports ``recovery`` (:func:`medaextra.analysis.gait.recovery`, a disabled leg left out) and its speed
        after the first perturbation. The reference leg LH cannot be disabled.
    footfalls : FootfallParams
        How the measured foot forces become footfalls (:func:`medaextra.analysis.footfalls.footfalls`).
    """
    preset: str = "selforg"
    alpha: float | str | None = None
    mi: float | None = None
    seconds: float = 40.0
    compliant: bool = True
    damper_reference: str = "feedforward"
    terrain: str = "plane"
    masses: str = "thesis"
    sim_overrides: tuple = ()
    overrides: tuple = ()
    perturbation: tuple = ()
    footfalls: FootfallParams = field(default_factory=FootfallParams)

    def __post_init__(self) -> None:
        owner = "Cell"
        check_choice(owner, "preset", self.preset, PRESETS)
        if self.alpha is not None and self.alpha != ADAPTIVE:
            check_in_range(owner, "alpha", self.alpha, 0.0, 10.0)
        if self.mi is not None:
            check_in_range(owner, "mi", self.mi, MIN_OSCILLATING_MI, 1.0, low_open=True)
        check_finite(owner, "seconds", self.seconds)
        if not 5.0 < self.seconds <= MAX_SECONDS:
            raise invalid(owner, "seconds", self.seconds, f"in (5, {MAX_SECONDS:g}] s (feedback starts at 3 s)")
        check_bool(owner, "compliant", self.compliant)
        check_choice(owner, "damper_reference", self.damper_reference, ("feedforward", "zero"))
        check_choice(owner, "terrain", self.terrain, tuple(TERRAINS))
        check_choice(owner, "masses", self.masses, tuple(MASS_MODELS))
        for name in ("sim_overrides", "overrides"):
            pairs = getattr(self, name)
            if not isinstance(pairs, tuple):
                raise invalid(owner, name, pairs, "a tuple of (field, value) pairs")
            for item in pairs:
                if (not isinstance(item, tuple) or len(item) != 2 or not isinstance(item[0], str)
                        or not isinstance(item[1], (str, int, float, bool, type(None)))):
                    raise invalid(owner, name, item, "(field name, number, string, bool or None) pairs")
        if not isinstance(self.perturbation, tuple):
            raise invalid(owner, "perturbation", self.perturbation, "a tuple of (kind, leg, at_s) triples")
        for item in self.perturbation:
            pert = self._perturbation(item)
            if pert.at_s >= self.seconds:
                raise invalid(owner, "perturbation", item, f"a time before the end ({self.seconds} s)")
            if pert.kind == "disable" and pert.leg == "LH":
                raise invalid(owner, "perturbation", item, "a leg other than LH (the reference leg)")
        check_instance(owner, "footfalls", self.footfalls, FootfallParams)
        self.controller_params()  # MI, overrides: errors name the ControllerParams field
        self.sim_params()  # errors name the SimParams field

    @staticmethod
    def _perturbation(item):
        if not isinstance(item, (tuple, list)) or len(item) != 3 or not is_real(item[2]):
            raise invalid("Cell", "perturbation", item, "(kind, leg, at_s) triples")
        return Perturbation(kind=item[0], leg=item[1], at_s=float(item[2]))

    def perturbations(self) -> tuple:
        return tuple(self._perturbation(item) for item in self.perturbation)

    def controller_params(self):
        """The controller half: the preset with this cell's alpha, MI and overrides."""
        p = preset(self.preset, alpha=self.alpha)
        if self.mi is not None:
            p = replace(p, mi=self.mi)
        try:
            return with_overrides(p, self.overrides)
        except ValueError as exc:
            raise ValueError(f"Cell.overrides = {self.overrides!r} is invalid: {exc}") from None

    def sim_params(self) -> SimParams:
        """The simulator half: the preset's (its scheduled fields at this cell's MI), with this cell's joints,
        ground, masses and overrides."""
        known = {f.name for f in fields(SimParams)} - {"terrain", "masses", "mode", "on_failure"}
        for name, value in self.sim_overrides:
            if name.partition(".")[0] not in known or name == "actuation":
                raise invalid("Cell", "sim_overrides", name, f"a SimParams field, dotted for actuation's "
                              f"({', '.join(sorted(known - {'actuation'}))}, actuation.FIELD)")
        own = (("actuation.mode", "spring" if self.compliant else "position"),
               ("actuation.damper_reference", self.damper_reference), ("terrain", TERRAINS[self.terrain]()),
               ("masses", self.masses))
        try:
            changes = sim_changes(self.preset, self.controller_params().mi)  # a scheduled field follows the MI
            return replaced(SimParams(), changes + own + tuple(self.sim_overrides), "Cell.sim_overrides")
        except ValueError as exc:
            raise ValueError(f"Cell.sim_overrides = {self.sim_overrides!r} is invalid: {exc}") from None

    @property
    def resolved_alpha(self) -> float | str:
        """The alpha this cell runs with: a number or ADAPTIVE (None resolved to the preset's own)."""
        return preset(self.preset).alpha if self.alpha is None else self.alpha


SelforgParams = Cell
"""The name :class:`Cell` had before version 2 of the book's interfaces (kept for one version)."""


def run_seed(params: Cell, seed: int) -> SeedResult:
    """Walk once from the seed's random initial phases; return what the run showed.

    Two gait analyses of the same run (:func:`medaextra.analysis.gait.analyse`): on the *commanded*
    lift-offs (the CPG's phase passing the leg's duty factor) and on the *measured* footfalls
    (:func:`medaextra.analysis.footfalls.footfalls` of the feet's normal forces). ``error_*`` describe
    the forward model's prediction error (:func:`error_timing`). Values that are undefined for a run
    (NaN, infinite) are None and their names listed in ``undefined``.
    """
    cp = params.controller_params()
    network = network_for(cp)
    perts = params.perturbations()
    sp = params.sim_params()
    rec = walk(cp, seconds=params.seconds, seed=seed, sim=sp, network=network, perturbations=perts)
    onset = cp.learning_start_s
    stance = network.in_stance(rec["cpg"])
    steps = footfalls(rec.foot_force, rec.dt, rec.weight_n, params.footfalls)
    commanded = analyse(stance, rec.t, onset_s=onset)
    measured = analyse_footfalls(steps, rec.t, onset_s=onset)
    sensitivity = {}
    for name, variant in footfall_variants(params.footfalls).items():
        ff = footfalls(rec.foot_force, rec.dt, rec.weight_n, variant)
        sensitivity[name] = analyse_footfalls(ff, rec.t, onset_s=onset).locked
    m = summary(rec)
    after = rec.t >= onset
    clean = footfalls(rec.foot_force, rec.dt, rec.weight_n, replace(params.footfalls, min_swing_s=CLEAN_SWING_S))
    out = {"seed": int(seed), **commanded.summary(),
           "clean_share": clean_share(swings_per_cycle(clean, stance, rec.t, after_s=onset)),
           "contact_duty_factor": duty_factor(steps[after]), "commanded_duty_factor": duty_factor(stance[after]),
           "tcs": _median_or_none(tripod_coordination(steps, rec.t, after_s=onset)),
           **{f"contact_{k}": v for k, v in measured.summary().items()},
           "speed_bl_s": m["speed_bl_s"], "fell": m["fell"], "heading_change_deg": m["heading_change_deg"],
           "heading_rate_deg_s": rec.heading_rate_deg_s(onset),
           "phases": commanded.phases, "cycle_starts": commanded.starts, "contact_phases": measured.phases,
           "alpha_final": m["alpha_final"], "stiffness_final": m["stiffness_final"],
           "cost_of_transport": m["cost_of_transport"],
           "distance_m": m["distance_m"], "contact_locked_variants": sensitivity, **error_timing(rec, onset)}
    if perts:
        first = min(p.at_s for p in perts)
        ignore = tuple(p.index for p in perts if p.kind == "disable")
        out["recovery"] = recovery(commanded, first, ignore=ignore)
        out["contact_recovery"] = recovery(measured, first, ignore=ignore)
        out["speed_before_bl_s"] = rec.path_speed_m_s(onset, first) / BODY_LENGTH_M
        out["speed_after_bl_s"] = rec.path_speed_m_s(first) / BODY_LENGTH_M
    flat = flag_undefined(json_ready(out), {k: v for k, v in out.items() if k not in ("phases", "contact_phases")})
    return SeedResult.from_json(flat)


def _median_or_none(values: np.ndarray) -> float | None:
    return float(np.median(values)) if len(values) else None


def footfall_variants(base: FootfallParams) -> dict[str, FootfallParams]:
    """Other reasonable footfall definitions, to check that a verdict does not hinge on one choice:
    a shorter and a longer shortest swing, a longer shortest stance, and a doubled force threshold."""
    return {"swing >= 80 ms": replace(base, min_swing_s=0.08), "swing >= 120 ms": replace(base, min_swing_s=0.12),
            "stance >= 60 ms": replace(base, min_stance_s=0.06),
            "threshold x 2": replace(base, threshold_fraction=2 * base.threshold_fraction)}


ERROR_SHIFT_TICKS: int = 10
"""Largest shift (ticks) :func:`error_timing` tries between prediction and measured contact."""


def error_timing(rec, onset_s: float) -> dict:
    """Is the learner's error a timing lag? The forward model's prediction G against the measured
    contact c (the controller's own, ``F_bar`` above threshold) after ``onset_s``.

    Returns ``error_rate`` (mean |G - c| over legs and ticks), ``error_per_cycle_ticks`` (that rate
    times the mean CPG period in ticks: ticks of mismatch per leg and cycle), ``error_lag_ticks``
    (the shift of G, within +-:data:`ERROR_SHIFT_TICKS` ticks, that agrees best with c; positive:
    c follows G) and ``error_rate_shifted`` (the error left at that shift). A mismatch that is mostly
    a lag between two otherwise equal signals falls to a small fraction of itself when shifted.
    """
    m = rec.t > onset_s
    g, c = np.asarray(rec["predicted"][m], float), np.asarray(rec["contact"][m], float)
    if len(g) <= 2 * ERROR_SHIFT_TICKS:
        return {"error_rate": None, "error_per_cycle_ticks": None, "error_lag_ticks": None,
                "error_rate_shifted": None}
    k = ERROR_SHIFT_TICKS
    shifted = {lag: float(np.abs(g[k - lag:len(g) - k - lag] - c[k:len(c) - k]).mean()) for lag in range(-k, k + 1)}
    lag = min(shifted, key=lambda s: (shifted[s], abs(s)))
    theta = np.unwrap(np.arctan2(rec["cpg"][m, :, 1], rec["cpg"][m, :, 0]), axis=0)
    turns = np.abs(theta[-1] - theta[0]) / (2 * np.pi)  # CPG cycles per leg
    period_ticks = float(len(theta) / np.mean(turns)) if np.mean(turns) > 0 else None
    rate = float(np.abs(g - c).mean())
    return {"error_rate": rate, "error_per_cycle_ticks": rate * period_ticks if period_ticks else None,
            "error_lag_ticks": int(lag), "error_rate_shifted": shifted[lag]}


def flag_undefined(ready: dict, raw: dict) -> dict:
    """``ready`` with ``undefined``: the keys whose raw value held NaN or infinity (now None)."""
    bad = sorted(k for k, v in raw.items() if _has_nonfinite(v))
    return {**ready, "undefined": bad}


def _has_nonfinite(value) -> bool:
    if isinstance(value, dict):
        return any(_has_nonfinite(v) for v in value.values())
    if isinstance(value, (list, tuple, np.ndarray)):
        return bool(np.size(value)) and any(_has_nonfinite(v) for v in np.asarray(value, object).ravel())
    if isinstance(value, (float, np.floating)):
        return not np.isfinite(value)
    return False


CACHE_NAMESPACE = "selforg.run_seed"


MAX_SEEDS: int = 1000
"""Most seeds one call accepts."""


def run_seeds(params: Cell, seeds, jobs: int | None = None, scheduler: str | None = None,
              cache_dir: Path | str | None = None, timeout_s: float = 10.0) -> SelforgResult:
    """Run every seed (in parallel); return the cell.

    Parameters
    ----------
    seeds : iterable of int
        Non-negative, at most :data:`MAX_SEEDS` of them; duplicates are run once.
    jobs : int or None
        Worker processes (:func:`medaextra.workers.run_parallel`, capped at the available cores); None:
        ``MEDAEXTRA_JOBS``, else every core (:func:`medaextra.workers.default_jobs`). Not used with a
        scheduler's address.
    scheduler : None, ``"local"`` or a Dask scheduler address
        Run on a Dask cluster (``"local"`` starts one with ``jobs`` workers). None: the scheduler that
        ``MEDAEXTRA_DASK`` names, if any, else worker processes
        (:func:`medaextra.experiments.cluster.compute`).
    cache_dir : path, optional
        Keep and reuse per-seed results there (:class:`medaextra.cache.ResultCache`).
    timeout_s : float
        How long to try to reach a Dask scheduler, s.
    """
    check_instance("run_seeds", "params", params, Cell)
    return _run_cells([params], seeds, jobs, scheduler, cache_dir, timeout_s, "run_seeds")[0]


def run_cells(cells, seeds, jobs: int | None = None, scheduler: str | None = None,
              cache_dir: Path | str | None = None, timeout_s: float = 10.0) -> list[SelforgResult]:
    """:func:`run_seeds` of each of ``cells`` (a sequence of :class:`Cell`) on the same ``seeds``, in one
    go: every seed not in the cache, of every cell, is one task of one pool, so the workers stay busy
    from the first cell to the last (run one by one, each cell waits for its slowest seed). The results
    are those of :func:`run_seeds`, cell by cell, in the order of ``cells``; cells that are one
    experiment (one :func:`canonical_params`) run once."""
    cells = list(cells)
    for i, cell in enumerate(cells):
        check_instance("run_cells", f"cells[{i}]", cell, Cell)
    return _run_cells(cells, seeds, jobs, scheduler, cache_dir, timeout_s, "run_cells")


def _run_cells(cells: list, seeds, jobs, scheduler, cache_dir, timeout_s, owner: str) -> list[SelforgResult]:
    seeds = check_seeds(owner, seeds, MAX_SEEDS)
    cache = ResultCache(cache_dir, fingerprint=closure_fingerprint([__name__])) if cache_dir is not None else None

    def schema(seed):  # an entry is a result of this seed that fits SeedResult's schema, or absent
        return lambda record: SeedResult.from_json(record, seed=seed, complete=True)

    fn = partial(_fingerprinted_item, fingerprinted=cache is not None)
    groups = [({"params": canonical_params(cell)}, seeds) for cell in cells]
    out = cached_groups(groups, lambda todo: compute(fn, [(cells[g], s) for g, s in todo], jobs, scheduler,
                                                     timeout_s, owner=owner),
                        cache, CACHE_NAMESPACE, validate=schema, cost=lambda g: cells[g].seconds)
    return [SelforgResult(params=cell, seeds=[SeedResult.from_json(d, seed=s) for s, d in zip(seeds, records)])
            for cell, records in zip(cells, out)]


def canonical_params(params: Cell) -> dict:
    """What a seed of the cell depends on, as JSON data (the cache key's inputs): the resolved controller
    and simulator parameters, the walk's length, its perturbations and the footfall settings. Two cells
    that name one experiment differently (a preset, or its base preset with the same changes; alpha left
    to the preset or named) are one key, and run once."""
    sim = params.sim_params()
    return json_ready({"controller": asdict(params.controller_params()),
                       "sim": {**asdict(sim), "terrain": {"kind": type(sim.terrain).__name__, **asdict(sim.terrain)}},
                       "seconds": params.seconds, "perturbation": params.perturbation,
                       "footfalls": asdict(params.footfalls)})


def _fingerprinted_item(item: tuple, fingerprinted: bool = True) -> tuple[str | None, dict]:
    """:func:`_fingerprinted` of one ``(cell, seed)`` task."""
    return _fingerprinted(*item, fingerprinted=fingerprinted)


def _fingerprinted(params: Cell, seed: int, fingerprinted: bool = True) -> tuple[str | None, dict]:
    """:func:`run_seed` in whatever process runs it, with that process's code fingerprint (None when
    its sources changed after it started, or when no cache asks for it)."""
    fingerprint = None
    if fingerprinted:
        try:
            fingerprint = closure_fingerprint([__name__])  # the code run_seed runs, as this process has it
        except StaleCodeError:
            pass
    return fingerprint, run_seed(params, seed).to_json()
