"""What one rollout recorded (:class:`Trace`), one row per control tick, and the metrics of a walk.

The physical quantities are typed fields (None when the rollout did not record them); what the
policy computed (CPG outputs, alpha, predicted contact, ...) is in :attr:`Trace.signals`, read as
``trace["alpha"]``. Distances, speeds and headings are measured from :attr:`Trace.start`, the state
the rollout began from, to the last recorded tick.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from medaextra.body.robot import BODY_LENGTH_M
from medaextra.legs import LEGS
from medaextra.paths import atomic_target

FALL_HEIGHT_M: float = 0.03  # body axis this close to the floor: the body is dragging on it
FALL_TILT_DEG: float = 60.0
OBSERVED: tuple[str, ...] = ("q", "qd", "tau", "foot_force", "feet", "base_pos", "rpy")
"""Observation quantities a rollout can record (``feet``: foot centres in the body frame)."""

OUTPUT_SCHEMA_VERSION: int = 2  # design choice: 1 was the unversioned layout before the rollout/trace move
"""Version of the command line's documented outputs (the walk CSV, ``walk --json``, ``selforg --json``;
README "Output schema"). Raised whenever a column or key is renamed, removed or changes its meaning."""

WALK_CSV_SCHEMA: tuple[tuple[str, str, str], ...] = (
    ("t", "s", "time at the end of the control tick, from the rollout's start"),
    ("base_x", "m", "body-frame origin, world x"),
    ("base_y", "m", "body-frame origin, world y"),
    ("base_z", "m", "body-frame origin, world z (height)"),
    ("roll", "rad", "body roll"),
    ("pitch", "rad", "body pitch"),
    ("yaw", "rad", "body yaw (heading)"),
    ("foot_force_<LEG>", "N", "normal force of the ground on the foot (raw, noise-free)"),
    ("foot_contact_<LEG>", "0/1", "raw contact: foot_force above the contact threshold"),
    ("cpg1_<LEG>", "1", "CPG output o1"),
    ("cpg2_<LEG>", "1", "CPG output o2"),
    ("network_targets1_<LEG>", "rad", "premotor network's TC target (before the joint limits)"),
    ("network_targets2_<LEG>", "rad", "premotor network's CTr target"),
    ("network_targets3_<LEG>", "rad", "premotor network's FTi target"),
    ("force_bar_<LEG>", "N", "the controller's noisy, moving-averaged foot force F_bar"),
    ("contact_<LEG>", "0/1", "the controller's measured contact (F_bar above its threshold)"),
    ("predicted_<LEG>", "0/1", "the forward model's predicted contact G"),
    ("error_<LEG>", "1", "prediction error |G - contact|"),
    ("k_fast_<LEG>", "1", "dual-rate learner, fast state"),
    ("k_slow_<LEG>", "1", "dual-rate learner, slow state"),
    ("alpha_<LEG>", "1", "feedback strength alpha"),
    ("fp_<LEG>", "1", "the premotor network's fourth output FP (the forward model's input)"),
    ("stiffness", "N m/rad", "optional (the stiffness learner, preset adapted): the joint springs' stiffness, 18-kg scene"),
    ("force_<LEG>", "N", "DEPRECATED alias of foot_force_<LEG> (schema 1 name; removed in schema 3)"),
    ("o1_<LEG>", "1", "DEPRECATED alias of cpg1_<LEG> (schema 1 name; removed in schema 3)"),
    ("o2_<LEG>", "1", "DEPRECATED alias of cpg2_<LEG> (schema 1 name; removed in schema 3)"),
)
"""The walk CSV (``medaextra walk --csv``), column by column in file order: (name, unit, meaning);
``<LEG>`` stands for the six legs in LEGS order, one column each. The README's table is this one."""

LEGACY_CSV_ALIASES: dict[str, str] = {"force": "foot_force", "o1": "cpg1", "o2": "cpg2"}
"""Schema-1 per-leg column prefixes -> their schema-2 names; :meth:`Trace.to_csv` also writes the old
names (after all others, same values) for one schema version."""


