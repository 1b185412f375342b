"""The documented output schema of the command line: the walk CSV, ``walk --json`` and ``selforg --json``.

One table per output, (column or key, unit, meaning), kept here once: the writers version their output
with :data:`~medaextra.sim.trace.OUTPUT_SCHEMA_VERSION`, the README shows :func:`markdown_table` of each
table, and ``tests/test_schema.py`` checks both the README and what the commands really write against
them. A key marked *optional* appears only in the case its meaning names.
"""

from __future__ import annotations

from medaextra.sim.trace import LEGACY_CSV_ALIASES, OUTPUT_SCHEMA_VERSION, WALK_CSV_SCHEMA, schema_columns

__all__ = ["OUTPUT_SCHEMA_VERSION", "WALK_CSV_SCHEMA", "LEGACY_CSV_ALIASES", "WALK_JSON_SCHEMA",
           "SELFORG_JSON_SCHEMA", "SELFORG_SEED_SCHEMA", "schema_columns", "schema_keys", "markdown_table"]

_VERSION = ("schema_version", "-", f"the output schema's version ({OUTPUT_SCHEMA_VERSION}; README \"Output schema\")")

WALK_JSON_SCHEMA: tuple[tuple[str, str, str], ...] = (
    _VERSION,
    ("distance_m", "m", "net horizontal displacement of the body"),
    ("forward_speed_m_s", "m/s", "displacement along the start heading / duration"),
    ("speed_bl_s", "BL/s", "forward speed in body lengths per second"),
    ("heading_change_deg", "deg", "change of the body's yaw"),
    ("fell", "bool", "flipped, through the floor, or tilted past 60 deg"),
    ("alpha_final", "1, list of 6", "feedback strength alpha per leg at the end (LEGS order)"),
    ("body_height_m", "m", "mean height of the body-frame origin"),
    ("max_roll_deg", "deg", "largest |roll|"),
    ("max_pitch_deg", "deg", "largest |pitch|"),
    ("on_floor_fraction", "1", "share of ticks with the body axis below 3 cm"),
    ("duration_s", "s", "simulated time recorded"),
    ("cost_of_transport", "1", "mean joint power / (m g v); null when the robot does not advance"),
    ("contact_fraction", "1, list of 6", "share of ticks in the controller's measured contact, per leg"),
    ("touchdowns", "count, list of 6", "touch-downs of the controller's measured contact, per leg"),
    ("stiffness_final", "N m/rad", "the joint springs' final stiffness, 18-kg scene (null without the stiffness learner)"),
    ("failure", "text", "optional: the simulator's failure report when the walk stopped early"),
)
"""``medaextra walk --json``: one object, keys in this order."""

SELFORG_JSON_SCHEMA: tuple[tuple[str, str, str], ...] = (
    _VERSION,
    ("preset", "text", "controller preset"),
    ("rule", "text", "feedback rule (local, neighbour, tegotae)"),
    ("coordination", "text", "phase mechanism (none, tegotae, cruse, tegotae+cruse)"),
    ("mechanism", "text", "chapter 12's mechanism named by --mechanism (null: none)"),
    ("params", "object", "the cell's parameters (Cell as data)"),
    ("seeds", "list", "one object per seed (the table below)"),
    ("fraction_locked", "1", "commanded events: share of seeds with a locked phase pattern"),
    ("majority_class", "text", "commanded events: most common gait class among locked seeds (null: none)"),
    ("majority_fraction", "1", "commanded events: share of seeds in the majority class"),
    ("cluster_fraction", "1", "commanded events: share of seeds in the largest cluster of phase patterns"),
    ("cluster_seeds", "list of int", "commanded events: the seeds of that cluster"),
    ("median_convergence_cycles", "cycles", "commanded events: median cycles until locked (null: none locked)"),
    ("contact_fraction_locked", "1", "measured footfalls: as fraction_locked"),
    ("contact_majority_class", "text", "measured footfalls: as majority_class"),
    ("contact_majority_fraction", "1", "measured footfalls: as majority_fraction"),
    ("contact_cluster_fraction", "1", "measured footfalls: as cluster_fraction"),
    ("contact_cluster_seeds", "list of int", "measured footfalls: as cluster_seeds"),
    ("contact_median_convergence_cycles", "cycles", "measured footfalls: as median_convergence_cycles"),
    ("mean_speed_bl_s", "BL/s", "mean forward speed over the seeds"),
    ("falls", "count", "seeds that fell"),
    ("clean_share", "1, list of 6", "per leg, mean share of cycles with exactly one measured swing (null: none)"),
    ("clean_seeds", "1", "share of seeds whose every leg steps cleanly"),
    ("duty_error", "1, list of 6", "per leg, mean measured minus commanded duty factor"),
)
"""``medaextra selforg --json``: one object; its ``seeds`` entries follow :data:`SELFORG_SEED_SCHEMA`."""

