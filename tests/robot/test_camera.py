"""The overhead camera + OpenCV pipeline reads randomised simulated boards (≥ 99 % of cells)."""

from __future__ import annotations

import numpy as np

from robot.board_check import run_trials
from robot.camera import OverheadCamera, calibrate
from robot.scene import SceneLayout


def test_render_is_an_rgb_frame(embodiment):
    embodiment.reset(0)
    image = embodiment.render()
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8


def test_calibration_corners_frame_the_board():
    cam, lay = OverheadCamera(), SceneLayout()
    cal = calibrate(cam, lay)
    corners = np.array(cal.corners_px)
    assert np.allclose(corners.mean(axis=0), (cam.width / 2, cam.height / 2), atol=1.0)
    assert corners[0, 0] < corners[1, 0] and corners[0, 1] < corners[3, 1]  # row 0 at the top


def test_perception_accuracy_on_randomised_scenes(embodiment):
    trials = run_trials(embodiment, n=24, seed=2026)
    cells = sum(t.cells_correct for t in trials)
    assert cells / (9 * len(trials)) >= 0.99
    misalign_right = sum(set(t.truth.misaligned) == set(t.seen.misaligned) for t in trials)
    assert misalign_right / len(trials) >= 0.9
    assert any(t.truth.misaligned for t in trials)


def test_board_window_is_the_same_pixels_as_the_whole_frame(embodiment):
    """Perception renders only its search window: an exact crop of the full frame, far fewer pixels."""
    embodiment.reset(3)
    embodiment.place_human_block(0)
    embodiment.place_human_block(8)
    u0, v0, w, h = embodiment.board_camera.roi
    full, window = embodiment.render(), embodiment.render(embodiment.board_camera)
    assert window.shape == (h, w, 3) and w * h < 0.7 * full.shape[0] * full.shape[1]
    assert np.array_equal(full[v0:v0 + h, u0:u0 + w], window)
    corners = np.array(embodiment.calibration.corners_px)  # the calibration speaks the window's pixels
    assert np.allclose(corners, np.array(calibrate(OverheadCamera(), SceneLayout()).corners_px) - (u0, v0))
    assert embodiment.observe_board().cells[0] == "B" and embodiment.observe_board().cells[8] == "B"


def test_a_camera_that_misses_the_board_says_so():
    import dataclasses

    import pytest

    from robot.camera import ERR_OUT_OF_VIEW, board_camera

    away = dataclasses.replace(OverheadCamera(), target=(3.0, 3.0, 0.0), eye=(3.0, 3.0, 0.95))
    with pytest.raises(ValueError, match=ERR_OUT_OF_VIEW.split(":")[0]):
        board_camera(away, SceneLayout(), 0.15)
