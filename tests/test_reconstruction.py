"""The reconstructed thesis trajectories against the original recording (chapter 3)."""

import numpy as np
import pytest

from medaextra.body import reconstruction as R
from medaextra.body import trajectories as T
from medaextra.data import reference
from medaextra.data.footloops import analyse_recording


@pytest.fixture(scope="module")
def rec():
    return analyse_recording()


@pytest.fixture(scope="module")
def presets(rec):
    thesis, recording = T.thesis_trajectories(rec.thesis_loops)
    return T.metric_trajectories(rec.loops), thesis, recording


def test_the_start_pose_reaches_every_sample_and_the_scene_pose_does_not(rec):
    scan = R.reach_scan(rec.loops)
    assert list(scan.index) == list(R.SCAN_POSES)
    assert scan.loc["start pose CTr 20 / 10 / 20 deg"].sum() == 0
    assert scan.loc["scene CTr 10 / 10 / 10 deg", "RH samples out of reach"] > 0
    custom = R.reach_scan(rec.loops, {"start": (20, 10, 20)})
    assert custom.loc["start"].equals(scan.loc["start pose CTr 20 / 10 / 20 deg"])


def test_recording_numbers_compare_with_the_original(rec, presets):
    _, thesis, recording = presets
    n = R.recording_numbers(rec.thesis_loops, recording, thesis)
    rows = [reference.ORIGINAL_PERIOD_ROWS[leg] for leg in ("RF", "RM", "RH")]
    assert n["orig_periods"] == ", ".join(f"{a}–{b}" for a, b in rows)
    assert n["period_dev"] == pytest.approx(np.abs(recording.period_rows / np.mean(rows, axis=1) - 1).max())
    assert n["thesis_periods"].dtype.kind == "i" and len(n["thesis_periods"]) == 3
    assert 0.5 < n["literal_unreachable"] <= 1.0  # at the initial pose most fore-leg targets are out of reach
    dev = np.abs(thesis.duty_factor[:3] - n["orig_label_duty"])
    assert n["label_dev_max"] == dev.max() and n["label_dev_fore"] == dev[0] / n["orig_label_duty"][0]


def test_ranges_deviations_and_report_agree(presets):
    corrected, thesis, _ = presets
    ranges, orig = R.joint_ranges(thesis), R.recorded_ranges()
    assert len(ranges) == 9 and set(ranges) == set(orig)
    dev = R.range_deviation(thesis)
    for key, (lo, hi) in dev.items():
        assert lo == pytest.approx(ranges[key][0] - orig[key][0]) and hi == pytest.approx(ranges[key][1] - orig[key][1])
    n = R.range_numbers(dev)
    assert n["hind_tc_dev"] == -min(dev[("RH", "TC")]) and n["mid_fti_dev"] == -dev[("RM", "FTi")][1]
    assert n["fore_dev"] == max(abs(v) for key in (("RF", "CTr"), ("RF", "FTi")) for v in dev[key])
    report = R.range_report(corrected, thesis).splitlines()
    assert len(report) == 11 and report[1].startswith("RF  TC") and report[-1].startswith("corrected: samples clipped")
    assert f"{ranges[('RM', 'FTi')][0]:12.1f}" in report[6]
