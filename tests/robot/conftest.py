"""One simulated Jaco2 for the whole session: loading is the expensive part, reset is cheap."""

from __future__ import annotations

from collections.abc import Iterator

import pybullet as p
import pytest

from robot import urdf
from robot.embodiment import PyBulletEmbodiment


@pytest.fixture(scope="session")
def embodiment() -> Iterator[PyBulletEmbodiment]:
    body = PyBulletEmbodiment(seed=0)
    body.setup()
    yield body
    body.close()


@pytest.fixture(scope="session")
def bare_arm() -> Iterator[tuple[int, int]]:
    """A client with only the arm (no scene), for kinematics checks."""
    client = p.connect(p.DIRECT)
    arm = p.loadURDF(str(urdf.asset_path()), useFixedBase=True, physicsClientId=client)
    yield client, arm
    p.disconnect(physicsClientId=client)


@pytest.fixture(scope="module")
def coarse() -> Iterator[PyBulletEmbodiment]:
    """The pilots' fast physics (30 Hz steps, memoised board perception)."""
    body = PyBulletEmbodiment(seed=0, physics_hz=30, memo_board=True)
    body.setup()
    yield body
    body.close()
