"""The whole stack round-trips: HTTP through daphne, a Celery task, a websocket via the layer."""

from __future__ import annotations

import asyncio
import json
import re
import uuid

import httpx
import pytest
import websockets
from celery import Celery

from studyapp.infra import routing

pytestmark = pytest.mark.integration


def _login(live, username: str, password: str) -> httpx.Client:
    client = httpx.Client(base_url=live.base_url, follow_redirects=False, timeout=30)
    page = client.get("/accounts/login/")
    token = re.search(r'name="csrfmiddlewaretoken" value="([^"]+)"', page.text).group(1)
    resp = client.post("/accounts/login/", data={"username": username, "password": password,
                                                 "csrfmiddlewaretoken": token})
    assert resp.status_code == 302, resp.text[:500]
    return client


def test_dashboard_task_and_websocket_round_trip(live_stack):
    live_stack.manage("shell", "-c", (
        "from django.contrib.auth.models import User, Group;"
        "u=User.objects.create_user('stack', password='stack-pass-123');"
        "u.groups.add(Group.objects.get(name='researcher'))"
    ))
    client = _login(live_stack, "stack", "stack-pass-123")
    assert client.get("/dashboard/").status_code == 200
    assert httpx.get(live_stack.base_url + "/dashboard/").status_code == 302  # anonymous → login

    probe = uuid.uuid4().hex
    cookie = "; ".join(f"{k}={v}" for k, v in client.cookies.items())
    celery = Celery(broker=f"redis+socket://{live_stack.socket_path}",
                    backend=f"redis+socket://{live_stack.socket_path}")

    async def roundtrip() -> dict:
        url = f"ws://127.0.0.1:{live_stack.port}/ws/health/{probe}/"
        headers = {"Cookie": cookie, "Origin": live_stack.base_url}
        async with websockets.connect(url, additional_headers=headers) as ws:
            # a bare client names the queue the task is routed to (infra.routing)
            result = celery.send_task(routing.HEALTH_CHECK, args=[probe],
                                      queue=routing.TASK_QUEUES[routing.HEALTH_CHECK])
            message = json.loads(await asyncio.wait_for(ws.recv(), timeout=60))
            assert await asyncio.to_thread(result.get, timeout=60) == message["worker"]
            return message

    message = asyncio.run(roundtrip())
    assert message["kind"] == "health" and message["worker"]


def test_websocket_refuses_anonymous(live_stack):
    async def attempt() -> None:
        url = f"ws://127.0.0.1:{live_stack.port}/ws/health/x/"
        async with websockets.connect(url, additional_headers={"Origin": live_stack.base_url}) as ws:
            await asyncio.wait_for(ws.recv(), timeout=10)

    with pytest.raises(websockets.exceptions.WebSocketException):
        asyncio.run(attempt())
