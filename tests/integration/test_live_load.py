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
import time
from collections.abc import Iterator
from typing import Any

import pytest

from studyapp.bench.live_load import check, run_bots
from studyapp.bench.ws_bot import WsBotConfig
from tests.stacks import LiveStack, private_stack

pytestmark = pytest.mark.integration

N = int(os.environ.get("PERSONALAB_LIVE_LOAD_N", "8"))
WORKERS = int(os.environ.get("PERSONALAB_LIVE_LOAD_WORKERS", str(min(N, 8))))
GAME_TIMEOUT_S = float(os.environ.get("PERSONALAB_LIVE_LOAD_TIMEOUT_S", "600"))


def script(stack: LiveStack, *args: str) -> Any:
    """Run ``studyapp.bench.live_load`` on the stack's database; its last line is JSON."""
    return json.loads(stack.run(["-m", "studyapp.bench.live_load", *args], timeout=600).stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def load_stack(tmp_path_factory) -> Iterator[LiveStack]:
    with private_stack(tmp_path_factory.mktemp("liveloadvar"), concurrency=WORKERS, train_generator=True,
                       worker_timeout=120, env={"PERSONALAB_EMBODIMENT": "pybullet", "PERSONALAB_VIEWER": "0",
                                                "PERSONALAB_REALTIME": "0"}) as stack:
        yield stack


@pytest.mark.timeout(int(GAME_TIMEOUT_S) + 300)  # the bots' own deadline fails first, with a message
def test_concurrent_live_sessions_lose_and_duplicate_nothing(load_stack):
    prepared = script(load_stack, "prepare", str(N))
    tokens = [p["token"] for p in prepared]
    t0 = time.perf_counter()
    result = asyncio.run(run_bots(load_stack.base_url, tokens, seed=3,
                                  config=WsBotConfig(timeout_s=GAME_TIMEOUT_S), questionnaire=True))
    stored = script(load_stack, "verify")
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