def schema_columns(schema=WALK_CSV_SCHEMA, legacy: bool = True, optional: bool = False) -> list[str]:
    """The column names of a CSV schema in file order (``<LEG>`` expanded over LEGS); without
    ``legacy`` the deprecated aliases are left out, without ``optional`` the columns only some walks write."""
    out = []
    for name, _, meaning in schema:
        if (not legacy and meaning.startswith("DEPRECATED")) or (not optional and meaning.startswith("optional")):
            continue
        out.extend([name.replace("<LEG>", leg) for leg in LEGS] if "<LEG>" in name else [name])
    return out


@dataclass(frozen=True)
class Start:
    """Where a rollout began: body position (3,), m, world, and roll-pitch-yaw (3,), rad."""

    base_pos: np.ndarray
    rpy: np.ndarray


@dataclass(frozen=True)
class Trace:
    """One rollout, one row per 10 ms control tick (legs in LEGS order).

    Attributes
    ----------
    t : array, shape (m,), s
        Time at the end of each tick, counted from the rollout's start.
    dt : float
        Control tick, s.
    start : Start
        The body's pose when the rollout began.
    targets : array, shape (m, 6, 3), rad
        The joint targets the simulator held during each tick.
    q, qd, tau : array, shape (m, 6, 3), or None
        Joint angles (rad), velocities (rad/s) and motor torques (N m).
    foot_force : array, shape (m, 6), N, or None
        Normal force of the ground on each foot.
    feet : array, shape (m, 6, 3), m, body frame, or None
    base_pos, rpy : array, shape (m, 3), or None
        Body-frame origin (m, world) and roll, pitch, yaw (rad).
    signals : dict of str -> array with m rows
        What the policy computed each tick.
    failure : str or None
        The simulator's failure report (the rollout stopped there).
    mass_kg, gravity_m_s2, contact_threshold_n : float
        The simulated robot's mass, gravity and foot-contact threshold.
    label : str
    snapshots : dict of float -> array (h, w, 3) uint8
        Pictures taken during the rollout, by time.
    body_length_m : float
        The body length of speeds in BL/s (the simulated robot's
        :attr:`~medaextra.body.robot.RobotGeometry.reference_body_length_m`).
    """

    t: np.ndarray
    dt: float
    start: Start
    targets: np.ndarray
    q: np.ndarray | None = None
    qd: np.ndarray | None = None
    tau: np.ndarray | None = None
    foot_force: np.ndarray | None = None
    feet: np.ndarray | None = None
    base_pos: np.ndarray | None = None
    rpy: np.ndarray | None = None
    signals: dict = field(default_factory=dict)
    failure: str | None = None
    mass_kg: float = 0.0
    gravity_m_s2: float = 9.81
    contact_threshold_n: float = 0.0
    label: str = ""
    snapshots: dict = field(default_factory=dict)
    body_length_m: float = BODY_LENGTH_M

    def __getitem__(self, name: str) -> np.ndarray:
        """A policy signal by name (``trace["alpha"]``)."""
        try:
            return self.signals[name]
        except KeyError:
            raise KeyError(f"{name!r}: this trace's signals are {sorted(self.signals)}") from None

    def __len__(self) -> int:
        return len(self.t)

    def _need(self, name: str) -> np.ndarray:
        value = getattr(self, name)
        if value is None:
            raise ValueError(f"this trace did not record {name!r} (run(..., record=...))")
        return value

    # ---- contacts ----
    @property
    def contact(self) -> np.ndarray:
        """The feet's contact, shape (m, 6), bool: normal force above the contact threshold."""
        return self._need("foot_force") > self.contact_threshold_n

    def contact_fraction(self, contact: np.ndarray | None = None) -> np.ndarray:
        """Fraction of ticks in contact per leg, shape (6,) (default: :attr:`contact`)."""
        c = self.contact if contact is None else np.asarray(contact)
        return c.mean(axis=0)

    def touchdowns(self, contact: np.ndarray | None = None) -> np.ndarray:
        """Number of touch-downs per leg, shape (6,) (rising edges of ``contact``, default :attr:`contact`)."""
        return touchdowns(self.contact if contact is None else contact)

    # ---- motion ----
    @property
    def weight_n(self) -> float:
        return self.mass_kg * self.gravity_m_s2

    @property
    def duration_s(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0

    @property
    def displacement_m(self) -> np.ndarray:
        """Horizontal displacement of the body from the start, shape (2,), m."""
        pos = self._need("base_pos")
        return pos[-1, :2] - self.start.base_pos[:2] if len(pos) else np.zeros(2)

    @property
    def distance_m(self) -> float:
        """Net horizontal displacement, m."""
        return float(np.linalg.norm(self.displacement_m))

    @property
    def forward_m(self) -> float:
        """Displacement along the heading the robot started with, m."""
        yaw = self.start.rpy[2]
        return float(self.displacement_m @ np.array([np.cos(yaw), np.sin(yaw)]))

    @property
    def forward_speed_m_s(self) -> float:
        return self.forward_m / self.duration_s if self.duration_s > 0 else 0.0

    @property
    def speed_bl_s(self) -> float:
        """Forward speed in body lengths (:attr:`body_length_m`, :data:`medaextra.body.robot.BODY_LENGTH_M` at
        the default 5x) per second."""
        return self.forward_speed_m_s / self.body_length_m

    @property
    def heading_change_deg(self) -> float:
        """Change of the body's yaw from the rollout's start to its last tick, deg (:meth:`turn_deg`)."""
        return self.turn_deg()

    def turn_deg(self, after_s: float = -np.inf) -> float:
        """Change of the body's yaw (unwrapped) from time ``after_s`` to the last tick, deg: from the last
        tick at or before ``after_s``, or from the rollout's start when ``after_s`` precedes the first tick."""
        yaw = np.unwrap(np.concatenate([[self.start.rpy[2]], self._need("rpy")[:, 2]]))
        return float(np.degrees(yaw[-1] - yaw[int(np.searchsorted(self.t, after_s, side="right"))]))

    def heading_rate_deg_s(self, after_s: float) -> float | None:
        """How fast the body turned after time ``after_s``: ``|turn_deg(after_s)|`` over the time from
        ``after_s`` to the last tick, deg/s. None when the robot fell (a tumbling body's yaw is no heading,
        and a failure ends the rollout early) or no tick follows ``after_s``."""
        if self.fell or not len(self.t) or self.t[-1] <= after_s:
            return None
        return abs(self.turn_deg(after_s)) / (float(self.t[-1]) - after_s)

    def path_speed_m_s(self, t0: float = -np.inf, t1: float = np.inf) -> float:
        """Net displacement over time between the first and the last tick in ``[t0, t1)``, m/s
        (NaN with fewer than two ticks there)."""
        idx = np.flatnonzero((self.t >= t0) & (self.t < t1))
        if len(idx) < 2:
            return float("nan")
        d = self.base_pos[idx[-1], :2] - self.base_pos[idx[0], :2]
        return float(np.linalg.norm(d) / (self.t[idx[-1]] - self.t[idx[0]]))

    @property
    def power_w(self) -> np.ndarray:
        """Mechanical joint power per tick, sum of |tau qd| over the 18 joints, shape (m,), W."""
        return np.abs(self._need("tau") * self._need("qd")).sum(axis=(1, 2))

    @property
    def cost_of_transport(self) -> float | None:
        """Mechanical cost of transport, mean power / (m g v) with v the forward speed; None when the
        robot does not advance."""
        return cost_of_transport(self.power_w, self.mass_kg, self.forward_speed_m_s, self.gravity_m_s2)

    @property
    def fell(self) -> bool:
        """The simulator reported a failure (flipped, through the floor) or the body tilted past 60 deg."""
        rpy = self._need("rpy")
        tilt = np.degrees(np.abs(rpy[:, :2])).max() if len(rpy) else 0.0
        return self.failure is not None or tilt > FALL_TILT_DEG

    @property
    def on_floor_fraction(self) -> float:
        """Fraction of ticks with the body axis below 3 cm: the body dragging on the floor."""
        pos = self._need("base_pos")
        return float((pos[:, 2] < FALL_HEIGHT_M).mean()) if len(pos) else 0.0

    def metrics(self) -> dict:
        """Distance, speed (m/s and body lengths/s), heading change, height, tilt, fall, cost of transport."""
        rpy = self._need("rpy")
        return {
            "distance_m": self.distance_m,
            "forward_speed_m_s": self.forward_speed_m_s,
            "speed_bl_s": self.speed_bl_s,
            "heading_change_deg": self.heading_change_deg,
            "body_height_m": float(self._need("base_pos")[:, 2].mean()),
            "max_roll_deg": float(np.degrees(np.abs(rpy[:, 0])).max()),
            "max_pitch_deg": float(np.degrees(np.abs(rpy[:, 1])).max()),
            "fell": bool(self.fell),
            "on_floor_fraction": self.on_floor_fraction,
            "duration_s": self.duration_s,
            "cost_of_transport": self.cost_of_transport if self.tau is not None and self.qd is not None else None,
        }

    # ---- tables ----
    def to_frame(self) -> pd.DataFrame:
        """Wide per-tick table: ``t``, body pose, per leg the foot force and contact, and every per-leg
        policy signal (``alpha_RF``; two-column signals as ``cpg1_RF``, ``cpg2_RF``), then every one-value
        signal (``stiffness``)."""
        cols: dict[str, np.ndarray] = {"t": self.t}
        if self.base_pos is not None:
            for k, ax in enumerate("xyz"):
                cols[f"base_{ax}"] = self.base_pos[:, k]
        if self.rpy is not None:
            for k, ax in enumerate(("roll", "pitch", "yaw")):
                cols[ax] = self.rpy[:, k]
        per_leg = {}
        if self.foot_force is not None:
            per_leg["foot_force"] = self.foot_force
            per_leg["foot_contact"] = self.contact.astype(int)
        for name, v in self.signals.items():
            v = np.asarray(v)
            if v.ndim == 2 and v.shape[1] == 6:
                per_leg[name] = v.astype(int) if v.dtype == bool else v
            elif v.ndim == 3 and v.shape[1] == 6 and v.shape[2] <= 3:
                for j in range(v.shape[2]):
                    per_leg[f"{name}{j + 1}"] = v[..., j]
        for name, v in per_leg.items():
            for i, leg in enumerate(LEGS):
                cols[f"{name}_{leg}"] = v[:, i]
        cols.update({name: np.asarray(v) for name, v in self.signals.items() if np.ndim(v) == 1})  # e.g. stiffness
        return pd.DataFrame(cols)

    def to_csv(self, path, overwrite: bool = True, legacy_columns: bool = True) -> None:
        """Write :meth:`to_frame` atomically (an existing file only with ``overwrite``).

        With ``legacy_columns`` the schema-1 names (:data:`LEGACY_CSV_ALIASES`: ``force_<LEG>``,
        ``o1_<LEG>``, ``o2_<LEG>``) follow all other columns as deprecated copies, so a reader that
        selects columns by their old names keeps working for one schema version."""
        frame = self.to_frame()
        if legacy_columns:
            aliases = {f"{old}_{leg}": frame[f"{new}_{leg}"] for old, new in LEGACY_CSV_ALIASES.items()
                       for leg in LEGS if f"{new}_{leg}" in frame}
            frame = pd.concat([frame, pd.DataFrame(aliases)], axis=1)
        with atomic_target(path, overwrite) as tmp:
            frame.to_csv(tmp, index=False)


def touchdowns(contact: np.ndarray) -> np.ndarray:
    """Rising edges of a 0/1 contact series per leg, shape (6,)."""
    c = np.asarray(contact, float)
    return (np.diff(c, axis=0) > 0).sum(axis=0)


def cost_of_transport(power: np.ndarray, mass_kg: float, speed_m_s: float, g: float = 9.81) -> float | None:
    """Mechanical cost of transport, mean(sum |tau qd|) / (m g v); None when the robot does not advance."""
    if speed_m_s <= 1e-6:
        return None
    return float(np.mean(power) / (mass_kg * g * speed_m_s))
