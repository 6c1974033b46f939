"""The end-effector path each action returns: 20 Hz, the same in every physics mode, on the real path."""

from __future__ import annotations

import numpy as np

from cognition.actions import get_action
from cognition.parameters import BehaviourParameters
from robot.embodiment import PyBulletEmbodiment
from robot.path import PATH_HZ, PathRecorder

HIGH = BehaviourParameters(velocity="high", amplitude="high", trajectory="indirect")


def _place(body: PyBulletEmbodiment, *, human_first: bool = True):
    body.reset(2)
    if human_first:
        body.place_human_block(1)  # the human's hand is not the robot's path
    return body.perform(get_action("pick_place_precise"), HIGH, cell=4)


def test_a_placement_returns_its_path_sampled_at_20_hz(embodiment):
    result = _place(embodiment)
    path = result.path
    assert result.ok and path is not None and path.hz == PATH_HZ
    assert len(path.points) == int(result.duration_s * PATH_HZ + 1e-6) + 1
    assert set(path.marks) == {"grasp", "release"}
    grasp_i, *grasp = path.marks["grasp"]
    release_i, *release = path.marks["release"]
    assert 0 < grasp_i < release_i < len(path.points)
    assert np.linalg.norm(np.subtract(path.points[grasp_i], grasp)) < 0.01  # the arm rests at the grasp
    # on the arm's own 240 Hz record: every tick is where the simulated hand was at that moment
    record = {round(s.t, 4): (s.x, s.y, s.z) for s in embodiment.trajectory if s.action == "pick_place_precise"}
    t0 = min(record) - 1 / 240
    for k, point in enumerate(path.points[1:], start=1):
        near = record.get(round(t0 + k / PATH_HZ, 4))
        if near is not None:
            assert np.linalg.norm(np.subtract(point, near)) < 2e-3, k


def test_the_coarse_physics_stores_the_same_path(embodiment, coarse):
    fine, fast = _place(embodiment, human_first=False).path, _place(coarse, human_first=False).path
    assert fine.marks == fast.marks
    assert np.allclose(fine.points, fast.points, atol=1e-4)


def test_a_gesture_has_a_path_without_marks(coarse):
    coarse.reset(1)
    result = coarse.perform(get_action("visible_move_vertical"), HIGH)
    assert result.path is not None and len(result.path.points) > 10 and result.path.marks == {}
    zs = [p[2] for p in result.path.points]
    assert max(zs) - min(zs) > 0.05  # a visible vertical movement


def test_the_recorder_ticks_on_simulated_time():
    recorder = PathRecorder(hz=10.0)
    recorder.still(1.0, np.zeros(3))  # not started: nothing
    assert recorder.finish() is None
    recorder.start(2.0, np.array([0.1, 0.2, 0.3]))
    recorder.still(2.25, np.array([0.1, 0.2, 0.3]))  # ticks at 2.1 and 2.2
    recorder.mark("grasp", np.array([0.1, 0.2, 0.3]))
    path = recorder.finish()
    assert path.points == ((0.1, 0.2, 0.3),) * 3 and path.marks == {"grasp": (3, 0.1, 0.2, 0.3)}
