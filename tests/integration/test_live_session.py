"""Live sessions on the real stack: a whole game through the participant websocket, the viewer
proxy's token check, and a worker killed mid-session (interrupted → restarted cleanly).

The stack is the one ``live_stack`` starts (bundled Redis, Celery worker, daphne) with the live
knobs a test needs: the text embodiment (no physics: the game's pace is the clicks'), a fast
heartbeat, and beat inside the worker so stale sessions are noticed within seconds.
"""

from __future__ import annotations

import asyncio
import json
import os
import signal
import time
from collections.abc import Iterator

import httpx
import pytest
import websockets

from tests.stacks import LiveStack, module_stack

pytestmark = pytest.mark.integration

GAME_TIMEOUT_S = 240


@pytest.fixture(scope="module")
def live(tmp_path_factory) -> Iterator[LiveStack]:
    with module_stack(tmp_path_factory.mktemp("livevar"), beat=True, env={
            "PERSONALAB_EMBODIMENT": "text", "PERSONALAB_HEARTBEAT_S": "1", "PERSONALAB_STALE_S": "4",
            "PERSONALAB_VIEWER": "1"}) as stack:
        yield stack


ENROLL = """
from django.utils import timezone
from studyapp.design import services
from studyapp.models import Study, Session
slug = {slug!r}
study = Study.objects.filter(slug=slug).first() or services.study_create(
    name=slug, slug=slug, seed=3, status=Study.Status.OPEN, sessions_per_participant=1, participants_per_condition=4)
Study.objects.filter(pk=study.pk).update(human_turn_reminder_s=2, human_turn_timeout_s=600)
p = services.participant_enroll(study=study)
p.consent_at = timezone.now(); p.demographics_at = timezone.now(); p.status = "active"; p.save()
s = p.sessions.order_by("index").first()
out = {{"token": p.token, "session": s.pk, "verbal": p.condition.verbal}}
"""

EVENTS = """
from studyapp.models import Session, SessionEvent
from studyapp.live import events as event_schema
s = Session.objects.get(pk={sid})
rows = list(SessionEvent.objects.filter(session=s).order_by("seq").values("seq", "attempt", "kind", "payload"))
for r in rows:
    event_schema.validate(r["kind"], r["payload"])
out = {{"status": s.status, "attempt": s.attempt, "seed": s.seed, "worker": s.worker,
       "events": [[r["seq"], r["attempt"], r["kind"], r["payload"]] for r in rows]}}
"""


def enroll(live: LiveStack, slug: str) -> dict:
    return live.py(ENROLL.format(slug=slug))


def stored(live: LiveStack, session_id: int) -> dict:
    return live.py(EVENTS.format(sid=session_id))


def visible_seqs(events: list) -> list[int]:
    """The stored events' seqs a participant receives (the blinding projection keeps them)."""
    from studyapp.live.projection import participant_event

    return [seq for seq, attempt, kind, payload in events
            if participant_event({"seq": seq, "attempt": attempt, "t": 0.0, "kind": kind, "payload": payload})]


def legal_cell(board: str) -> int:
    from cognition.game import GamePlayer, parse_board

    cells = parse_board(board)
    game = GamePlayer(cells)
    legal = game.legal_cells("B")
    return legal[0] if legal else [i for i, c in enumerate(cells) if c is None][0]


async def _recv(ws, timeout: float = 60) -> dict:
    return json.loads(await asyncio.wait_for(ws.recv(), timeout=timeout))


async def play(live: LiveStack, token: str, *, start: bool = True, stop_after_turns: int | None = None,
               drop_after_turns: int | None = None, attempt: int = 1) -> dict:
    """Play through the websocket; returns what the browser saw."""
    url = f"ws://127.0.0.1:{live.port}/ws/p/{token}/session/"
    headers = {"Origin": live.base_url}
    seen: list[dict] = []
    notices: list[dict] = []
    turns = 0
    refused_once = False
    last_seq = 0
    deadline = time.monotonic() + GAME_TIMEOUT_S
    ws = await websockets.connect(url, additional_headers=headers)
    try:
        hello = await _recv(ws)
        assert hello["type"] == "hello" and "status" in hello["session"]
        assert "personality" not in hello["session"]  # the manipulation is never shown to the participant
        await ws.send(json.dumps({"type": "sync", "last_seq": 0}))
        if start:
            await ws.send(json.dumps({"type": "start"}))
        while time.monotonic() < deadline:
            msg = await _recv(ws, timeout=max(1.0, deadline - time.monotonic()))
            if msg["type"] == "event":
                assert msg["seq"] > last_seq, "events arrive in order, never twice"
                last_seq = msg["seq"]
                seen.append(msg)
                kind, payload = msg["kind"], msg["payload"]
                if msg["attempt"] < attempt:
                    continue  # a replay of an earlier attempt: history, not this game
                if kind == "status" and payload["status"] in ("questionnaire", "aborted", "interrupted"):
                    break
                if kind == "turn" and payload["turn"] == "human":
                    turns += 1
                    if stop_after_turns is not None and turns > stop_after_turns:
                        return {"events": seen, "notices": notices, "turns": turns, "last_seq": last_seq}
                    if drop_after_turns is not None and turns == drop_after_turns:
                        await ws.close()  # the connection drops; reconnect must lose nothing
                        await asyncio.sleep(0.5)
                        ws = await websockets.connect(url, additional_headers=headers)
                        assert (await _recv(ws))["type"] == "hello"
                        await ws.send(json.dumps({"type": "sync", "last_seq": last_seq}))
                    board = payload["board"]
                    if not refused_once:
                        refused_once = True
                        taken = [i for i, c in enumerate(board.replace("/", "")) if c != "."]
                        await ws.send(json.dumps({"type": "move", "cell": taken[0] if taken else 42}))
                    await ws.send(json.dumps({"type": "move", "cell": legal_cell(board)}))
            elif msg["type"] == "notice":
                notices.append(msg)
            elif msg["type"] == "error":
                raise AssertionError(msg)
        return {"events": seen, "notices": notices, "turns": turns, "last_seq": last_seq}
    finally:
        await ws.close()


