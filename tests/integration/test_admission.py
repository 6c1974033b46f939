"""The waiting room on the real stack with one live slot: the second participant's Start gives a
place and an expected wait, and their game starts by itself when the first game ends."""

from __future__ import annotations

import asyncio
import json
from collections.abc import Iterator

import pytest
import websockets

from studyapp.infra.capacity import WorkerPlan
from tests.integration.test_live_session import _recv, enroll, play, stored
from tests.stacks import LiveStack, private_stack

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def one_slot(tmp_path_factory) -> Iterator[LiveStack]:
    var = tmp_path_factory.mktemp("admissionvar")
    with private_stack(var, beat=True, plan=WorkerPlan(live=1, jobs=1, maintenance=1), env={
            "PERSONALAB_EMBODIMENT": "text", "PERSONALAB_VIEWER": "0", "PERSONALAB_LIVE_CAPACITY": "1"}) as stack:
        yield stack


def test_the_second_participant_waits_and_starts_by_itself(one_slot):
    live = one_slot
    first, second = enroll(live, "admission"), enroll(live, "admission")

    async def connect(token: str) -> websockets.ClientConnection:
        ws = await websockets.connect(f"ws://127.0.0.1:{live.port}/ws/p/{token}/session/",
                                      additional_headers={"Origin": live.base_url})
        assert (await _recv(ws))["type"] == "hello"
        await ws.send(json.dumps({"type": "sync", "last_seq": 0}))
        await ws.send(json.dumps({"type": "start"}))
        return ws

    async def until(ws: websockets.ClientConnection, wanted) -> dict:
        while True:
            msg = await _recv(ws, timeout=90)
            if wanted(msg):
                return msg

    async def scenario() -> tuple[dict, dict, dict]:
        ws_one = await connect(first["token"])
        await until(ws_one, lambda m: m["type"] == "event" and m["kind"] == "turn" and m["payload"]["turn"] == "human")
        async with await connect(second["token"]) as ws:  # the only slot is held: this one waits
            waiting = await until(ws, lambda m: m["type"] in ("waiting", "ack"))
            await ws_one.close()
            game_one = asyncio.create_task(play(live, first["token"], start=False))  # the first game goes on
            started = await until(ws, lambda m: m["type"] == "event" and m["kind"] == "status"
                                  and m["payload"]["status"] == "running")  # nobody presses anything
            one = await game_one
        return waiting, one, started

    waiting, one, started = asyncio.run(scenario())
    assert waiting["type"] == "waiting" and waiting["place"] == 1 and waiting["expected_wait_s"] > 0
    assert one["events"][-1]["payload"]["status"] == "questionnaire"
    assert "by" not in started["payload"]  # blinded: the page learns it runs, not who started it
    two = asyncio.run(play(live, second["token"], start=False))
    runs = [p for _, _, k, p in stored(live, second["session"])["events"] if k == "status" and p["status"] == "running"]
    assert runs[0]["by"] == "participant"  # started by itself for the participant, nobody pressed anything
    assert two["events"][-1]["payload"]["status"] == "questionnaire"
    assert stored(live, second["session"])["status"] == "questionnaire"
