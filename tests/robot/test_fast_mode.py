"""The pilots' coarse physics mode: same trajectories, same board outcomes, far fewer steps."""

from __future__ import annotations

import re

import numpy as np
import pytest

from cognition.actions import get_action
from cognition.parameters import BehaviourParameters
from robot import embodiment as emb
from robot.embodiment import ERR_PHYSICS_HZ, PyBulletEmbodiment

FAST = BehaviourParameters(velocity="high", acceleration="high", amplitude="low")
SLOW = BehaviourParameters(velocity="low", acceleration="low", amplitude="high", trajectory="indirect")
SCRIPT = (("pick_place_precise", 4, FAST), ("pick_place_wrong", 0, SLOW), ("replace_human", 8, FAST))


def _play(body: PyBulletEmbodiment, seed: int = 5) -> tuple[list[tuple[bool, int | None, str, float]], object]:
    body.reset(seed)
    outcomes = []
    for i, (action, cell, params) in enumerate(SCRIPT):
        r = body.perform(get_action(action), params, cell=cell)
        outcomes.append((r.ok, r.placed_cell, r.detail, r.duration_s))
        body.place_human_block((1, 3, 5)[i])
    return outcomes, body.observe_board()


def test_same_cells_same_perception_within_tolerance(embodiment, coarse):
    fine_out, fine_obs = _play(embodiment)
    fine_poses, fine_steps = embodiment.block_poses(), embodiment._steps
    coarse_out, coarse_obs = _play(coarse)
    assert coarse_obs == fine_obs
    assert [o[:3] for o in coarse_out] == [o[:3] for o in fine_out]
    for (*_, d_fine), (*_, d_coarse) in zip(fine_out, coarse_out, strict=True):
        assert d_coarse == pytest.approx(d_fine, abs=0.05)
    poses = coarse.block_poses()
    for name, (pos, _) in fine_poses.items():
        assert np.linalg.norm(np.subtract(poses[name][0], pos)) < 1.5e-3, name
    assert coarse._steps * 4 < fine_steps  # the point of the mode
    assert coarse.time_s == pytest.approx(embodiment.time_s, abs=0.1)
    assert len(coarse.trajectory) == coarse._steps  # one record per physics step: coarser


def test_coarse_mode_is_deterministic(coarse):
    """A fresh client per game (as pilots build them) replays a seed exactly; a reused client
    replays it to within contact-solver noise (restoreState keeps no warm-start cache)."""
    first = _play(coarse, seed=11)
    first_traj, first_poses = coarse.trajectory, coarse.block_poses()
    again = _play(coarse, seed=11)
    assert [o[:3] for o in again[0]] == [o[:3] for o in first[0]] and again[1] == first[1]
    for name, (pos, _) in coarse.block_poses().items():
        assert np.allclose(pos, first_poses[name][0], atol=2e-5)
    fresh = [PyBulletEmbodiment(seed=0, physics_hz=30) for _ in range(2)]
    try:
        runs = []
        for body in fresh:
            body.setup()
            runs.append((_play(body, seed=11), body.trajectory, body.block_poses()))
        assert runs[0] == runs[1]
        assert runs[0][0][1] == first[1] and len(runs[0][1]) == len(first_traj)
    finally:
        for body in fresh:
            body.close()


def test_board_is_rendered_only_when_the_scene_changed(coarse, monkeypatch):
    coarse.reset(0)
    renders = []
    real = coarse.render
    monkeypatch.setattr(coarse, "render", lambda *a, **k: renders.append(1) or real(*a, **k))
    empty = coarse.observe_board()
    assert coarse.observe_board() == empty and len(renders) == 1
    coarse.place_human_block(4)
    seen = coarse.observe_board()
    assert seen.cells[4] == "B" and len(renders) == 2
    coarse.perform(get_action("hide_gripper"), FAST)  # the arm moves, returns; no block moves
    assert coarse.observe_board() == seen


def test_physics_rate_must_divide_the_sample_rate():
    for bad in (0, -30, 100, 480):
        with pytest.raises(ValueError, match=re.escape(ERR_PHYSICS_HZ.split("{")[0])):
            PyBulletEmbodiment(physics_hz=bad)
    body = PyBulletEmbodiment(physics_hz=60)
    assert body.step_stride == 4 and body._carry_stride == 2
    assert PyBulletEmbodiment().step_stride == 1 and emb.SAMPLE_HZ == 240
