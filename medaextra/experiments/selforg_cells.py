"""Chapter 9's cells: what each of its experiments changes on the base :class:`~medaextra.experiments.selforg.Cell`.

Each function returns a dict for :meth:`medaextra.experiments.study.Runner.many`: key -> Cell changes (or
a result already run, kept as it is). What the chapter glues from the results is
:mod:`medaextra.experiments.self_organization`.
"""

from __future__ import annotations

from medaextra.body.trajectories import JointTrajectory
from medaextra.control.controller import ControllerParams
from medaextra.control.cpg import period
from medaextra.control.presets import SOFT_FEET, neighbour_rule
from medaextra.experiments.results import SelforgResult
from medaextra.experiments.selforg import Cell
from medaextra.experiments.walk import open_loop_walk
from medaextra.sim.trace import Trace

ABLATIONS: dict[str, dict] = {
    "no touch-down gate": {"overrides": (("gate.mode", "none"),)},
    "gate reset only (phase reset)": {"overrides": (("gate.mode", "reset"),)},
    "no foot descent in the hold": {"overrides": (("gate.descent_m_s", 0.0),)},
    "damper towards rest": {"damper_reference": "zero"}, "stiff position servo": {"compliant": False},
    "tripod-share normalisation": {"overrides": (("force.normalisation", "tripod"),)},
    "insect loops": {"overrides": (("trajectory", "insect"),)},
    "hold point mid-swing": {"overrides": (("hold_lead", 0.5),)},
}
"""The ablation: each ingredient of the selforg preset removed or replaced, as changes of its
:class:`~medaextra.experiments.selforg.Cell`."""

ABLATION_COLUMNS: list[str] = ["commanded: locked", "commanded: cluster", "measured: locked", "measured: cluster",
                               "measured: majority class", "measured: in it", "speed [BL/s]", "falls"]
"""The columns the ablation's table shows (one row for the base and one per ablation: nine rows need a narrow
table)."""


def recovery_cells(long_s: float, very_long_s: float, neighbour: tuple[float, float]) -> dict[str, dict]:
    """The recovery cells: LF knocked half a cycle and RM disabled half-way through ``long_s``-s runs at the
    chapter's gain, then the same at 70 % of ``very_long_s``-s runs of the neighbour-term cell ``neighbour``
    (alpha, g)."""
    cells = {"knock LF": dict(seconds=long_s, perturbation=(("knock", "LF", long_s / 2),)),
             "disable RM": dict(seconds=long_s, perturbation=(("disable", "RM", long_s / 2),))}
    for kind, leg in (("knock", "LF"), ("disable", "RM")):
        cells[f"{kind} {leg}, neighbour term"] = dict(seconds=very_long_s, alpha=neighbour[0],
                                                      overrides=neighbour_rule(neighbour[1]),
                                                      perturbation=((kind, leg, 0.7 * very_long_s),))
    return cells


def feet_cells(main: dict[str, SelforgResult], fixed: str) -> dict:
    """Rigid against compliant foot contacts (:data:`~medaextra.control.presets.SOFT_FEET`), at alpha 0 and
    at the chapter's gain (``fixed``): the rigid cells are the main cells, already run."""
    return {"rigid, alpha = 0": main["alpha = 0"], f"rigid, {fixed}": main[fixed],
            "compliant, alpha = 0": dict(alpha=0.0, sim_overrides=SOFT_FEET), f"compliant, {fixed}": dict(sim_overrides=SOFT_FEET)}


def toward_cells(fixed: str, swing_s: float, gain: float, mi: float = 0.1) -> dict[str, dict]:
    """The step toward coordination, at ``mi`` on compliant feet with a fixed ``swing_s``-s swing: the
    uncoupled control (alpha 0, no gate), the chapter's gain (``fixed``) and the same with Tegotae's
    neighbour load at ``gain`` (keys: "uncoupled control", ``fixed``, ``f"{fixed}, Tegotae g = {gain:g}"``)."""
    swing = (("swing_s", swing_s),)
    return {"uncoupled control": dict(alpha=0.0, mi=mi, sim_overrides=SOFT_FEET, overrides=swing + (("gate.mode", "none"),)),
            fixed: dict(mi=mi, sim_overrides=SOFT_FEET, overrides=swing),
            f"{fixed}, Tegotae g = {gain:g}": dict(mi=mi, sim_overrides=SOFT_FEET,
                                                   overrides=swing + neighbour_rule(gain, "tegotae"))}


GRID: tuple[tuple[float, ...], tuple[float, ...]] = ((0.02, 0.025, 0.03), (0.0075, 0.01))
"""The neighbour-term grid: own-load gains alpha and neighbour gains g."""


def grid_cells(seconds: float, grid: tuple = GRID) -> dict[tuple[float, float], dict]:
    """The neighbour-term grid's cells, ``seconds`` s each, keyed ``(alpha, g)``."""
    return {(a, g): dict(seconds=seconds, alpha=a, overrides=neighbour_rule(g)) for a in grid[0] for g in grid[1]}


def open_loop_tripod(strokes: JointTrajectory, p: ControllerParams, base: Cell, seconds: float) -> Trace:
    """The strokes imposed open loop in a tripod at the CPG period of ``p``'s MI, on ``base``'s simulator."""
    sim = base.sim_params()
    return open_loop_walk(strokes, period(p.mi) * sim.control_dt_s, seconds, params=sim)
