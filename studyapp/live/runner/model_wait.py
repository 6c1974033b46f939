"""A real session's robot is the trained Personality Generator: until it exists, the game waits.

On the first start the generator trains in the background (``infra.model_training``); a session
started meanwhile keeps its worker and heartbeat, tells the participant's page every few seconds
that the robot is getting ready (with the training's progress), and starts by itself once the model
is written. A failed (or never started) training, or a wait past ``PERSONALAB_MODEL_WAIT_S``, makes
the session ``interrupted`` with the robot "not available", restartable once a model exists.
Pilots keep the old choice (the model if trained, else the rule mapping, named in their report),
and ``PERSONALAB_GENERATOR=rules`` asks for the rule mapping explicitly (tests, a rules-only study).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from cognition.generator import RuleBasedGenerator
from cognition.parameters import ParameterGenerator
from studyapp.infra.model_training import model_readiness
from studyapp.live import bus as events_bus
from studyapp.live.runner.config import LiveConfig
from studyapp.live.runner.edges import shared_generator
from studyapp.live.runner.threads import Heartbeat

NOTICE_EVERY_S = 3.0
REASON_UNAVAILABLE = "the robot is not available: its Personality Generator {why}"
WHY_FAILED = "could not be trained ({error})"
WHY_ABSENT = "is not trained and no training is running"
WHY_TIMEOUT = "was still training after {seconds:.0f} s"


class RobotUnavailable(Exception):  # noqa: N818 - the reason a session cannot start, said in words
    """The trained model does not exist and will not come in time."""


def robot_generator(session_id: int, worker: str, *, config: LiveConfig, pilot: bool,
                    lost: threading.Event) -> ParameterGenerator | None:
    """The Personality Generator this session plays with, waiting for the model if need be;
    None when the session stopped being ours meanwhile (aborted, taken over)."""
    if config.generator == "rules":
        return RuleBasedGenerator()
    if pilot or model_readiness()[0] == "ready":
        return shared_generator()
    heartbeat = Heartbeat(session_id, worker, config.heartbeat_s, lost)
    heartbeat.start()
    try:
        ready = _wait_for_model(session_id, config.model_wait_s, lost.is_set, config.poll_s)
    finally:
        heartbeat.stopped.set()
        heartbeat.join()
    return shared_generator() if ready else None


def _wait_for_model(session_id: int, limit_s: float, stopped: Callable[[], bool], poll_s: float) -> bool:
    """Poll the training's status, telling the page; True once the model exists."""
    deadline, last_notice = time.monotonic() + limit_s, 0.0
    while not stopped():
        state, status = model_readiness()
        if state == "ready":
            return True
        if state in ("failed", "absent"):
            why = WHY_FAILED.format(error=status.error) if state == "failed" and status else WHY_ABSENT
            _notice(session_id, "robot_unavailable")
            raise RobotUnavailable(REASON_UNAVAILABLE.format(why=why))
        if time.monotonic() > deadline:
            _notice(session_id, "robot_unavailable")
            raise RobotUnavailable(REASON_UNAVAILABLE.format(why=WHY_TIMEOUT.format(seconds=limit_s)))
        if time.monotonic() - last_notice >= NOTICE_EVERY_S:
            assert status is not None
            _notice(session_id, "robot_getting_ready", fraction=status.fraction, eta_s=status.eta_s)
            last_notice = time.monotonic()
        time.sleep(max(poll_s, 0.2))
    return False


def _notice(session_id: int, kind: str, **fields: object) -> None:
    events_bus.publish_notice(session_id, {"kind": kind, **fields})
