"""The first ``make run`` on a var/ without a model: ``manage.py runstack`` serves the login page
before the Personality Generator's training finishes, the dashboard banner shows the training's
progress, and a session started meanwhile waits (its page is told the robot is getting ready),
then plays with the trained model, not the rule mapping. The real runstack, worker, Redis and
training (its quick settings, ``PERSONALAB_TRAIN_QUICK=1``)."""

from __future__ import annotations

import asyncio
import http.cookiejar
import json
import re
import threading
import time
import urllib.parse
import urllib.request
from typing import Any

import pytest

from studyapp.bench.first_start import ADMIN_PASSWORD, free_port, runstack_env, runstack_process, wait_first_page
from studyapp.infra import model_training as mt
from tests.integration.test_live_session import enroll, play, stored
from tests.stacks import LiveStack

pytestmark = pytest.mark.integration

FIRST_ENV = {"PERSONALAB_TRAIN_QUICK": "1", "PERSONALAB_EMBODIMENT": "text", "PERSONALAB_VIEWER": "0",
             "PERSONALAB_LIVE_SLOTS": "1", "PERSONALAB_JOB_WORKERS": "1", "PERSONALAB_HEARTBEAT_S": "1"}


class Researcher:
    """A logged-in browser on the dashboard (cookies and the CSRF token, as a form post sends them)."""

    def __init__(self, base: str) -> None:
        self.base = base
        self.opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(http.cookiejar.CookieJar()))

    def get(self, path: str) -> str:
        with self.opener.open(self.base + path, timeout=30) as response:
            return response.read().decode()

    def login(self) -> None:
        token = re.search(r'name="csrfmiddlewaretoken" value="([^"]+)"', self.get("/accounts/login/")).group(1)
        form = urllib.parse.urlencode({"username": "admin", "password": ADMIN_PASSWORD,
                                       "csrfmiddlewaretoken": token}).encode()
        request = urllib.request.Request(self.base + "/accounts/login/", data=form, headers={"Referer": self.base})
        with self.opener.open(request, timeout=30) as response:
            assert "/accounts/login/" not in response.url, "the login failed"


def _watch_banner(researcher: Researcher) -> list[dict[str, Any]]:
    """The banner's status, polled as generator_banner.js does, until the model is ready."""
    seen: list[dict[str, Any]] = []
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        seen.append(json.loads(researcher.get("/dashboard/generator/")))
        if seen[-1]["state"] == "ready":
            break
        time.sleep(0.5)
    return seen


def test_first_start_serves_at_once_trains_in_the_background_and_sessions_wait(tmp_path):
    var, port = tmp_path / "var", free_port()
    live = LiveStack(var=var, env=runstack_env(var, FIRST_ENV), port=port, stack=None)
    live.manage("migrate", "--verbosity", "0")  # the participant exists before the first start
    who = enroll(live, "first-start")
    game: dict[str, Any] = {}
    with runstack_process(var, port, FIRST_ENV) as proc:
        wait_first_page(port, proc)
        assert not (var / "models" / "generator" / "model.safetensors").exists()  # served before the model
        player = threading.Thread(target=lambda: game.update(asyncio.run(play(live, who["token"]))))
        player.start()  # Start pressed while the robot's generator is still missing
        researcher = Researcher(live.base_url)
        researcher.login()
        page = researcher.get("/dashboard/")
        assert 'id="generator-banner"' in page and "Personality Generator" in page
        banner = _watch_banner(researcher)
        player.join(timeout=400)
    training = [s for s in banner if s["state"] == "training" and "being trained" in s["text"]]
    assert training and re.search(r"trained: \d+ % \(", training[-1]["text"]), banner[:3]
    assert len({s["fraction"] for s in training}) > 1  # the progress moves
    assert banner[-1]["state"] == "ready" and banner[-1]["text"] == ""
    kinds = [n.get("kind") for n in game["notices"]]
    assert "robot_getting_ready" in kinds, kinds  # the participant was told the robot is getting ready
    assert game["events"][-1]["payload"]["status"] == "questionnaire"
    data = stored(live, who["session"])
    start = [p for _, _, kind, p in data["events"] if kind == "start"]
    assert len(start) == 1 and start[0]["generator"].startswith("model:"), start
    assert data["status"] == "questionnaire"
    assert mt.training_status(live.env).state == "done"
