"""Many live sessions at once through the real stack: no event or move lost or duplicated.

N websocket bots (``PERSONALAB_LIVE_LOAD_N``, default 8) play pilot sessions with the real
PyBullet arm, headless and not wall-paced, on a private stack with enough worker processes for
them (``PERSONALAB_LIVE_LOAD_WORKERS``, default N up to 8): the shared ``live_stack`` keeps its
two. Its var/ gets a quickly trained Personality Generator (as the shared stack does), so every
session's robot is shaped by the fine-tuned model, loaded once per worker process.
"""

from __future__ import annotations

import asyncio
import json
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from studyapp.live_load import check, run_bots
from studyapp.pilot.ws_bot import WsBotConfig

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[2]
N = int(os.environ.get("PERSONALAB_LIVE_LOAD_N", "8"))
WORKERS = int(os.environ.get("PERSONALAB_LIVE_LOAD_WORKERS", str(min(N, 8))))
GAME_TIMEOUT_S = float(os.environ.get("PERSONALAB_LIVE_LOAD_TIMEOUT_S", "600"))


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LoadStack:
    """The private stack's address and environment."""

    def __init__(self, env: dict[str, str], port: int) -> None:
        self.env, self.port = env, port

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def script(self, *args: str) -> object:
        """Run ``studyapp.live_load`` on the stack's database; its last line is JSON."""
        out = subprocess.run([sys.executable, "-m", "studyapp.live_load", *args], cwd=ROOT, env=self.env,
                             capture_output=True, text=True, timeout=600)
        assert out.returncode == 0, out.stderr[-3000:]
        return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def load_stack(tmp_path_factory) -> Iterator[LoadStack]:
    var = tmp_path_factory.mktemp("liveloadvar")
    env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
    env.update(PERSONALAB_VAR_DIR=str(var), PYTHONPATH=str(ROOT), DJANGO_SETTINGS_MODULE="studyapp.settings",
               CELERY_CONCURRENCY=str(WORKERS), PERSONALAB_EMBODIMENT="pybullet", PERSONALAB_VIEWER="0",
               PERSONALAB_REALTIME="0")
    from studyapp.stack import Stack  # it reads the var dir from ``env``: os.environ stays untouched

    stack = Stack(env=env, log_dir=var / "logs")
    port = _free_port()
    subprocess.run([sys.executable, "manage.py", "migrate", "--verbosity", "0"], cwd=ROOT, env=env, check=True)
    subprocess.run([sys.executable, "manage.py", "train_generator", "--quick"], cwd=ROOT, env=env, check=True,
                   capture_output=True, timeout=900)
    try:
        stack.start_redis()
        stack.start_worker(concurrency=WORKERS, timeout=120)
        stack.start_daphne(port=port)
        yield LoadStack(env, port)
    finally:
        stack.stop()


@pytest.mark.timeout(int(GAME_TIMEOUT_S) + 300)  # the bots' own deadline fails first, with a message
def test_concurrent_live_sessions_lose_and_duplicate_nothing(load_stack):
    prepared = load_stack.script("prepare", str(N))
    tokens = [p["token"] for p in prepared]
    t0 = time.perf_counter()
    result = asyncio.run(run_bots(load_stack.base_url, tokens, seed=3,
                                  config=WsBotConfig(timeout_s=GAME_TIMEOUT_S), questionnaire=True))
    stored = load_stack.script("verify")
    summary = result.summary(stored)
    print(f"\n{N} live sessions at once ({WORKERS} worker processes, "
          f"{time.perf_counter() - t0:.0f} s): {summary}")
    assert result.all_errors() == []
    assert check(result, stored, questionnaire=True) == []
    assert summary["sessions_completed"] == N and summary["sessions_over"] == N
    assert summary["questionnaires_finished"] == N
    assert summary["reconnects"] >= 1 and summary["refused"] >= 1  # the drop and misclick paths ran
    assert all(db["end_valid"] == [True] for db in stored.values())
    assert all(len(db["generator"]) == 1 and db["generator"][0].startswith("model:") for db in stored.values())
