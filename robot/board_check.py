"""Randomised board scenes: how well the camera + OpenCV pipeline reads the board.

Used by the tests and the bench. Each trial moves the board and the camera a little, changes the
light, puts blocks in random cells (some deliberately misplaced) and compares what perception reads
with the truth. The embodiment is reset afterwards, so trials leave no trace.
"""

from __future__ import annotations

import dataclasses
import math
import random
import time
from dataclasses import dataclass

import pybullet as p

from cognition.embodiment import BoardObservation, Colour
from cognition.perception.board import read_board
from robot.camera import Lighting
from robot.embodiment import PyBulletEmbodiment
from robot.scene import N_STOCK

BOARD_SHIFT_M = 0.01
BOARD_YAW_RAD = math.radians(2.0)
CAMERA_SHIFT_M = 0.015
MISPLACED_M = (0.024, 0.030)
ALIGNED_JITTER_M = 0.003


@dataclass(frozen=True)
class TrialResult:
    """Truth vs. perception for one randomised frame."""

    truth: BoardObservation
    seen: BoardObservation
    perception_ms: float

    @property
    def cells_correct(self) -> int:
        """How many of the 9 cells perception got right (colour or empty)."""
        return sum(a == b for a, b in zip(self.truth.cells, self.seen.cells, strict=True))


def random_lighting(rng: random.Random) -> Lighting:
    """Light from anywhere above, tinted, with varied ambient/diffuse balance, sometimes shadows."""
    az, el = rng.uniform(0, 2 * math.pi), rng.uniform(math.radians(35), math.radians(90))
    return Lighting(
        direction=(math.cos(az) * math.cos(el), math.sin(az) * math.cos(el), math.sin(el)),
        colour=(rng.uniform(0.8, 1.0), rng.uniform(0.8, 1.0), rng.uniform(0.8, 1.0)),
        ambient=rng.uniform(0.35, 0.8), diffuse=rng.uniform(0.2, 0.6),
        specular=rng.uniform(0.0, 0.2), shadow=rng.random() < 0.3,
    )


def random_trial(body: PyBulletEmbodiment, rng: random.Random) -> TrialResult:
    """Arrange one random scene in `body`, read it, and restore the scene."""
    c = body.client
    nominal = body.layout
    layout = dataclasses.replace(
        nominal,
        board_centre=(nominal.board_centre[0] + rng.uniform(-BOARD_SHIFT_M, BOARD_SHIFT_M),
                      nominal.board_centre[1] + rng.uniform(-BOARD_SHIFT_M, BOARD_SHIFT_M)),
        board_yaw=rng.uniform(-BOARD_YAW_RAD, BOARD_YAW_RAD),
    )
    bx, by = layout.board_centre
    p.resetBasePositionAndOrientation(body.bodies.board, (bx, by, 0.0),
                                      p.getQuaternionFromEuler((0, 0, layout.board_yaw)),
                                      physicsClientId=c)
    cells: list[Colour | None] = [None] * 9
    misaligned: list[int] = []
    used = {"R": 0, "B": 0}
    half = layout.block_size / 2
    try:
        for cell in range(9):
            if rng.random() < 0.4:
                continue
            colour: Colour = rng.choice(("R", "B"))
            if used[colour] >= N_STOCK:
                colour = "B" if colour == "R" else "R"
            name = layout.block_name(colour, used[colour])
            used[colour] += 1
            x, y, top = layout.cell_centre(cell)
            if rng.random() < 0.25:
                r, a = rng.uniform(*MISPLACED_M), rng.uniform(0, 2 * math.pi)
                misaligned.append(cell)
            else:
                r, a = rng.uniform(0, ALIGNED_JITTER_M), rng.uniform(0, 2 * math.pi)
            yaw = layout.board_yaw + rng.uniform(-0.3, 0.3)
            p.resetBasePositionAndOrientation(
                body.bodies.blocks[name], (x + r * math.cos(a), y + r * math.sin(a), top + half),
                p.getQuaternionFromEuler((0, 0, yaw)), physicsClientId=c)
            cells[cell] = colour
        cam = dataclasses.replace(  # perception's own window, on a camera that was bumped
            body.board_camera,
            eye=tuple(v + rng.uniform(-CAMERA_SHIFT_M, CAMERA_SHIFT_M) for v in body.camera.eye),
            target=tuple(v + rng.uniform(-CAMERA_SHIFT_M, CAMERA_SHIFT_M)
                         for v in body.camera.target),
        )
        image = body.render(cam, random_lighting(rng))
        t0 = time.perf_counter()
        seen = read_board(image, body.calibration).observation
        ms = (time.perf_counter() - t0) * 1e3
    finally:
        bx, by = nominal.board_centre
        p.resetBasePositionAndOrientation(body.bodies.board, (bx, by, 0.0),
                                          p.getQuaternionFromEuler((0, 0, nominal.board_yaw)),
                                          physicsClientId=c)
        body.reset(0)
    truth = BoardObservation(cells=tuple(cells), misaligned=tuple(sorted(misaligned)))
    return TrialResult(truth, seen, ms)


def run_trials(body: PyBulletEmbodiment, n: int, seed: int = 0) -> list[TrialResult]:
    """n independent random trials, reproducible from `seed`."""
    rng = random.Random(seed)
    return [random_trial(body, rng) for _ in range(n)]
