"""A participant closes the tab mid-game on the real stack: after the study's abandonment time
the session is interrupted and the worker's slot freed; coming back resumes from the last board
and the game plays to its end, with every event kept once."""

from __future__ import annotations

import asyncio
import re
import time

import pytest

from studyapp.live.abandonment import REASON_ABANDONED
from tests.integration.test_live_session import enroll, play, stored
from tests.stacks import wait_for

pytestmark = pytest.mark.integration

ABANDON_S = 3
CHECK_EVERY_S = 10.0


def test_a_closed_tab_frees_the_slot_and_coming_back_resumes(faulty):
    who = enroll(faulty, "faults-abandon")
    faulty.py(f"from studyapp.models import Study\nStudy.objects.filter(slug='faults-abandon')"
              f".update(abandon_after_s={ABANDON_S})\nout = True")
    first = asyncio.run(play(faulty, who["token"], stop_after_turns=1))  # then the tab closes
    assert first["turns"] >= 1
    t0 = time.monotonic()
    data = wait_for(lambda: (d := stored(faulty, who["session"]))["status"] == "interrupted" and d,
                    timeout=ABANDON_S + 2 * CHECK_EVERY_S + 10, step=0.5)
    assert data, "a participant gone longer than the study allows must not hold a slot"
    assert time.monotonic() - t0 <= ABANDON_S + 2 * CHECK_EVERY_S + 10
    assert data["events"][-1][3]["reason"] == REASON_ABANDONED.format(seconds=ABANDON_S)
    log = faulty.var / "logs" / "worker-live.log"
    freed = wait_for(lambda: re.search(r"Task studyapp\.run_session\[[^\]]+\] succeeded", log.read_text()),
                     timeout=30)
    assert freed, "the worker's run ended: its live slot is free"
    board = [p["board"] for _, _, k, p in data["events"] if k == "turn"][-1]

    second = asyncio.run(play(faulty, who["token"], start=False, attempt=2))  # the participant comes back
    final = stored(faulty, who["session"])
    assert final["status"] == "questionnaire" and final["attempt"] == 2
    assert second["events"][-1]["payload"]["status"] == "questionnaire"
    seqs = [s for s, *_ in final["events"]]
    assert seqs == list(range(1, len(seqs) + 1))  # kept, no gap, no duplicate
    starts = [p for _, a, k, p in final["events"] if k == "start"]
    assert [s["resumed"] for s in starts] == [False, True]
    resumed_turns = [p["board"] for _, a, k, p in final["events"] if k == "turn" and a == 2]
    filled = [c for c in board.replace("/", "") if c != "."]
    assert resumed_turns and len([c for c in resumed_turns[0].replace("/", "") if c != "."]) >= len(filled)
    returned = [p for _, _, k, p in final["events"] if k == "status" and p["by"] == "participant"]
    assert returned and returned[-1]["reason"] == "resumed from the last board"
