"""The one-hop ASGI handler: the whole middleware chain and the view in one thread, answers unchanged."""

from __future__ import annotations

import asyncio
import inspect
import threading
from typing import Any

import pytest
from django.http import HttpRequest, HttpResponse
from django.test import override_settings

from studyapp.infra.asgi_handler import OneHopASGIHandler

#: the threads each step of the last request ran in (filled by the probe middleware below)
SEEN: dict[str, int] = {}


class ThreadProbe:
    """Records the thread of the request's way in and of its way out."""

    def __init__(self, get_response: Any) -> None:
        self.get_response = get_response

    def __call__(self, request: HttpRequest) -> HttpResponse:
        SEEN["in"] = threading.get_ident()
        response = self.get_response(request)
        SEEN["out"] = threading.get_ident()
        return response


def _scope(path: str, method: str = "GET") -> dict[str, Any]:
    return {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1", "method": method,
            "scheme": "http", "path": path, "raw_path": path.encode(), "query_string": b"", "root_path": "",
            "headers": [(b"host", b"127.0.0.1")], "client": ("127.0.0.1", 5000), "server": ("127.0.0.1", 80)}


async def _call(app: Any, path: str, method: str = "GET") -> tuple[int, bytes]:
    """One request through the ASGI app, as a server would send it; (status, body)."""
    messages: list[dict[str, Any]] = []
    finished = asyncio.Event()
    asked = False

    async def receive() -> dict[str, Any]:
        nonlocal asked
        if not asked:
            asked = True
            return {"type": "http.request", "body": b"", "more_body": False}
        await finished.wait()
        return {"type": "http.disconnect"}

    async def send(message: dict[str, Any]) -> None:
        messages.append(message)
        if message["type"] == "http.response.body" and not message.get("more_body"):
            finished.set()

    await app(_scope(path, method), receive, send)
    body = b"".join(m.get("body", b"") for m in messages if m["type"] == "http.response.body")
    return messages[0]["status"], body


def test_the_chain_is_built_sync_so_it_needs_no_hop_per_middleware():
    handler = OneHopASGIHandler()
    assert not inspect.iscoroutinefunction(handler._middleware_chain)


@pytest.mark.django_db(transaction=True)
def test_answers_are_those_of_the_usual_chain():
    handler = OneHopASGIHandler()
    assert asyncio.run(_call(handler, "/"))[0] == 302  # the trivial redirect
    status, body = asyncio.run(_call(handler, "/p/not-a-real-token/"))
    assert status == 404 and b"link" in body.lower()  # the participant's unknown-link page, not a bare 404
    assert asyncio.run(_call(handler, "/p/not-a-real-token/answer/", "POST"))[0] == 403  # CSRF still checked


@pytest.mark.django_db(transaction=True)
def test_middleware_and_view_run_in_one_thread_off_the_event_loop(settings):
    with override_settings(MIDDLEWARE=[*settings.MIDDLEWARE, f"{__name__}.ThreadProbe"]):
        handler = OneHopASGIHandler()

    async def request_from_the_loop() -> int:
        loop_thread = threading.get_ident()
        status, _ = await _call(handler, "/")
        assert SEEN["in"] == SEEN["out"] != loop_thread
        return status

    SEEN.clear()
    assert asyncio.run(request_from_the_loop()) == 302
