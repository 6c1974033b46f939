"""A live session's deployment knobs, and the signal that stops a run without failing it."""

from __future__ import annotations

import os
from dataclasses import dataclass

ERR_LOST = "another worker took over this session"
ERR_ABORTED = "the experimenter aborted the session: {reason}"


@dataclass(frozen=True)
class LiveConfig:
    """Deployment knobs of live sessions (environment, so tests and benches can change them)."""

    embodiment: str = "pybullet"      # pybullet | text
    viewer: bool = True
    planner: str = "kairos"
    heartbeat_s: float = 5.0
    stale_after_s: float = 30.0       # a worker silent this long is dead: its session is interrupted
    unclaimed_after_s: float = 120.0  # a queued session no worker claimed this long is interrupted
    poll_s: float = 0.25
    text_pace: float = 0.0            # text embodiment: wall seconds per simulated second
    realtime: bool = True             # pybullet: pace the arm to the wall clock
    physics_hz: float = 240.0         # pybullet: physics rate (pilots: a coarse divisor of 240)
    memo_board: bool = False          # pybullet: re-render the board only if the scene changed
    generator: str = "model"          # model (real sessions wait for the trained one) | rules (explicit)
    model_wait_s: float = 1800.0      # how long a session waits for the generator's first training

    @classmethod
    def from_env(cls) -> LiveConfig:
        """Read PERSONALAB_EMBODIMENT, _VIEWER, _PLANNER, _HEARTBEAT_S, _STALE_S, _UNCLAIMED_S, _TEXT_PACE,
        _REALTIME,
        _GENERATOR, _MODEL_WAIT_S."""
        env = os.environ
        return cls(
            embodiment=env.get("PERSONALAB_EMBODIMENT", "pybullet"),
            viewer=env.get("PERSONALAB_VIEWER", "1") != "0",
            planner=env.get("PERSONALAB_PLANNER", "kairos"),
            heartbeat_s=float(env.get("PERSONALAB_HEARTBEAT_S", "5")),
            stale_after_s=float(env.get("PERSONALAB_STALE_S", "30")),
            unclaimed_after_s=float(env.get("PERSONALAB_UNCLAIMED_S", "120")),
            text_pace=float(env.get("PERSONALAB_TEXT_PACE", "0")),
            realtime=env.get("PERSONALAB_REALTIME", "1") != "0",
            generator=env.get("PERSONALAB_GENERATOR", "model"),
            model_wait_s=float(env.get("PERSONALAB_MODEL_WAIT_S", "1800")),
        )


class SessionStopped(Exception):  # noqa: N818 - a control-flow signal, not an error
    """The session must stop now (aborted, taken over); the runner unwinds without failing."""