def test_whole_session_through_the_participant_websocket(live):
    who = enroll(live, "live-one")
    seen = asyncio.run(play(live, who["token"], drop_after_turns=2))
    kinds = [e["kind"] for e in seen["events"]]
    assert kinds[-1] == "status" and seen["events"][-1]["payload"]["status"] == "questionnaire"
    assert any(n.get("kind") == "move_refused" for n in seen["notices"]), seen["notices"][:5]
    data = stored(live, who["session"])
    assert data["status"] == "questionnaire"
    stored_kinds = [k for _, _, k, _ in data["events"]]
    for kind in ("status", "start", "plan", "action", "turn", "human_move", "end"):
        assert kind in stored_kinds, (kind, stored_kinds)
    seqs = [s for s, _, _, _ in data["events"]]
    assert seqs == list(range(1, len(seqs) + 1))
    # what the browser saw is exactly the participant's view of what is stored (the drop lost nothing)
    assert [e["seq"] for e in seen["events"]] == visible_seqs(data["events"])
    end = [p for _, _, k, p in data["events"] if k == "end"][-1]
    assert end["valid"] is True
    if who["verbal"]:
        assert "speech" in stored_kinds
    else:
        assert "speech" not in stored_kinds and "sound" in stored_kinds


def test_viewer_proxy_serves_the_right_token_only(live):
    who = enroll(live, "live-view")

    async def scenario() -> None:
        url = f"ws://127.0.0.1:{live.port}/ws/p/{who['token']}/session/"
        async with websockets.connect(url, additional_headers={"Origin": live.base_url}) as ws:
            await _recv(ws)
            await ws.send(json.dumps({"type": "start"}))
            deadline = time.monotonic() + 90
            async with httpx.AsyncClient(base_url=live.base_url, timeout=30) as client:
                while time.monotonic() < deadline:
                    r = await client.get(f"/p/{who['token']}/viewer/")
                    if r.status_code == 200:
                        break
                    await asyncio.sleep(0.5)
                assert r.status_code == 200 and b"<html" in r.content[:200].lower()
                assert (await client.get("/p/not-a-real-token/viewer/")).status_code == 403
                assert (await client.get(f"/p/{who['token']}/viewer")).status_code == 301
            import viser

            proto = f"viser-v{viser.__version__}"
            view_url = f"ws://127.0.0.1:{live.port}/p/{who['token']}/viewer"  # as the viser client does
            async with websockets.connect(view_url, subprotocols=[proto],
                                          additional_headers={"Origin": live.base_url}, max_size=None) as v:
                assert v.subprotocol == proto
                first = await asyncio.wait_for(v.recv(), timeout=30)
                assert isinstance(first, bytes) and len(first) > 0
            with pytest.raises(websockets.exceptions.WebSocketException):
                async with websockets.connect(f"ws://127.0.0.1:{live.port}/p/wrong-token/viewer/",
                                              subprotocols=[proto], additional_headers={"Origin": live.base_url}) as v:
                    await asyncio.wait_for(v.recv(), timeout=10)

    asyncio.run(scenario())


def _restart_worker(live: LiveStack) -> None:
    proc = live.worker()
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    live.stack.procs[:] = [(n, p) for n, p in live.stack.procs if p is not proc]
    live.stack.start_worker(name="worker2", beat=True)


def test_killed_worker_leaves_an_interrupted_session_that_restarts(live):
    who = enroll(live, "live-kill")
    seen = asyncio.run(play(live, who["token"], stop_after_turns=1))
    assert seen["turns"] >= 1
    before = stored(live, who["session"])
    assert before["status"] == "running" and before["worker"]
    _restart_worker(live)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        data = stored(live, who["session"])
        if data["status"] == "interrupted":
            break
        time.sleep(1)
    assert data["status"] == "interrupted", data["status"]
    assert len(data["events"]) >= len(before["events"])  # nothing lost
    assert data["events"][-1][2] == "status" and data["events"][-1][3]["status"] == "interrupted"

    live.py(f"""
from django.contrib.auth.models import User, Group
from studyapp.live import lifecycle as live_services
u = User.objects.create_user('kira', password='pw-for-tests-123'); u.groups.add(Group.objects.get(name='wizard'))
live_services.session_restart(session_id={who['session']}, actor=u)
out = True
""")
    seen2 = asyncio.run(play(live, who["token"], start=False, attempt=2))
    final = stored(live, who["session"])
    assert final["status"] == "questionnaire"
    assert final["attempt"] == 2 and final["seed"] != before["seed"]
    attempts = {a for _, a, _, _ in final["events"]}
    assert attempts == {1, 2}  # the first attempt's events are kept
    starts = [p for _, a, k, p in final["events"] if k == "start"]
    assert [s["attempt"] for s in starts] == [1, 2] and starts[1]["personality"] == starts[0]["personality"]
    assert seen2["events"][-1]["payload"]["status"] == "questionnaire"
