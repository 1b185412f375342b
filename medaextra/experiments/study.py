"""The self-organization study across cells: tables, the best cell by a measure, what removing an
ingredient does, and the emergence criterion (chapter 9).

A *cell* is one :class:`~medaextra.experiments.results.SelforgResult` (one parameter set, many seeds);
the functions here take ``{name: cell}`` dicts.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np
import pandas as pd

from medaextra.analysis.footfalls import footfalls, unloading_runs
from medaextra.control.networks import network_for
from medaextra.experiments.results import SelforgResult
from medaextra.experiments.selforg import Cell, run_cells, run_seeds
from medaextra.experiments.walk import walk
from medaextra.legs import LEGS
from medaextra.sim.trace import Trace
from medaextra.validation import invalid

EMERGENCE_SHARE: float = 0.8  # chapter 9: one gait class in at least 80 % of the seeds
FAST_BL_S: float = 0.3  # chapter 9: a walk worth the name, body lengths per second


@dataclass(frozen=True)
class Runner:
    """A chapter's way of running cells: every cell on the same ``seeds`` for ``seconds`` s, cached in
    ``cache_dir``; calling it runs a cell (default ``base``) with :class:`Cell` ``changes``
    (:func:`~medaextra.experiments.selforg.run_seeds`, on every core the process may use)."""

    seeds: tuple
    seconds: float
    cache_dir: object = None
    base: Cell = Cell()

    def __call__(self, cell: Cell | None = None, **changes) -> SelforgResult:
        return run_seeds(self.spec(cell, **changes), self.seeds, cache_dir=self.cache_dir)

    def spec(self, cell: Cell | None = None, **changes) -> Cell:
        """The cell as this runner runs it: ``cell`` (default ``base``) for ``seconds`` s, with ``changes``."""
        return replace(cell if cell is not None else self.base, **{"seconds": self.seconds, **changes})

    def many(self, cells: dict) -> dict:
        """Several cells run as calling the runner would, all in one go
        (:func:`~medaextra.experiments.selforg.run_cells`: the workers stay busy from the first cell to the
        last); the same results as one by one.

        ``cells`` maps a key to a :class:`Cell` (run as ``runner(cell)``), to a dict of changes (run as
        ``runner(**changes)``, on ``base``) or to a result already run (kept as it is); returns key -> result.
        """
        for k, v in cells.items():
            if not isinstance(v, (Cell, dict, SelforgResult)):
                raise invalid("Runner.many", f"cells[{k!r}]", v, "a Cell, a dict of Cell changes or a result")
        specs = {k: self.spec(**v) if isinstance(v, dict) else self.spec(v) for k, v in cells.items()
                 if not isinstance(v, SelforgResult)}
        results = dict(zip(specs, run_cells(list(specs.values()), self.seeds, cache_dir=self.cache_dir)))
        return {k: results[k] if k in results else v for k, v in cells.items()}


def locked_share(result: SelforgResult) -> float:
    """Share of seeds whose measured footfalls lock."""
    return result.agreement("measured").fraction_locked


def shared_share(result: SelforgResult) -> float:
    """Share of seeds in the largest shared pattern of measured footfalls."""
    return result.agreement("measured").cluster_fraction


def locked_on_shared(result: SelforgResult) -> float:
    """Share of seeds locked on the largest shared pattern of measured footfalls."""
    return result.locked_in_cluster("measured")


def commanded_locked_on_shared(result: SelforgResult) -> float:
    """The same on the commanded lift-offs."""
    return result.locked_in_cluster("commanded")


def best_by(cells: dict, *measures: Callable[[SelforgResult], float]):
    """The key of the cell with the highest ``measures`` (the first, ties broken by the next; the first
    such key in the dict's order)."""
    return max(cells, key=lambda k: tuple(m(cells[k]) for m in measures))


def table(cells: dict[str, SelforgResult], columns: list[str] | None = None, extra: tuple[str, ...] = ()) -> pd.DataFrame:
    """One row per cell (:meth:`SelforgResult.row`): the ``columns`` given, or by default each view's
    agreement (locked, cluster, majority class and its share, median convergence) and the motion,
    followed by the ``extra`` columns."""
    rows = {name: cell.row() for name, cell in cells.items()}
    if columns is None:
        columns = [f"{v}: {k}" for v in ("commanded", "measured")
                   for k in ("locked", "cluster", "majority class", "in it", "median convergence [cycles]")]
        columns += ["speed [BL/s]", "mean |heading change| [deg]", "falls"]
    return pd.DataFrame(rows).T[list(columns) + list(extra)]


def shown(table: pd.DataFrame, transpose: bool = True) -> pd.DataFrame:
    """A study table as the book shows it, narrow enough for the page's column: one column per cell and
    one row per measure (``transpose``; otherwise a column per measure), each measure named
    ``"view: measure"`` split into a two-level label (view, measure), so that the view ("commanded",
    "measured") is written once for its measures (a measure without a view, such as ``"speed [BL/s]"``, has
    the view ``""``); the measures of one view are kept together, the views in the order they first appear.
    The values are the table's own."""
    out = table.T if transpose else table.copy()
    names = [str(n) for n in (out.index if transpose else out.columns)]
    split = [tuple(n.split(": ", 1)) if ": " in n else ("", n) for n in names]
    views = list(dict.fromkeys(v for v, _ in split))
    order = sorted(range(len(split)), key=lambda i: views.index(split[i][0]))  # stable: each view's own order
    labels = pd.MultiIndex.from_tuples([split[i] for i in order])
    if transpose:
        out = out.iloc[order]
        out.index = labels
    else:
        out = out.iloc[:, order]
        out.columns = labels
    return out


def best(cells: dict[str, SelforgResult], score: Callable[[SelforgResult], float]) -> tuple[str | None, float]:
    """The cell with the highest ``score`` and that score (None when no cell scores above 0)."""
    scores = {name: score(cell) or 0.0 for name, cell in cells.items()}
    name = max(scores, key=scores.get)
    return (name if scores[name] > 0 else None), scores[name]


def effects(values: pd.Series, base: str, what: str, n: int = 3) -> str:
    """In words: which rows (ingredients removed) lower and which raise ``what`` against the ``base`` row."""
    ref = values[base]
    others = values.drop(base)
    lower = others[others < ref].sort_values()[:n]
    higher = others[others > ref].sort_values(ascending=False)[:n]
    parts = []

    def rows(found: pd.Series) -> str:
        return ("the row " if len(found) == 1 else "the rows ") + ", ".join(f"{k} ({v:.0%})" for k, v in found.items())

    if len(lower):
        parts.append(f"removing an ingredient lowers the {what} most in {rows(lower)}")
    if len(higher):
        parts.append(("it rises in " if parts else f"the {what} rises in ") + rows(higher))
    if not parts:
        parts.append(f"no removal changes the {what}")
    return "; ".join(parts) + f" (with every ingredient: {ref:.0%})"


def sensitivity_table(cells: dict[str, SelforgResult]) -> pd.DataFrame:
    """Share of seeds locked on the measured footfalls under each footfall definition, per cell."""
    return pd.DataFrame({name: cell.sensitivity() for name, cell in cells.items()}).T


def error_table(cells: dict[str, SelforgResult]) -> pd.DataFrame:
    """The learner's prediction error per cell, and how much of it a shift in time removes."""
    out = pd.DataFrame({name: cell.error_summary() for name, cell in cells.items()}).T
    out["removed by the shift"] = 1 - out["error rate at that shift"] / out["error rate"]
    return out


def footfall_table(cells: dict[str, SelforgResult]) -> pd.DataFrame:
    """How clean the measured steps are, per cell (:meth:`SelforgResult.footfall_summary`): each leg's
    mean share of cycles with exactly one swing, the worst leg's, the share of seeds that step cleanly
    on every leg, and the mean measured minus commanded duty factor of the fore legs and of the others."""
    rows = {}
    for name, cell in cells.items():
        f = cell.footfall_summary()
        if f["clean_share"] is None:
            continue
        share, err = np.asarray(f["clean_share"]), np.asarray(f["duty_error"])
        rows[name] = {**{f"clean {leg}": v for leg, v in zip(LEGS, share)}, "worst leg": LEGS[int(np.argmin(share))],
                      "clean, worst leg": share.min(), "seeds clean on every leg": f["clean_seeds"],
                      "duty error, fore legs": err[[0, 3]].mean(), "duty error, mid and hind": err[[1, 2, 4, 5]].mean()}
    return pd.DataFrame(rows).T


def recovery_table(cells: dict[str, SelforgResult]) -> pd.DataFrame:
    return pd.DataFrame({name: cell.recovery_summary() for name, cell in cells.items()}).T


@dataclass(frozen=True)
class Emergence:
    """The emergence criterion over a study's cells (chapter 9), each best as (cell name, value).

    Attributes
    ----------
    measured_class, commanded_class : (str or None, float)
        The largest share of seeds in one gait class, on the footfalls and on the commanded events.
    measured_locked : (str or None, float)
        The largest share of seeds locked on their footfalls; ``measured_locked_class`` its majority class.
    fastest : (str or None, float or None)
        The shortest median convergence on the footfalls (cycles).
    fast_cells, n_cells : int
        Cells whose mean speed is at least :data:`FAST_BL_S`, of all.
    straightest : (str, float)
        The largest share of seeds that walked straight.
    """

    measured_class: tuple
    commanded_class: tuple
    measured_locked: tuple
    measured_locked_class: str | None
    fastest: tuple
    fast_cells: int
    n_cells: int
    straightest: tuple

    @property
    def met(self) -> bool:
        """One class on the footfalls in at least :data:`EMERGENCE_SHARE` of the seeds of some cell."""
        return self.measured_class[1] >= EMERGENCE_SHARE


def emergence(cells: dict[str, SelforgResult]) -> Emergence:
    """Judge :class:`Emergence` over ``cells`` (the control and perturbed cells left out by the caller)."""
    locked = best(cells, lambda c: c.agreement("measured").fraction_locked)
    convs = {k: c.agreement("measured").median_convergence_cycles for k, c in cells.items()}
    convs = {k: v for k, v in convs.items() if v is not None}
    fastest = min(convs, key=convs.get) if convs else None
    straight = {k: c.straight_fraction() for k, c in cells.items()}
    top = max(straight, key=straight.get)
    return Emergence(
        measured_class=best(cells, lambda c: c.agreement("measured").majority_fraction),
        commanded_class=best(cells, lambda c: c.agreement("commanded").majority_fraction),
        measured_locked=locked,
        measured_locked_class=cells[locked[0]].agreement("measured").majority_class if locked[0] else None,
        fastest=(fastest, convs.get(fastest)),
        fast_cells=sum(c.aggregate["mean_speed_bl_s"] is not None and c.aggregate["mean_speed_bl_s"] >= FAST_BL_S
                       for c in cells.values()),
        n_cells=len(cells), straightest=(top, straight[top]))


@dataclass(frozen=True)
class Unloading:
    """One run's foot unloadings, split by where in the commanded cycle they start (chapter 9).

    Attributes
    ----------
    trace : Trace
        The walk (its ``contact`` signal replaced by the measured footfalls in :attr:`footfall_trace`).
    stance_runs, swing_runs : array of int
        Lengths (ticks) of the unloadings that start in commanded stance and in commanded swing.
    stance_short, swing_long : float
        Share of the stance unloadings shorter, and of the swing ones at least as long, as the
        shortest swing the footfall definition counts.
    """

    trace: Trace
    footfalls: np.ndarray
    stance_runs: np.ndarray
    swing_runs: np.ndarray
    stance_short: float
    swing_long: float

    @property
    def footfall_trace(self) -> Trace:
        return replace(self.trace, signals={**self.trace.signals, "contact": self.footfalls.astype(float)})


def unloading(params: Cell, seed: int) -> Unloading:
    """Walk one seed of ``params`` and measure its unloadings after the feedback onset."""
    cp = params.controller_params()
    network = network_for(cp)
    ff = params.footfalls
    tr = walk(cp, seconds=params.seconds, seed=seed, sim=params.sim_params(), network=network)
    after = tr.t > cp.learning_start_s
    stance, swing = unloading_runs(tr.foot_force[after], network.in_stance(tr["cpg"])[after],
                                   ff.threshold_fraction * tr.weight_n)
    shortest = ff.min_swing_s / tr.dt
    return Unloading(trace=tr, footfalls=footfalls(tr.foot_force, tr.dt, tr.weight_n, ff), stance_runs=stance,
                     swing_runs=swing, stance_short=float(np.mean(stance < shortest)) if len(stance) else float("nan"),
                     swing_long=float(np.mean(swing >= shortest)) if len(swing) else float("nan"))
