"""The reconstructed thesis trajectories against the original recording (chapter 3).

The recording scene's placement of its paths is not recorded (:mod:`medaextra.body.trajectories`), so
the book reconstructs it and says how close the reconstruction comes:

* :func:`reach_scan` - how many samples of the 5x insect loops the legs cannot reach from a standing
  pose of given CTr angles (why the start pose raises CTr);
* :func:`recording_numbers` - the reconstructed recording's periods and stance labels against the
  original's (``data.reference.ORIGINAL_PERIOD_ROWS``, ``ORIGINAL_LABEL_DUTY``), and what the literal
  placement of the paths would leave out of reach;
* :func:`joint_ranges` and :func:`range_deviation` - the joint ranges of both presets against the
  recording the original trained on (``data.reference.RECORDED_RANGES_RAD``), :func:`range_numbers`
  what chapter 3 says of them, and :func:`range_report`, the ranges as fixed-width text.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from medaextra.body.kinematics import foot_depth_pose, forward, inverse
from medaextra.body.robot import JOINTS
from medaextra.body.trajectories import JointTrajectory, ThesisRecording, place_loops, thesis_recording
from medaextra.data import reference
from medaextra.data.footloops import FootLoop
from medaextra.legs import LEGS

RIGHT: tuple[str, ...] = LEGS[:3]
"""The right legs (fore, mid, hind), the ones the recording and its reference numbers cover."""
SCAN_POSES: dict[str, tuple[float, float, float]] = {
    "scene CTr 10 / 10 / 10 deg": (10, 10, 10),  # the scene's initial pose (§2.4)
    "start pose CTr 20 / 10 / 20 deg": (20, 10, 20),  # the book's start pose (medaextra.body.kinematics.start_pose)
}
"""The standing poses :func:`reach_scan` tries by default: CTr angles (fore, mid, hind), deg."""


def reach_scan(loops: dict[str, FootLoop], ctr_by_label: dict[str, tuple[float, float, float]] | None = None,
               depth_m: float = 0.13) -> pd.DataFrame:
    """Samples out of reach when the metric loops are placed at the feet of a standing pose.

    Parameters
    ----------
    loops : dict leg -> FootLoop
        Metric loops of all six legs (:func:`medaextra.body.trajectories.place_loops` scales them 5x).
    ctr_by_label : dict label -> (fore, mid, hind) CTr angles, deg
        The standing poses to try (:func:`medaextra.body.kinematics.foot_depth_pose` at ``depth_m``);
        default :data:`SCAN_POSES`.
    depth_m : float
        Foot depth below the body axis of every pose, m.

    Returns
    -------
    DataFrame
        One row per label: ``"<leg> samples out of reach"`` per right leg and ``"samples clipped to
        limits"`` (counts).
    """
    out = {}
    for label, ctr in (SCAN_POSES if ctr_by_label is None else ctr_by_label).items():
        feet = place_loops(loops, forward(foot_depth_pose(depth_m, ctr=ctr)))
        sol = inverse(feet, on_limit="clip", on_unreachable="clamp")
        out[label] = {f"{leg} samples out of reach": int(sol.unreachable[:, i].sum()) for i, leg in enumerate(RIGHT)}
        out[label]["samples clipped to limits"] = int(sol.clipped.sum())
    return pd.DataFrame(out).T


def recording_numbers(thesis_loops: dict[str, FootLoop], recording: ThesisRecording,
                      trajectory: JointTrajectory) -> dict:
    """The reconstructed thesis recording against the original's, per right leg (fore, mid, hind).

    ``recording`` and ``trajectory`` are :func:`medaextra.body.trajectories.thesis_trajectories` of
    ``thesis_loops`` (the paths centred on the neutral feet).

    Returns
    -------
    dict
        ``literal_unreachable`` (the share of fore-leg targets out of reach with the paths' origin at the
        feet of the scene's initial pose instead, §2.2), ``thesis_periods`` (the reconstruction's periods,
        rows of 10 ms, int array), ``thesis_label_duty`` (its stance label share of the cycle),
        ``orig_rows`` (the original recording's periods, (first, last) rows; ``orig_periods`` as text) and
        ``orig_label_duty``,
        ``period_dev`` (the largest |period / mean original period - 1|), ``label_dev_max`` (the largest
        |label share - the original's|, a fraction of the cycle) and ``label_dev_fore`` (the fore leg's,
        relative to its original share).
    """
    literal = thesis_recording(thesis_loops, placement="initial-pose")
    rows = tuple(reference.ORIGINAL_PERIOD_ROWS[leg] for leg in RIGHT)
    label = np.array([reference.ORIGINAL_LABEL_DUTY[leg] for leg in RIGHT])
    label_dev = np.abs(trajectory.duty_factor[:3] - label)
    return {"literal_unreachable": literal.unreachable[:, 0].mean(), "thesis_periods": recording.period_rows.astype(int),
            "thesis_label_duty": trajectory.duty_factor[:3], "orig_rows": rows,
            "orig_periods": ", ".join(f"{a}–{b}" for a, b in rows), "orig_label_duty": label,
            "period_dev": np.abs(recording.period_rows / np.mean(rows, axis=1) - 1).max(),
            "label_dev_max": label_dev.max(), "label_dev_fore": label_dev[0] / label[0]}


def joint_ranges(trajectory: JointTrajectory) -> dict[tuple[str, str], tuple[float, float]]:
    """Lowest and highest angle of each right leg's joints over the trajectory, deg, keyed (leg, joint)."""
    out = {}
    for i, leg in enumerate(RIGHT):
        for j, joint in enumerate(JOINTS):
            q = np.degrees(trajectory.angles[:, i, j])
            out[(leg, joint)] = (q.min(), q.max())
    return out


def recorded_ranges() -> dict[tuple[str, str], tuple[float, float]]:
    """The joint ranges of the recording the original trained on (§2.3), deg, keyed (leg, joint)."""
    return {(leg, joint): tuple(np.degrees(reference.RECORDED_RANGES_RAD[leg][j]))
            for leg in RIGHT for j, joint in enumerate(JOINTS)}


def range_deviation(trajectory: JointTrajectory) -> dict[tuple[str, str], tuple[float, float]]:
    """(lower end, upper end) of each right joint's range minus the original recording's, deg, keyed
    (leg, joint): negative where the trajectory reaches further down, or stops short at the top."""
    here, orig = joint_ranges(trajectory), recorded_ranges()
    return {key: (lo - orig[key][0], hi - orig[key][1]) for key, (lo, hi) in here.items()}


def range_report(corrected: JointTrajectory, thesis: JointTrajectory) -> str:
    """The joint ranges of both presets beside the original recording's, as fixed-width text (one line
    per right leg and joint, deg), and the samples each preset clipped to the joint limits."""
    lines = [f"{'':4s}{'joint':5s}{'corrected [deg]':>18s}{'thesis preset [deg]':>22s}{'original recording':>22s}"]
    c_ranges, t_ranges, o_ranges = joint_ranges(corrected), joint_ranges(thesis), recorded_ranges()
    for leg, joint in c_ranges:
        c, t, o = c_ranges[(leg, joint)], t_ranges[(leg, joint)], o_ranges[(leg, joint)]
        lines.append(f"{leg:4s}{joint:5s}{c[0]:8.1f} ..{c[1]:6.1f}{t[0]:12.1f} ..{t[1]:6.1f}{o[0]:12.1f} ..{o[1]:6.1f}")
    lines.append(f"corrected: samples clipped {int(corrected.clipped.sum())} | thesis preset: samples clipped "
                 f"{int(thesis.clipped.sum())}")
    return "\n".join(lines)


def range_numbers(deviation: dict[tuple[str, str], tuple[float, float]]) -> dict:
    """What chapter 3 says of the thesis preset's joint ranges (``deviation``: :func:`range_deviation`),
    deg: ``fore_dev`` (the largest distance of the fore CTr and FTi ends from the original's),
    ``hind_tc_dev`` (how much further back the hind TC range reaches) and ``mid_fti_dev`` (how much lower
    the mid FTi's upper end lies)."""
    return {"fore_dev": max(abs(v) for key in (("RF", "CTr"), ("RF", "FTi")) for v in deviation[key]),
            "hind_tc_dev": -min(deviation[("RH", "TC")]), "mid_fti_dev": -deviation[("RM", "FTi")][1]}
