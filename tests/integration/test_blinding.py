"""Blinding on the real stack: every byte a participant receives, in both conditions, is searched
for the manipulation.

Two participants (one Speaking, one Not-Speaking) walk their link as a browser does: welcome,
consent, demographics, the game page, the whole game over the participant websocket (with a
wizard who overrides perception, pauses and resumes the game in the middle, so the experimenter's
name and actions exist server-side), the 3D viewer's page and scene messages through the proxy,
the recorded voice, a reconnect that replays everything, the questionnaires and the thanks page.
Every HTTP response (headers and body, redirects included), every websocket frame and every viewer
message is kept and searched for the personality's label and weights, the seed, the condition, the
action and plan ids, the generator, comfort, the wizard's user name, and for any event kind or
field the projection does not whitelist. A control run of the same search over the stored events
(what the monitor gets) must find them, so the search itself is shown to work.
"""

from __future__ import annotations

import asyncio
import json
import random
import re
import time
from collections.abc import Iterator
from dataclasses import dataclass, field

import httpx
import pytest
import websockets

from tests.integration.test_live_session import GAME_TIMEOUT_S, legal_cell
from tests.stacks import LiveStack, module_stack

pytestmark = pytest.mark.integration

WIZARD = "wendy_wizard_5521"
CSRF_RE = re.compile(r'name="csrfmiddlewaretoken" value="([^"]+)"')
VIEW_RE = re.compile(r'name="view" value="(\d+)"')


@pytest.fixture(scope="module")
def live(tmp_path_factory) -> Iterator[LiveStack]:
    with module_stack(tmp_path_factory.mktemp("blindvar"), env={
            "PERSONALAB_EMBODIMENT": "text", "PERSONALAB_HEARTBEAT_S": "1", "PERSONALAB_VIEWER": "1"}) as stack:
        yield stack


SETUP = """
from django.contrib.auth.models import Group, User
from studyapp.design import services
from studyapp.models import Study
study = services.study_create(name="Blind", slug="blind", seed=11, status=Study.Status.OPEN,
                              sessions_per_participant=1, participants_per_condition=2)
Study.objects.filter(pk=study.pk).update(human_turn_reminder_s=1, human_turn_timeout_s=600)
wizard = User.objects.create_user({wizard!r}, password="pw-for-tests-123")
wizard.groups.add(Group.objects.get_or_create(name="wizard")[0])
out = []
for _ in range(2):
    p = services.participant_enroll(study=study)
    s = p.sessions.get(index=1)
    out.append({{"token": p.token, "session": s.pk, "verbal": p.condition.verbal, "condition": p.condition.key,
                "condition_label": p.condition.label, "label": s.personality.label,
                "as_text": s.personality.as_text, "seed": s.seed}})
"""

EXPERIMENTER = """
from django.contrib.auth.models import User
from studyapp.live import inputs, lifecycle
u = User.objects.get(username={wizard!r})
inputs.wizard_override(session_id={sid}, emotion="happy", attention="distracted", actor=u)
lifecycle.session_pause(session_id={sid}, reason=lifecycle.PAUSED_BY_EXPERIMENTER, by=u)
lifecycle.session_unpause(session_id={sid}, reason="resumed by the experimenter", by=u)
out = True
"""

STORED = """
from studyapp.models import SessionEvent
out = [[e.seq, e.attempt, e.kind, e.payload] for e in SessionEvent.objects.filter(session_id={sid}).order_by("seq")]
"""


@dataclass
class Capture:
    """Everything one participant's browser received, by where it came from."""

    chunks: list[tuple[str, bytes]] = field(default_factory=list)
    frames: list[dict] = field(default_factory=list)  # the participant websocket's JSON messages
    stock_client: list[bool] = field(default_factory=list)  # the viewer page was viser's own file

    def add(self, where: str, data: bytes | str) -> None:
        self.chunks.append((where, data.encode() if isinstance(data, str) else data))

    async def on_response(self, response: httpx.Response) -> None:
        body = await response.aread()
        if response.request.url.path.endswith("/viewer/") and response.status_code == 200:
            # viser's stock client (one self-contained page, identical for every session): it must be
            # byte for byte the file viser ships, so it carries nothing of this session.
            self.stock_client.append(body == stock_viewer_page())
            return
        head = "".join(f"{k}: {v}\n" for k, v in response.headers.items())
        if response.headers.get("content-type", "").startswith("audio/"):
            body = wav_metadata(body)
        self.add(f"http {response.request.method} {response.request.url.path} {response.status_code}",
                 head.encode() + b"\n" + body)


