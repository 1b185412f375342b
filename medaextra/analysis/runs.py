"""Single walks in numbers: what chapters 7 and 8 read off the runs they draw.

Each function takes one :class:`~medaextra.sim.trace.Trace` of a closed-loop walk
(:func:`medaextra.experiments.walk.walk`, with the controller's signals ``contact``, ``fp``, ``error``)
and measures it from ``after_s`` on, usually the feedback onset. Over many seeds,
:func:`medaextra.experiments.replicates.seed_row` measures the same things per seed.
"""

from __future__ import annotations

from medaextra.sim.trace import Trace, touchdowns


def touchdowns_per_cycle(trace: Trace, after_s: float, n_cycles: float) -> float:
    """Touch-downs of the controller's measured contact after ``after_s``, per leg and per cycle (mean over
    the six legs; ``n_cycles`` the CPG cycles in that time)."""
    return float(touchdowns(trace["contact"][trace.t > after_s]).mean() / n_cycles)


def contact_share(trace: Trace, after_s: float) -> float:
    """The share of ticks after ``after_s`` in which a foot is in measured contact (mean over legs)."""
    return float(trace["contact"][trace.t > after_s].mean())


def stance_agreement(trace: Trace, after_s: float) -> float:
    """The share of ticks after ``after_s`` in which a leg's measured contact equals the stance its network
    commands (the contact output ``fp`` above 0.5), over all legs."""
    after = trace.t > after_s
    return float((trace["contact"][after] == (trace["fp"] > 0.5)[after]).mean())


def late_mean(trace: Trace, name: str, seconds: float = 10.0) -> float:
    """The mean of signal ``name`` over the walk's last ``seconds``, over ticks and legs."""
    return float(trace[name][trace.t > trace.t[-1] - seconds].mean())
