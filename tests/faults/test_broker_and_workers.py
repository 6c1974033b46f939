"""Nothing stays running without a worker, on the real stack: no live worker → the queued session
is interrupted within the bound; the broker down at Start → back to scheduled, told in words, and
Start works once the broker is back."""

from __future__ import annotations

import asyncio
import json
import time

import pytest
import websockets

from studyapp.live.lifecycle import LAUNCH_QUEUE_DOWN, REASON_NEVER_CLAIMED, REASON_QUEUE_DOWN
from tests.faults.conftest import FAULT_ENV, FAULT_PLAN, kill
from tests.integration.test_live_session import _recv, enroll, stored
from tests.stacks import LiveStack, wait_for

pytestmark = pytest.mark.integration

UNCLAIMED_S = float(FAULT_ENV["PERSONALAB_UNCLAIMED_S"])
CHECK_EVERY_S = 10.0


async def _connect(live: LiveStack, token: str) -> websockets.ClientConnection:
    ws = await websockets.connect(f"ws://127.0.0.1:{live.port}/ws/p/{token}/session/",
                                  additional_headers={"Origin": live.base_url})
    assert (await _recv(ws))["type"] == "hello"
    return ws


async def _start(live: LiveStack, token: str) -> dict:
    """Press Start; the first answer that is not an event (ack or error)."""
    ws = await _connect(live, token)
    try:
        await ws.send(json.dumps({"type": "start"}))
        while True:
            msg = await _recv(ws, timeout=60)
            if msg["type"] in ("ack", "error"):
                return msg
    finally:
        await ws.close()


def test_a_session_no_live_worker_takes_is_interrupted_within_the_bound(faulty):
    who = enroll(faulty, "faults-unclaimed")
    kill(faulty, "worker-live")
    try:
        assert asyncio.run(_start(faulty, who["token"])) == {"type": "ack", "what": "start"}
        t0 = time.monotonic()
        data = wait_for(lambda: (d := stored(faulty, who["session"]))["status"] == "interrupted" and d,
                        timeout=UNCLAIMED_S + 2 * CHECK_EVERY_S + 10, step=0.5)
        assert data, "the unclaimed session must not stay running"
        assert time.monotonic() - t0 <= UNCLAIMED_S + 2 * CHECK_EVERY_S + 10
        last = data["events"][-1]
        assert last[2] == "status" and last[3]["reason"] == REASON_NEVER_CLAIMED.format(seconds=UNCLAIMED_S)
        assert [s for s, *_ in data["events"]] == list(range(1, len(data["events"]) + 1))
    finally:
        faulty.stack.start_worker(name="worker-live", concurrency=FAULT_PLAN.live, queues=("live",))


LAUNCH = """
from studyapp.errors import StudyError
from studyapp.live import lifecycle
from studyapp.models import Session
try:
    lifecycle.session_launch(session=Session.objects.get(pk={sid}))
    out = "launched"
except StudyError as exc:
    out = exc.message
"""


def test_start_while_the_broker_is_down_is_undone_and_said_in_words(faulty):
    """With the embedded Redis gone the participant's websocket is gone too (the page says the
    connection is lost and keeps reconnecting), so Start is pressed here through the very service
    the consumer calls, in a process of its own against the dead broker."""
    who = enroll(faulty, "faults-broker")
    kill(faulty, "redis")
    try:
        t0 = time.monotonic()
        answer = faulty.py(LAUNCH.format(sid=who["session"]), timeout=120)
        said_in_s = time.monotonic() - t0
    finally:
        faulty.stack.start_redis()
    assert answer == LAUNCH_QUEUE_DOWN
    assert said_in_s < 60, said_in_s
    data = stored(faulty, who["session"])
    assert data["status"] == "scheduled" and data["worker"] == ""
    assert [(p["status"], p["reason"]) for _, _, k, p in data["events"] if k == "status"] == [
        ("running", "started"), ("scheduled", REASON_QUEUE_DOWN)]

    # the broker is back: the page reconnects and the same Start now runs the game
    answer = wait_for(lambda: (a := _start_or_none(faulty, who["token"])) and a.get("type") == "ack" and a,
                      timeout=60, step=2.0)
    assert answer == {"type": "ack", "what": "start"}, answer
    claimed = wait_for(lambda: stored(faulty, who["session"])["worker"], timeout=60, step=0.5)
    assert claimed, "a worker reconnected to the broker and took the session"


def _start_or_none(live: LiveStack, token: str) -> dict | None:
    try:
        return asyncio.run(_start(live, token))
    except (OSError, websockets.exceptions.WebSocketException):
        return None  # daphne's channel layer is still reconnecting
