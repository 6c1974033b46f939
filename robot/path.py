"""The end effector's path of one action, sampled at a fixed rate for the session record.

The arm follows its planned joint trajectory exactly (it is a kinematic puppet), so the path is
read from the plan by forward kinematics at every tick, whatever rate the physics runs at: a
pilot stepping physics at 30 Hz stores the same 20 Hz path as a live session at 240 Hz.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from cognition.embodiment import MotionPath
from robot import kinematics

PATH_HZ = 20.0
#: millimetre resolution: the path is a manipulation check, not a replay
DECIMALS = 4

Point = tuple[float, float, float]


def _point(xyz: NDArray[np.float64] | tuple[float, float, float]) -> Point:
    return (round(float(xyz[0]), DECIMALS), round(float(xyz[1]), DECIMALS), round(float(xyz[2]), DECIMALS))


class PathRecorder:
    """Collects one action's path: ticks at t0, t0 + 1/hz, … of simulated time."""

    def __init__(self, hz: float = PATH_HZ) -> None:
        self.hz = hz
        self._period = 1.0 / hz
        self._t0 = 0.0
        self._points: list[Point] = []
        self._marks: dict[str, tuple[int, float, float, float]] = {}
        self.active = False

    def start(self, t: float, ee: NDArray[np.float64]) -> None:
        """A new action begins at simulated time `t` with the end effector at `ee`."""
        self._t0 = t
        self._points = [_point(ee)]
        self._marks = {}
        self.active = True

    def _next_tick(self) -> float:
        return self._t0 + len(self._points) * self._period

    def _ticks_until(self, t_end: float) -> int:
        """How many ticks fall in (last recorded tick, t_end]."""
        if not self.active:
            return 0
        return max(0, math.floor((t_end - self._t0) * self.hz + 1e-9) + 1 - len(self._points))

    def move(self, t_start: float, dt: float, q: NDArray[np.float64]) -> None:
        """The arm plays joint samples `q[i]` at `t_start + i*dt` (q[0] is where it is now)."""
        n = self._ticks_until(t_start + (len(q) - 1) * dt)
        if n == 0:
            return
        first = self._next_tick()
        times = first + np.arange(n) * self._period
        idx = np.clip(np.ceil((times - t_start) / dt - 1e-9).astype(int), 0, len(q) - 1)
        self._points.extend(_point(xyz) for xyz in kinematics.fk_positions(q[idx]))

    def still(self, t_end: float, ee: NDArray[np.float64]) -> None:
        """The end effector stays at `ee` until `t_end` (gripping, holding, settling)."""
        n = self._ticks_until(t_end)
        self._points.extend([_point(ee)] * n)

    def mark(self, name: str, ee: NDArray[np.float64]) -> None:
        """Name this moment (e.g. "grasp"): the index of the next point, and where the hand is."""
        if self.active:
            x, y, z = _point(ee)
            self._marks[name] = (len(self._points), x, y, z)

    def finish(self) -> MotionPath | None:
        """The action's path; None when nothing was recorded."""
        if not self.active:
            return None
        self.active = False
        return MotionPath(hz=self.hz, points=tuple(self._points), marks=dict(self._marks))
