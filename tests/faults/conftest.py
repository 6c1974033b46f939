"""The fault suite's stack and the faults it injects: real processes killed, restarted or locked.

Each test module gets its own private stack (bundled Redis, one worker per queue as ``make run``
starts them, daphne) with the text embodiment and short liveness bounds, so a fault is noticed in
seconds. Helpers here kill and restart the stack's own children by their process group only.
"""

from __future__ import annotations

import asyncio
import json
import os
import signal
import subprocess
import time
from collections.abc import Callable, Iterator
from typing import Any

import pytest
import websockets

from studyapp.infra.capacity import WorkerPlan
from tests.integration.test_live_session import _recv, legal_cell
from tests.stacks import LiveStack, private_stack

FAULT_ENV = {"PERSONALAB_EMBODIMENT": "text", "PERSONALAB_HEARTBEAT_S": "1", "PERSONALAB_STALE_S": "4",
             "PERSONALAB_UNCLAIMED_S": "6", "PERSONALAB_VIEWER": "0"}
FAULT_PLAN = WorkerPlan(live=2, jobs=1, maintenance=1)


@pytest.fixture(scope="module")
def faulty(tmp_path_factory, request) -> Iterator[LiveStack]:
    """A private stack to break (module-scoped: the faults of one module share it); a module may
    change the knobs with ``STACK_ENV``."""
    var = tmp_path_factory.mktemp("faultvar")
    env = {**FAULT_ENV, **getattr(request.module, "STACK_ENV", {})}
    with private_stack(var, beat=True, plan=FAULT_PLAN, env=env) as stack:
        yield stack


def child(live: LiveStack, name: str) -> subprocess.Popen[bytes]:
    """The stack's newest child called ``name``."""
    return [p for n, p in live.stack.procs if n == name][-1]


def kill(live: LiveStack, name: str) -> None:
    """``kill -9`` one child's process group (the worker and its pool), and forget it."""
    proc = child(live, name)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    live.stack.procs[:] = [(n, p) for n, p in live.stack.procs if p is not proc]


async def play_reconnecting(live: LiveStack, token: str, *, fault_at_turn: int | None = None,
                            fault: Callable[[], object] | None = None, start: bool = True,
                            attempt: int = 1, timeout: float = 240.0) -> dict[str, Any]:
    """Play like the participant's page (static/js/session.js): on a dropped socket reconnect with
    back-off, ``sync`` from the last seq seen and answer the turn still open. ``fault`` runs (in a
    thread) when human turn number ``fault_at_turn`` arrives, before it is answered."""
    url = f"ws://127.0.0.1:{live.port}/ws/p/{token}/session/"
    seen: list[dict[str, Any]] = []
    state: dict[str, Any] = {"last_seq": 0, "turns": 0, "reconnects": 0, "duplicates": 0, "open_turn": None}
    deadline = time.monotonic() + timeout
    retry = 0
    while time.monotonic() < deadline:
        try:
            async with websockets.connect(url, additional_headers={"Origin": live.base_url}) as ws:
                assert (await _recv(ws))["type"] == "hello"
                retry = 0
                await ws.send(json.dumps({"type": "sync", "last_seq": state["last_seq"]}))
                if start:
                    await ws.send(json.dumps({"type": "start"}))
                    start = False
                while time.monotonic() < deadline:
                    msg = await _recv(ws, timeout=max(1.0, deadline - time.monotonic()))
                    if msg["type"] == "synced" and state["open_turn"] is not None:
                        await ws.send(json.dumps({"type": "move", "cell": legal_cell(state["open_turn"])}))
                    if msg["type"] == "error":
                        raise AssertionError(msg)
                    if msg["type"] != "event":
                        continue
                    if msg["seq"] <= state["last_seq"]:
                        state["duplicates"] += 1
                        continue
                    state["last_seq"] = msg["seq"]
                    seen.append(msg)
                    kind, payload = msg["kind"], msg["payload"]
                    if msg["attempt"] < attempt:
                        continue
                    if kind == "human_move":
                        state["open_turn"] = None
                    if kind == "status" and payload["status"] in ("questionnaire", "aborted", "interrupted"):
                        return {"events": seen, **state}
                    if kind == "turn" and payload["turn"] == "human":
                        state["turns"] += 1
                        state["open_turn"] = payload["board"]
                        if fault is not None and state["turns"] == fault_at_turn:
                            await asyncio.to_thread(fault)
                        await ws.send(json.dumps({"type": "move", "cell": legal_cell(payload["board"])}))
        except (OSError, TimeoutError, websockets.exceptions.WebSocketException):
            state["reconnects"] += 1
            await asyncio.sleep(min(10.0, 0.5 * 2 ** retry))
            retry += 1
    raise AssertionError(f"the game did not end within {timeout:.0f} s: {state}")


def visible_seqs(data: dict) -> list[int]:
    """The stored events' seqs a participant's page receives: its projection (hidden kinds leave gaps)."""
    from studyapp.live.projection import participant_event

    return [seq for seq, _, kind, payload in data["events"]
            if participant_event({"seq": seq, "kind": kind, "payload": payload}) is not None]
