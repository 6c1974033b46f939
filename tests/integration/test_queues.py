"""Separate queues on the real stack: with every live slot held by a game, an export still runs and
the periodic check still answers — the workers are started exactly as ``make run`` starts them
(one per queue, ``Stack.start_workers``), here with one live slot."""

from __future__ import annotations

import asyncio
import json
import time
from collections.abc import Iterator

import pytest
import websockets

from studyapp.infra.capacity import WorkerPlan
from tests.integration.test_live_session import _recv, enroll, stored
from tests.stacks import LiveStack, private_stack, wait_for

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def one_slot(tmp_path_factory) -> Iterator[LiveStack]:
    var = tmp_path_factory.mktemp("queuesvar")
    with private_stack(var, beat=True, plan=WorkerPlan(live=1, jobs=1, maintenance=1), env={
            "PERSONALAB_EMBODIMENT": "text", "PERSONALAB_HEARTBEAT_S": "1", "PERSONALAB_STALE_S": "4",
            "PERSONALAB_VIEWER": "0", "PERSONALAB_UNCLAIMED_S": "600"}) as stack:
        yield stack


async def _start(live: LiveStack, token: str) -> websockets.ClientConnection:
    ws = await websockets.connect(f"ws://127.0.0.1:{live.port}/ws/p/{token}/session/",
                                  additional_headers={"Origin": live.base_url})
    assert (await _recv(ws))["type"] == "hello"
    await ws.send(json.dumps({"type": "start"}))
    return ws


EXPORT = """
from studyapp.data import jobs
from studyapp.models import Study
status = jobs.export_enqueue(study=Study.objects.get(slug={slug!r}), include_pilot=True, include_excluded=True,
                             user=None)
out = status.id
"""
JOB = "from studyapp.data import jobs\ns = jobs.job_status(job_id={job!r})\nout = [s.state, s.error]"
CHECK = """
from studyapp.infra import queue
out = queue.task(queue.CHECK_INTERRUPTED).apply_async().get(timeout=30)
"""


def test_a_job_and_the_checks_run_while_every_live_slot_is_taken(one_slot):
    live = one_slot
    first, second = enroll(live, "queues"), enroll(live, "queues")

    async def scenario() -> None:
        ws1 = await _start(live, first["token"])
        try:
            claimed = wait_for(lambda: stored(live, first["session"])["worker"], timeout=60)
            assert claimed, "the only live slot takes game 1"
            ws2 = await _start(live, second["token"])
            try:
                time.sleep(3)
                assert stored(live, second["session"])["worker"] == "", "game 2 waits: no live slot is free"
                job = live.py(EXPORT.format(slug="queues"))
                state = wait_for(lambda: (s := live.py(JOB.format(job=job)))[0] in ("SUCCESS", "FAILURE") and s,
                              timeout=120, step=1.0)
                assert state and state[0] == "SUCCESS", state
                assert live.py(CHECK) == []  # the periodic check is served too, and interrupts nothing
                assert stored(live, first["session"])["status"] == "running"
            finally:
                await ws2.close()
        finally:
            await ws1.close()

    asyncio.run(scenario())
    logs = {p.name: p.read_text(errors="replace") for p in (live.var / "logs").glob("worker-*.log")}
    assert set(logs) == {"worker-live.log", "worker-jobs.log", "worker-maintenance.log"}
    received = "Task {name}["
    assert received.format(name="studyapp.build_export") in logs["worker-jobs.log"]
    assert received.format(name="studyapp.run_session") in logs["worker-live.log"]
    assert received.format(name="studyapp.check_interrupted") in logs["worker-maintenance.log"]
    for other in ("worker-jobs.log", "worker-maintenance.log"):
        assert received.format(name="studyapp.run_session") not in logs[other]