SELFORG_SEED_SCHEMA: tuple[tuple[str, str, str], ...] = (
    ("seed", "int", "the seed"),
    ("locked", "bool", "commanded events: the phase pattern locked"),
    ("gait_class", "text", "commanded events: tripod, tetrapod, wave, ... (null: unclassified)"),
    ("convergence_cycles", "cycles", "commanded events: cycles until locked (null: never)"),
    ("convergence_s", "s", "commanded events: time until locked (null: never)"),
    ("mean_phases", "cycles, list of 6", "commanded events: mean phase of each leg relative to LH"),
    ("contact_locked", "bool", "measured footfalls: as locked"),
    ("contact_gait_class", "text", "measured footfalls: as gait_class"),
    ("contact_convergence_cycles", "cycles", "measured footfalls: as convergence_cycles"),
    ("contact_convergence_s", "s", "measured footfalls: as convergence_s"),
    ("contact_mean_phases", "cycles, list of 6", "measured footfalls: as mean_phases"),
    ("contact_steps_per_cycle", "count, list of 6", "measured footfalls: steps per commanded cycle, per leg"),
    ("speed_bl_s", "BL/s", "forward speed"),
    ("heading_change_deg", "deg", "change of the body's yaw"),
    ("heading_rate_deg_s", "deg/s", "absolute change of the body's yaw from the feedback onset to the end, per second; null when the seed fell"),
    ("fell", "bool", "the seed fell"),
    ("alpha_final", "1, list of 6", "feedback strength alpha per leg at the end"),
    ("clean_share", "1, list of 6", "per leg, share of cycles with exactly one measured swing"),
    ("contact_duty_factor", "1, list of 6", "measured stance share per leg after the feedback onset"),
    ("commanded_duty_factor", "1, list of 6", "commanded stance share per leg after the feedback onset"),
    ("tcs", "1", "median tripod coordination strength of the measured footfalls (null: no tripod step)"),
    ("stiffness_final", "N m/rad", "the joint springs' final stiffness, 18-kg scene (null without the stiffness learner)"),
    ("recovery", "object", "optional (--knock/--disable): recovery on the commanded events"),
    ("contact_recovery", "object", "optional (--knock/--disable): recovery on the measured footfalls"),
    ("speed_before_bl_s", "BL/s", "optional (--knock/--disable): path speed before the perturbation"),
    ("speed_after_bl_s", "BL/s", "optional (--knock/--disable): path speed after it"),
    ("undefined", "list of text", "keys whose value was NaN or infinite (printed as null)"),
    ("contact_class", "text", "the same as contact_gait_class (kept for older readers)"),
)
"""One entry of ``selforg --json``'s ``seeds``."""


def schema_keys(schema, optional: bool = True) -> list[str]:
    """The keys of a JSON schema in order; without ``optional`` only those always present."""
    return [k for k, _, meaning in schema if optional or not meaning.startswith("optional")]


def markdown_table(schema, first: str = "key") -> str:
    """The schema as the README's Markdown table (header ``first | unit | meaning``)."""
    rows = [f"| {first} | unit | meaning |", "|---|---|---|"]
    rows += [f"| `{name}` | {unit} | {meaning} |" for name, unit, meaning in schema]
    return "\n".join(rows)
