"""paths.csv's resampling of a stored placement path, checked on a path with known shape."""

from __future__ import annotations

import pytest

from studyapp.data.path_trace import APPROACH_SAMPLES, CARRY_SAMPLES, placement_paths, placement_trace, resample


def test_resample_is_linear_in_time_and_keeps_the_ends():
    points = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 2.0, 0.0)]
    out = resample(points, 5)
    assert out[0] == points[0] and out[-1] == points[-1]
    assert out[1] == pytest.approx((0.5, 0.0, 0.0)) and out[3] == pytest.approx((1.0, 1.0, 0.0))
    assert resample([], 4) == [] and resample([(1.0, 2.0, 3.0)], 3) == [(1.0, 2.0, 3.0)] * 3


def test_a_placement_trace_runs_from_the_start_to_the_grasp_and_on_to_the_release():
    approach = [(0.0, 0.0, 0.3), (0.0, 0.0, 0.2), (0.0, 0.0, 0.1)]
    carry = [(0.0, 0.0, 0.15), (0.1, 0.05, 0.2), (0.2, 0.0, 0.15)]
    path = {"action": "pick_place_precise", "hz": 20.0, "points": [*approach, *carry],
            "marks": {"grasp": [3, 0.0, 0.0, 0.0], "release": [6, 0.2, 0.0, 0.0]}}
    rows = placement_trace(path)
    phases = [r[0] for r in rows]
    assert phases == ["approach"] * APPROACH_SAMPLES + ["carry"] * CARRY_SAMPLES
    assert rows[0][1:] == (0.0, 0.0, 0.0, 0.3)  # the start
    assert rows[APPROACH_SAMPLES - 1][1:] == (1.0, 0.0, 0.0, 0.0)  # the grasp, where the approach ends
    assert rows[APPROACH_SAMPLES][1:] == (0.0, 0.0, 0.0, 0.0)  # ... and the carry begins
    assert rows[-1][1:] == pytest.approx((1.0, 0.2, 0.0, 0.0))  # the release
    assert 0.19 < max(r[4] for r in rows if r[0] == "carry") <= 0.2  # the lift, kept to within a sample
    assert placement_trace({"points": path["points"], "marks": {"grasp": [3, 0, 0, 0]}}) == []  # no release


def test_only_placements_paired_with_their_action_count():
    path = {"action": "pick_place_precise", "points": [], "marks": {}}
    events = [("action", {"action": "wave", "pole": "HE"}), ("path", {"action": "wave"}),
              ("action", {"action": "pick_place_precise", "pole": "LC"}), ("path", path),
              ("path", path),  # a second path of the same action is still that action's
              ("action", {"action": "replace_human", "pole": "LA"}), ("path", path)]  # mismatched: dropped
    assert [(n, a["pole"]) for n, a, _ in placement_paths(events)] == [(1, "LC"), (2, "LC")]
