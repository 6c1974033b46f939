"""Processes killed mid-game on the real stack, and what survives.

- daphne restarted (every web process ``kill -9``, new ones on the same socket): the page
  reconnects, replays from its last seq and the game goes on to its end; nothing lost, nothing twice.
- the live worker ``kill -9`` (the whole process group, pool included): the session becomes
  ``interrupted``, its events are kept with no gap or duplicate in ``seq``, and it resumes from the
  last stored board to its end.
"""

from __future__ import annotations

import asyncio

import pytest

from tests.faults.conftest import FAULT_PLAN, child, kill, play_reconnecting, visible_seqs
from tests.integration.test_live_session import enroll, play, stored
from tests.stacks import wait_for

pytestmark = pytest.mark.integration


def _contiguous(data: dict) -> list[int]:
    seqs = [s for s, *_ in data["events"]]
    assert seqs == list(range(1, len(seqs) + 1)), seqs
    return seqs


def test_daphne_restarted_mid_game_the_page_reconnects_and_the_game_goes_on(faulty):
    who = enroll(faulty, "faults-daphne")
    before = [p.pid for n, p in faulty.stack.procs if n.startswith("daphne")]
    seen = asyncio.run(play_reconnecting(faulty, who["token"], fault_at_turn=2, fault=faulty.stack.restart_daphne))
    after = [p.pid for n, p in faulty.stack.procs if n.startswith("daphne")]
    assert before and after and not set(before) & set(after), "every web process was replaced"
    assert seen["reconnects"] >= 1
    assert seen["events"][-1]["payload"]["status"] == "questionnaire"
    data = stored(faulty, who["session"])
    assert data["status"] == "questionnaire" and data["attempt"] == 1
    # what the page holds is exactly the stored record: nothing lost across the restart, nothing twice
    _contiguous(data)
    assert [e["seq"] for e in seen["events"]] == visible_seqs(data)  # the page holds its projection, whole
    assert [k for _, _, k, _ in data["events"]].count("end") == 1


RESUME = """
from django.contrib.auth.models import User, Group
from studyapp.live import lifecycle
from studyapp.models import Session
u, _ = User.objects.get_or_create(username='kira'); u.groups.add(Group.objects.get(name='wizard'))
snapshot = Session.objects.get(pk={sid}).memory["snapshot"]["board"]
lifecycle.session_resume(session_id={sid}, actor=u)
out = snapshot
"""


def test_worker_killed_mid_game_is_interrupted_keeps_its_events_and_resumes(faulty):
    who = enroll(faulty, "faults-kill")
    first = asyncio.run(play(faulty, who["token"], stop_after_turns=1))
    assert first["turns"] >= 1
    before = stored(faulty, who["session"])
    assert before["status"] == "running" and before["worker"]
    kill(faulty, "worker-live")
    try:
        data = wait_for(lambda: (d := stored(faulty, who["session"]))["status"] == "interrupted" and d,
                        timeout=60, step=0.5)
    finally:
        faulty.stack.start_worker(name="worker-live", concurrency=FAULT_PLAN.live, queues=("live",))
    assert data, "a killed worker's session must not stay running"
    seqs = _contiguous(data)
    assert seqs[: len(before["events"])] == [s for s, *_ in before["events"]]  # every event before the kill kept
    assert data["events"][-1][2] == "status" and data["events"][-1][3]["status"] == "interrupted"

    snapshot = faulty.py(RESUME.format(sid=who["session"]))
    assert sum(c is not None for c in snapshot) >= 1  # the last board had moves on it
    second = asyncio.run(play(faulty, who["token"], start=False, attempt=2))
    assert second["events"][-1]["payload"]["status"] == "questionnaire"
    final = stored(faulty, who["session"])
    assert final["status"] == "questionnaire" and final["attempt"] == 2
    _contiguous(final)
    starts = [p for _, a, k, p in final["events"] if k == "start"]
    assert [s["resumed"] for s in starts] == [False, True]
    resumed_board = [p["board"] for _, a, k, p in final["events"] if k == "turn" and a == 2][0].replace("/", "")
    assert all(resumed_board[i] == c for i, c in enumerate(snapshot) if c is not None), (snapshot, resumed_board)
    assert child(faulty, "worker-live").poll() is None
