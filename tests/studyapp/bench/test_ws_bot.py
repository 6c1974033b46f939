"""The websocket bot against a tiny fake of the participant consumer: the protocol paths, fast.

The fake speaks the consumer's messages (hello, sync → replay + synced, start → ack, move → ack
or move_refused notice, bot_state) and plays a trivial robot, so a broken bot fails here in a
second instead of inside the minutes-long load test.
"""

from __future__ import annotations

import asyncio
import json
import random
import time
from typing import Any

import websockets

from studyapp.bench.ws_bot import WsBot, WsBotConfig
from studyapp.pilot.bot import BotProfile, SimulatedParticipant


class FakeSession:
    """One game: the robot takes the first free cell, the human clicks; events are numbered."""

    def __init__(self) -> None:
        self.events: list[dict[str, Any]] = []
        self.board = ["."] * 9
        self.turn = "robot"
        self.ws: Any = None
        self.bot_states: list[tuple[str, str]] = []
        self.refused = 0

    def text(self) -> str:
        b = "".join(self.board)
        return f"{b[:3]}/{b[3:6]}/{b[6:]}"

    async def emit(self, kind: str, payload: dict[str, Any]) -> None:
        event = {"type": "event", "seq": len(self.events) + 1, "attempt": 1, "t": 0.0, "kind": kind,
                 "payload": payload}
        self.events.append(event)
        if self.ws is not None:
            try:
                await self.ws.send(json.dumps({**event, "sent": time.time()}))
            except websockets.exceptions.ConnectionClosed:
                pass  # the browser reconnects and replays

    async def robot_turn(self) -> None:
        cell = self.board.index(".")
        self.board[cell] = "R"
        await self.emit("action", {"action": "pick_place_precise", "params": {"velocity": "high"}, "cell": cell})
        if "." not in self.board:
            await self.emit("status", {"status": "questionnaire", "reason": "board complete", "by": "worker"})
            return
        self.turn = "human"
        await self.emit("turn", {"turn": "human", "board": self.text()})

    async def handle(self, ws: Any) -> None:
        self.ws = ws
        await ws.send(json.dumps({"type": "hello", "session": {"personality": ""}}))
        async for raw in ws:
            msg = json.loads(raw)
            if msg["type"] == "sync":
                for event in self.events[msg["last_seq"]:]:
                    await ws.send(json.dumps(event))
                await ws.send(json.dumps({"type": "synced", "last_seq": len(self.events)}))
            elif msg["type"] == "start":
                await ws.send(json.dumps({"type": "ack", "what": "start"}))
                await self.emit("status", {"status": "running", "reason": "started", "by": "participant"})
                await self.robot_turn()
            elif msg["type"] == "move":
                cell = msg["cell"]
                if self.turn != "human" or self.board[cell] != ".":
                    self.refused += 1
                    await ws.send(json.dumps({"type": "notice", "kind": "move_refused", "cell": cell,
                                              "message": "taken"}))
                    continue
                await ws.send(json.dumps({"type": "ack", "what": "move", "cell": cell}))
                self.board[cell] = "B"
                self.turn = "robot"
                await self.emit("human_move", {"cell": cell, "valid": True, "board": self.text(), "reason": ""})
                await self.robot_turn()
            elif msg["type"] == "bot_state":
                self.bot_states.append((msg["emotion"], msg["attention"]))


async def _play(config: WsBotConfig) -> tuple[Any, FakeSession]:
    fake = FakeSession()
    async with websockets.serve(fake.handle, "127.0.0.1", 0) as server:
        port = server.sockets[0].getsockname()[1]
        bot = SimulatedParticipant(random.Random(1), profile=BotProfile(think_s=(0.01, 0.02), hesitation_rate=0))
        ws_bot = WsBot(f"ws://127.0.0.1:{port}", "tok123456", bot, origin="http://127.0.0.1",
                       config=config, rng=random.Random(2))
        run = await asyncio.wait_for(ws_bot.play(), timeout=30)
    return run, fake


def test_bot_plays_to_the_end_and_sees_every_event_once():
    run, fake = asyncio.run(_play(WsBotConfig(think_scale=1.0, misclick_rate=0.0)))
    assert run.errors == [] and run.final_status == "questionnaire"
    assert sorted(run.events) == [e["seq"] for e in fake.events] and run.wire_duplicates == 0
    assert run.moves_accepted == [e["payload"]["cell"] for e in fake.events if e["kind"] == "human_move"]
    assert len(run.moves_accepted) == 4 and len(run.ack_ms) == 4
    assert len(run.event_latency_ms) == len(fake.events)  # every event came live, with its sent stamp


def test_misclicks_are_refused_and_the_bot_chooses_again():
    run, fake = asyncio.run(_play(WsBotConfig(think_scale=1.0, misclick_rate=1.0)))
    assert run.errors == [] and run.final_status == "questionnaire"
    assert run.refused == fake.refused >= 3  # the first turn has only one taken cell to misclick
    assert len(run.moves_accepted) == 4


def test_dropped_connection_reconnects_replays_and_moves():
    run, fake = asyncio.run(_play(WsBotConfig(think_scale=1.0, misclick_rate=0.0, drop_after_turn=2)))
    assert run.errors == [] and run.final_status == "questionnaire" and run.reconnects == 1
    assert sorted(run.events) == [e["seq"] for e in fake.events]
    assert len(run.moves_accepted) == 4


def test_bot_state_follows_its_mood():
    run, fake = asyncio.run(_play(WsBotConfig(think_scale=1.0, misclick_rate=0.0)))
    assert run.bot_states == len(fake.bot_states)
    assert all(e in ("neutral", "happy", "sad", "surprise", "disgust", "fear", "anger") and a in (
        "attentive", "distracted") for e, a in fake.bot_states)