def viser_text(window: bytes | str) -> str:
    """A viser websocket window as searchable text: zstd-compressed msgpack → JSON, with binary
    blobs (mesh geometry) as their length, so compressed or float bytes cannot match by chance."""
    import msgspec
    import zstandard

    if isinstance(window, str):
        return window
    size = int.from_bytes(window[:8], "little")
    compressed = int.from_bytes(window[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(window[16:16 + compressed], max_output_size=size)
    return json.dumps(msgspec.msgpack.decode(inner), default=lambda b: f"<{len(b)} bytes>")


def wav_metadata(body: bytes) -> bytes:
    """A WAV file's chunks except the samples (PCM is noise, not text: only metadata could carry text)."""
    out, pos = [body[:12]], 12
    while pos + 8 <= len(body):
        name, size = body[pos:pos + 4], int.from_bytes(body[pos + 4:pos + 8], "little")
        out.append(name + (b"" if name == b"data" else body[pos + 8:pos + 8 + size]))
        pos += 8 + size + (size & 1)
    return b"".join(out)


def stock_viewer_page() -> bytes:
    from pathlib import Path

    import viser

    return (Path(viser.__file__).parent / "client" / "build" / "index.html").read_bytes()


def forbidden_patterns(who: dict, generator: str) -> list[tuple[str, re.Pattern[bytes]]]:
    """What a participant must never receive: the manipulation and who ran the session."""
    from cognition.actions import CATALOGUE

    weights = {"C": float(who["as_text"].split(",")[0][2:]), "E": float(who["as_text"].split(",")[1][2:]),
               "A": float(who["as_text"].split(",")[2][2:])}
    literal = [who["label"], who["as_text"], json.dumps(weights), json.dumps(weights, separators=(",", ":")),
               str(who["seed"]), WIZARD, generator, "motivate_", "comfort", "threshold", "resumed by the experimenter"]
    # Identifiers as whole words (viser's own "show_axes" contains "w_a"; "not_speaking" contains "speaking").
    words = ["w_c", "w_e", "w_a", who["condition"], who["condition_label"], "not_speaking", "Not-Speaking"]
    words += [name for name in CATALOGUE if "_" in name]  # every action id ("wait" is an ordinary word)
    out = [(text, re.compile(re.escape(text.encode()))) for text in literal]
    out += [(word, re.compile(rb"(?<![A-Za-z0-9_\-])" + re.escape(word.encode()) + rb"(?![A-Za-z0-9_\-])"))
            for word in words]
    return out


def leaks(capture: Capture, patterns: list[tuple[str, re.Pattern[bytes]]]) -> list[str]:
    return [f"{text!r} in {where}" for where, data in capture.chunks for text, pattern in patterns
            if pattern.search(data)]


def shape_problems(capture: Capture) -> list[str]:
    """Every websocket message is of a known type, and every event only has whitelisted fields."""
    from studyapp.live import projection

    allowed_kinds = {projection.RENAMED_KINDS.get(k, k) for k in projection.EVENT_FIELDS}
    fields = {projection.RENAMED_KINDS.get(k, k): set(v) for k, v in projection.EVENT_FIELDS.items()}
    problems = []
    for msg in capture.frames:
        kind = msg.get("type")
        if kind == "event":
            if msg["kind"] not in allowed_kinds or not set(msg["payload"]) <= fields[msg["kind"]]:
                problems.append(f"event {msg}")
            if not set(msg) <= {"type", "seq", "attempt", "t", "sent", "kind", "payload"}:
                problems.append(f"envelope {msg}")
        elif kind == "hello":
            if not set(msg["session"]) <= set(projection.SUMMARY_FIELDS):
                problems.append(f"hello {msg}")
        elif kind == "notice":
            if msg.get("kind") not in projection.NOTICE_FIELDS:
                problems.append(f"notice {msg}")
        elif kind not in ("ack", "synced", "pong"):
            problems.append(f"message {msg}")
    return problems


async def _form_post(client: httpx.AsyncClient, page: httpx.Response, data: dict[str, str]) -> httpx.Response:
    csrf = CSRF_RE.search(page.text)
    assert csrf, page.text[:500]
    view = VIEW_RE.search(page.text)
    extra = {"view": view.group(1)} if view else {}
    return await client.post(str(page.url), data={"csrfmiddlewaretoken": csrf.group(1), **extra, **data})


async def _viewer(live: LiveStack, token: str, client: httpx.AsyncClient, capture: Capture,
                  stop: asyncio.Event) -> int:
    """Load the 3D view as the iframe does (page, its files) and record its scene until the game ends."""
    import viser

    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and not stop.is_set():
        page = await client.get(f"/p/{token}/viewer/")
        if page.status_code == 200:
            break
        await asyncio.sleep(0.5)
    else:
        return 0
    url = f"ws://127.0.0.1:{live.port}/p/{token}/viewer"
    n = 0
    async with websockets.connect(url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None,
                                  additional_headers={"Origin": live.base_url}) as ws:
        while not stop.is_set():
            try:
                data = await asyncio.wait_for(ws.recv(), timeout=0.5)
            except TimeoutError:
                continue
            except websockets.exceptions.ConnectionClosed:
                break  # the game is over: the worker stopped its viewer
            capture.add("viewer websocket", viser_text(data))
            n += 1
    return n


async def _recv(ws) -> tuple[dict, str]:
    raw = await asyncio.wait_for(ws.recv(), timeout=60)
    return json.loads(raw), raw


async def _game(live: LiveStack, who: dict, capture: Capture, client: httpx.AsyncClient) -> dict[int, int]:
    """The whole game over the participant websocket. The wizard acts at the first human turn; at
    the second the connection drops and the page reconnects asking for everything (a full replay)."""
    url = f"ws://127.0.0.1:{live.port}/ws/p/{who['token']}/session/"
    speech: dict[int, int] = {}  # seq → status of its recorded voice (fetched as the page does, live)
    turns = 0
    deadline = time.monotonic() + GAME_TIMEOUT_S
    ws = await websockets.connect(url, additional_headers={"Origin": live.base_url})
    try:
        await ws.send(json.dumps({"type": "sync", "last_seq": 0}))
        await ws.send(json.dumps({"type": "start"}))
        while time.monotonic() < deadline:
            msg, raw = await _recv(ws)
            capture.add("participant websocket", raw)
            capture.frames.append(msg)
            if msg["type"] == "error":
                raise AssertionError(msg)
            if msg["type"] != "event":
                continue
            kind, payload = msg["kind"], msg["payload"]
            if kind == "speech" and not speech:
                speech[msg["seq"]] = (await client.get(f"/p/{who['token']}/speech/{msg['seq']}.wav")).status_code
            if kind == "status" and payload["status"] in ("questionnaire", "aborted", "interrupted"):
                return speech
            if kind == "turn" and payload["turn"] == "human":
                turns += 1
                if turns == 1:
                    await asyncio.to_thread(live.py, EXPERIMENTER.format(wizard=WIZARD, sid=who["session"]))
                if turns == 2:
                    await ws.close()
                    ws = await websockets.connect(url, additional_headers={"Origin": live.base_url})
                    await ws.send(json.dumps({"type": "sync", "last_seq": 0}))
                await ws.send(json.dumps({"type": "move", "cell": legal_cell(payload["board"])}))
    finally:
        await ws.close()
    raise AssertionError("the game did not end in time")


async def participant(live: LiveStack, who: dict) -> tuple[Capture, dict]:
    """One participant's whole visit, every response recorded."""
    from studyapp.bench.load import LoadResult, answer_pages

    capture = Capture()
    token = who["token"]
    stats: dict = {}
    async with httpx.AsyncClient(base_url=live.base_url, follow_redirects=True, timeout=60,
                                 event_hooks={"response": [capture.on_response]}) as client:
        welcome = await client.get(f"/p/{token}/")
        consent = await client.get(f"/p/{token}/consent/")
        assert welcome.status_code == consent.status_code == 200
        about = await _form_post(client, consent, {"decision": "agree"})
        game_page = await _form_post(client, about, {"age": "31", "gender": "female", "robot_experience": "none"})
        assert game_page.url.path == f"/p/{token}/session/1/", game_page.url
        await client.get(f"/p/{token}/session/1/status/")
        stop = asyncio.Event()
        viewer = asyncio.create_task(_viewer(live, token, client, capture, stop))
        try:
            speech = await _game(live, who, capture, client)
        finally:
            stop.set()
        stats["viewer_messages"] = await viewer
        stats["wav"] = list(speech.values())
        result = LoadResult()
        await answer_pages(client, token, await client.get(f"/p/{token}/"), result,
                           lambda instrument, item, page: "A robot." if "open" in instrument else 3,
                           random.Random(1), (0.0, 0.0))
        stats["answer_errors"] = result.errors
        stats["thanks"] = (await client.get(f"/p/{token}/thanks/")).status_code
    return capture, stats


def test_a_participant_receives_nothing_of_the_manipulation(live):
    people = live.py(SETUP.format(wizard=WIZARD))
    assert {p["condition"] for p in people} == {"speaking", "not_speaking"}
    for who in people:
        capture, stats = asyncio.run(participant(live, who))
        stored = live.py(STORED.format(sid=who["session"]))
        start = next(p for _, _, k, p in stored if k == "start")
        patterns = forbidden_patterns(who, start.get("generator", ""))
        # The secrets exist server-side, and the same search finds them in what the monitor gets.
        assert start["personality"] == who["as_text"] and start["seed"] == who["seed"]
        assert any(k == "wizard" and p["by"] == WIZARD for _, _, k, p in stored)
        monitor_view = Capture()
        monitor_view.add("stored events", json.dumps(stored))
        assert len(leaks(monitor_view, patterns)) >= 5
        # The participant got a whole game, its voice or chime, the 3D scene and the questionnaires …
        kinds = {m["kind"] for m in capture.frames if m["type"] == "event"}
        assert {"start", "turn", "human_move", "end", "status"} <= kinds, kinds
        assert ("speech" in kinds) == who["verbal"] and (who["verbal"] or "sound" in kinds)
        assert stats["viewer_messages"] > 0 and stats["answer_errors"] == [] and stats["thanks"] == 200
        assert stats["wav"] in ([200], [503]) if who["verbal"] else stats["wav"] == []
        assert capture.stock_client and all(capture.stock_client)
        # … and nothing of the manipulation, in any byte.
        assert leaks(capture, patterns) == []
        assert shape_problems(capture) == []
