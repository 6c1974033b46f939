"""Blinding in a real browser: Chromium walks each participant's link and plays the whole game by
clicking the board (static/js/session.js on the projected events), in both conditions, while every
response body and every websocket frame it receives (the game's and the 3D view's) is kept and
searched as in tests/integration/test_blinding.py."""

from __future__ import annotations

import base64
import json
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.e2e.test_browser_journey import _play_until_questionnaire
from tests.integration.test_blinding import (
    SETUP,
    STORED,
    WIZARD,
    Capture,
    forbidden_patterns,
    leaks,
    shape_problems,
    stock_viewer_page,
    viser_text,
    wav_metadata,
)
from tests.stacks import LiveStack, module_stack

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def live(tmp_path_factory) -> Iterator[LiveStack]:
    with module_stack(tmp_path_factory.mktemp("browserblind"), env={
            "PERSONALAB_EMBODIMENT": "text", "PERSONALAB_VIEWER": "1"}) as stack:
        yield stack


def _record_websockets(page, capture: Capture) -> None:
    """Keep every frame the page (and its 3D-view iframe) receives; handlers only append."""
    def on_websocket(ws) -> None:
        game = "/ws/p/" in ws.url

        def on_frame(payload: str | bytes) -> None:
            if game:
                capture.add("browser game websocket", payload)
                capture.frames.append(json.loads(payload))
            else:
                capture.add(f"browser websocket {ws.url}", viser_text(payload))

        ws.on("framereceived", on_frame)

    page.on("websocket", on_websocket)


def _add_har(har: Path, capture: Capture) -> None:
    """Every HTTP response the browser got (Playwright's HAR with the bodies embedded)."""
    for entry in json.loads(har.read_text())["log"]["entries"]:
        response, url = entry["response"], entry["request"]["url"]
        content = response.get("content", {})
        text = content.get("text", "")
        body = base64.b64decode(text) if content.get("encoding") == "base64" else text.encode()
        if url.endswith("/viewer/") and response["status"] == 200 and entry["request"]["method"] == "GET":
            capture.stock_client.append(body == stock_viewer_page())
            continue
        if content.get("mimeType", "").startswith("audio/"):
            body = wav_metadata(body)
        head = "".join(f"{h['name']}: {h['value']}\n" for h in response["headers"])
        capture.add(f"browser {entry['request']['method']} {url} {response['status']}", head.encode() + b"\n" + body)


def test_the_participants_browser_receives_nothing_of_the_manipulation(live, browser, tmp_path):
    people = live.py(SETUP.format(wizard=WIZARD))
    for who in people:
        capture = Capture()
        har = tmp_path / f"{who['condition']}.har"
        context = browser.new_context(record_har_path=str(har), record_har_content="embed")
        page = context.new_page()
        _record_websockets(page, capture)
        page.goto(f"{live.base_url}/p/{who['token']}/")
        page.goto(f"{live.base_url}/p/{who['token']}/consent/")
        page.click("button[value=agree]")
        page.fill("input[name=age]", "29")
        page.select_option("select[name=gender]", "male")
        page.select_option("select[name=robot_experience]", "some")
        page.click("button.p-wide")
        page.wait_for_url(f"**/p/{who['token']}/session/1/")
        _play_until_questionnaire(page, lambda *args: None)
        page.wait_for_load_state()
        context.close()
        _add_har(har, capture)
        stored = live.py(STORED.format(sid=who["session"]))
        start = next(p for _, _, k, p in stored if k == "start")
        kinds = {m.get("kind") for m in capture.frames if m.get("type") == "event"}
        assert {"start", "turn", "human_move", "end", "status"} <= kinds and ("speech" in kinds) == who["verbal"]
        assert any(w.startswith("browser websocket") for w, _ in capture.chunks)  # the 3D view was watched
        assert leaks(capture, forbidden_patterns(who, start.get("generator", ""))) == []
        assert shape_problems(capture) == []
        assert capture.stock_client and all(capture.stock_client)
        assert any(w.startswith("browser GET") and "/session/1/" in w for w, _ in capture.chunks)
