"""A joint stiffness that adapts to the gait: the springs soften while feet unload in commanded stance.

Chapter 12's winner coordinates its legs with Cruse's rules, and its best pattern at each speed wants
other joint springs: soft ones at the slow end, where a stiff body lifts a foot off the ground in the
middle of its long stance, stiffer ones at the fast end (the preset ``scheduled`` interpolates springs
chosen MI by MI). This module replaces that table by one rule with one setting for every MI:

    d ln k / dt = rate * (mean_i (c_i - s_i) - target)

with ``c_i`` the measured contact of leg ``i`` (its foot force above the contact threshold, 0 or 1) and
``s_i`` its commanded stance (its step phase below its stance share, 0 or 1), ``k`` the springs'
stiffness (N m/rad on the thesis's 18-kg scene, one for all joints), clipped to ``[low, high]``.

Fixed point. Averaged over a step cycle, ``mean_i (c_i - s_i)`` is the measured minus the commanded stance
share, ``u(k, MI)``; the rule settles where ``u(k*, MI) = target``. It is stable where ``u`` falls with
``k``: a stiffer body carries its weight on fewer feet, so a foot leaves the ground before its commanded
lift-off (measured on the body: chapter 12). Where ``u`` stays above ``target`` at every stiffness the
springs stiffen to ``high``, and where it stays below, they soften to ``low``. The learner's time
constant near the fixed point is ``1 / (rate * |du/d ln k|)``.

The rule and its numbers are the book's design (no source gives them): ``rate`` 2 per second (a
``u`` off by 0.05 changes the stiffness by 10 % a second), ``target`` -0.01 (a foot may touch down a
little late or lift a little early), from 145 N m/rad (the scheduled springs' at the operating MI),
between 80 (the scheduled springs' softest; in trial runs at MI 0.04 with a bound of 50 the rule
softened to that bound, so at the slow end the bound, not the rule, sets the stiffness) and 400.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from medaextra.validation import check_choice, check_in_range, invalid

RULES: tuple[str, ...] = ("off", "stance")
"""``off``: the springs of the simulator's settings, unchanged; ``stance``: the rule of this module."""


@dataclass(frozen=True)
class ImpedanceParams:
    """The stiffness learner's settings (all the book's design choices, see the module).

    Attributes
    ----------
    rule : str
        One of :data:`RULES`.
    rate_per_s : float
        ``rate``, 1/s: how fast ln k moves per unit of stance-share error.
    target : float
        The measured minus commanded stance share the rule holds (a share difference, -0.5 .. 0.5).
    start_nm_per_rad, low_nm_per_rad, high_nm_per_rad : float
        Stiffness at the start and its bounds, N m/rad on the 18-kg scene (the simulator scales it with
        the robot's mass, as it does ``Actuation.spring_nm_per_rad``).
    """

    rule: str = "off"
    rate_per_s: float = 2.0
    target: float = -0.01
    start_nm_per_rad: float = 145.0
    low_nm_per_rad: float = 80.0
    high_nm_per_rad: float = 400.0

    def __post_init__(self) -> None:
        owner = "ImpedanceParams"
        check_choice(owner, "rule", self.rule, RULES)
        check_in_range(owner, "rate_per_s", self.rate_per_s, 0.0, 100.0)
        check_in_range(owner, "target", self.target, -0.5, 0.5)  # a share difference; beyond 0.5 no gait
        for name in ("low_nm_per_rad", "high_nm_per_rad", "start_nm_per_rad"):
            check_in_range(owner, name, getattr(self, name), 0.0, 1e5, low_open=True)
        if not self.low_nm_per_rad <= self.start_nm_per_rad <= self.high_nm_per_rad:
            raise invalid(owner, "start_nm_per_rad", self.start_nm_per_rad,
                          f"a stiffness between low_nm_per_rad ({self.low_nm_per_rad:g}) and high_nm_per_rad "
                          f"({self.high_nm_per_rad:g})")

    @property
    def active(self) -> bool:
        return self.rule != "off"


def impedance_step(k: np.ndarray | float, contact: np.ndarray, stance: np.ndarray, dt_s: float,
                   params: ImpedanceParams) -> np.ndarray:
    """One tick of the rule.

    Parameters
    ----------
    k : float or array, shape (...)
        The springs' stiffness now, N m/rad (18-kg scene); one per robot.
    contact, stance : array, shape (..., 6), bool or 0/1
        Measured contact and commanded stance of each leg this tick.
    dt_s : float
        The tick, s.

    Returns
    -------
    array, shape (...)
        The stiffness for the next tick, within the bounds.
    """
    error = np.mean(np.asarray(contact, float) - np.asarray(stance, float), axis=-1)
    k_new = np.asarray(k, float) * np.exp(params.rate_per_s * dt_s * (error - params.target))
    return np.minimum(np.maximum(k_new, params.low_nm_per_rad), params.high_nm_per_rad)
