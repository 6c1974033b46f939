"""The bounded soak: many sessions back to back over two live workers, with live workers killed
(``kill -9``) and tabs closed at random mid-game. An interrupted game is resumed from its last board
(the experimenter's resume after a dead worker; the participant's return after abandonment), every
participant then answers the questionnaires through the pages. At the end no session is left
``running`` or ``scheduled`` (every one completed), every event seq is kept once with no gap, and
every answer given is stored exactly once.

``make test`` runs a small size; ``PERSONALAB_SOAK_N=40 .venv/bin/python -m pytest tests/faults/test_soak.py``
runs a longer one (``PERSONALAB_SOAK_AT_ONCE`` participants play at the same time, default 3).
"""

from __future__ import annotations

import asyncio
import os
import random
import threading
from collections import Counter
from typing import Any

import httpx
import psutil
import pytest

from studyapp.bench.load import LoadResult, answer_pages
from tests.faults.conftest import child, kill, play_reconnecting
from tests.integration.test_live_session import enroll, play, stored
from tests.stacks import LiveStack, wait_for

pytestmark = pytest.mark.integration

SOAK_N = int(os.environ.get("PERSONALAB_SOAK_N", "6"))
AT_ONCE = int(os.environ.get("PERSONALAB_SOAK_AT_ONCE", "3"))
SEED = int(os.environ.get("PERSONALAB_SOAK_SEED", "17"))
SLUG = "soak"
ABANDON_S = 3
LIVE_WORKERS = ("worker-live", "worker-live-b")  # the fixture's, and a second one started here
WORKER_CONCURRENCY = 2
#: a fault per session: worker killed at its 2nd human turn, tab closed after its 1st, or none
FATES = ("kill", "close", "clean", "clean")
GAME_TIMEOUT_S = 400.0
#: every live slot of both workers (admission would otherwise queue the soak behind one worker)
STACK_ENV = {"PERSONALAB_LIVE_CAPACITY": str(len(LIVE_WORKERS) * WORKER_CONCURRENCY)}

#: the soak's study, before anyone enrolls: room for every participant, a short abandonment time
STUDY = """
from studyapp.design import services
from studyapp.models import Study
study = services.study_create(name={slug!r}, slug={slug!r}, seed=3, status=Study.Status.OPEN,
                              sessions_per_participant=1, participants_per_condition={n})
Study.objects.filter(pk=study.pk).update(human_turn_reminder_s=2, human_turn_timeout_s=600,
                                         abandon_after_s={abandon})
out = study.pk
"""

RESUME = """
from django.contrib.auth.models import Group, User
from studyapp.live import lifecycle
from studyapp.models import Session
u, _ = User.objects.get_or_create(username='soak-wizard'); u.groups.add(Group.objects.get(name='wizard'))
s = Session.objects.get(pk={sid})
if s.status == 'interrupted':
    (lifecycle.session_resume if (s.memory or {{}}).get('snapshot') else lifecycle.session_restart)(
        session_id={sid}, actor=u)
out = Session.objects.get(pk={sid}).attempt
"""

ABANDONED = """
from studyapp.live.abandonment import was_abandoned
from studyapp.models import Session
out = was_abandoned(Session.objects.get(pk={sid}))
"""

FINAL = """
from collections import Counter
from questionnaires.models import Answer
from studyapp.models import Session, SessionEvent
sessions = Session.objects.filter(participant__study__slug={slug!r})
events = SessionEvent.objects.filter(session__in=sessions)
status_events = [e["status"] for e in events.filter(kind="status").values_list("payload", flat=True)]
out = {{
    "statuses": dict(Counter(sessions.values_list("status", flat=True))),
    "all_statuses": dict(Counter(Session.objects.values_list("status", flat=True))),
    "attempts": sum(sessions.values_list("attempt", flat=True)),
    "interrupted_events": status_events.count("interrupted"),
    "seqs": {{str(s.pk): list(events.filter(session=s).order_by("seq").values_list("seq", flat=True))
             for s in sessions}},
    "answers": [[a.response.session.participant.token, a.response.instrument, a.item_id]
                for a in Answer.objects.filter(response__session__in=sessions).select_related(
                    "response__session__participant")],
}}
"""


class Soak:
    """The faults injected and the answers given, shared by every participant of the soak."""

    def __init__(self, live: LiveStack, rng: random.Random) -> None:
        self.live, self.rng = live, rng
        self.counts: Counter[str] = Counter()
        self.given: list[tuple[str, str, str]] = []
        self.errors: list[str] = []
        self._kill_lock = threading.Lock()

    def kill_worker_of(self, session_id: int) -> None:
        """``kill -9`` the live worker running this session, then start it again, as an operator's
        supervisor would. The session records its runner as ``host:pid`` (a pool process): the
        worker is the one whose process tree holds that pid; if none does, every live worker."""
        with self._kill_lock:
            runner = stored(self.live, session_id)["worker"]
            _host, _, tail = runner.rpartition(":")  # lifecycle.worker_name(): "host:pid"
            pid = int(tail) if tail.isdigit() else None
            names = [n for n in LIVE_WORKERS if pid is not None and _runs(child(self.live, n).pid, pid)]
            for name in names or LIVE_WORKERS:
                kill(self.live, name)
                self.live.stack.start_worker(name=name, concurrency=WORKER_CONCURRENCY, queues=("live",))
            self.counts["kills"] += 1
            self.counts["kills_of_the_sessions_worker"] += bool(names)


def _runs(worker_pid: int, pid: int) -> bool:
    """Whether ``pid`` is the worker process or one of its pool's."""
    try:
        tree = psutil.Process(worker_pid)
        return pid == worker_pid or pid in {c.pid for c in tree.children(recursive=True)}
    except psutil.NoSuchProcess:
        return False


async def _until_interrupted(live: LiveStack, session_id: int) -> None:
    done = await asyncio.to_thread(wait_for, lambda: stored(live, session_id)["status"] == "interrupted",
                                   ABANDON_S + 40, 1.0)
    assert done, f"session {session_id}: a closed tab must end in an interrupted session"


async def _play_to_the_end(soak: Soak, who: dict, fate: str) -> None:
    """One session's game, through its fault and every resume, to the questionnaire."""
    live, token, sid = soak.live, who["token"], who["session"]
    attempt = 1
    if fate == "close":
        await play(live, token, stop_after_turns=1)  # the participant closes the tab mid-game
        soak.counts["tab_closes"] += 1
        await _until_interrupted(live, sid)
        if await asyncio.to_thread(live.py, ABANDONED.format(sid=sid)):
            soak.counts["returns"] += 1
            attempt = 2  # they come back: the page's sync resumes the game from the last board
            seen = await play_reconnecting(live, token, start=False, attempt=attempt, timeout=GAME_TIMEOUT_S)
        else:  # another session's worker kill stopped it first: only the experimenter's resume helps
            soak.counts["closed_then_worker_died"] += 1
            seen = {"events": [{"payload": {"status": "interrupted"}}]}
    elif fate == "kill":
        seen = await play_reconnecting(live, token, fault_at_turn=2, fault=lambda: soak.kill_worker_of(sid),
                                       timeout=GAME_TIMEOUT_S)
    else:
        seen = await play_reconnecting(live, token, timeout=GAME_TIMEOUT_S)
    for _ in range(8):
        if seen["events"][-1]["payload"].get("status") == "questionnaire":
            return
        attempt = await asyncio.to_thread(live.py, RESUME.format(sid=sid))  # the experimenter resumes it
        soak.counts["resumes"] += 1
        seen = await play_reconnecting(live, token, start=False, attempt=attempt, timeout=GAME_TIMEOUT_S)
    raise AssertionError(f"session {sid} never reached its questionnaire: {seen['events'][-1]}")


async def _answer(soak: Soak, who: dict, rng: random.Random) -> None:
    """The questionnaire pages after the game, every item autosaved then submitted."""
    token = who["token"]

    def choose(instrument: str, item: str, page: str) -> Any:
        soak.given.append((token, instrument, item))
        if item.endswith("_attention"):
            return 5
        return "A robot that played." if f'id="t-{item}"' in page else rng.randint(1, 5)

    result = LoadResult()
    async with httpx.AsyncClient(base_url=soak.live.base_url, follow_redirects=True, timeout=60) as client:
        resp = await client.get(f"/p/{token}/")
        await answer_pages(client, token, resp, result, choose, rng, (0.0, 0.05))
    soak.errors += result.errors
    soak.counts["questionnaires_finished"] += result.finished


async def _participant(soak: Soak, gate: asyncio.Semaphore, index: int) -> None:
    async with gate:
        rng = random.Random(soak.rng.random())
        who = await asyncio.to_thread(enroll, soak.live, SLUG)
        fate = FATES[index % len(FATES)] if index < len(FATES) else rng.choice(FATES)
        soak.counts["started"] += 1
        soak.counts[f"fate_{fate}"] += 1
        await _play_to_the_end(soak, who, fate)
        await _answer(soak, who, rng)


async def _soak(soak: Soak) -> None:
    gate = asyncio.Semaphore(AT_ONCE)
    await asyncio.gather(*(_participant(soak, gate, i) for i in range(SOAK_N)))


def test_soak_leaves_nothing_running_and_stores_every_answer_once(faulty):
    faulty.stack.start_worker(name=LIVE_WORKERS[1], concurrency=WORKER_CONCURRENCY, queues=("live",))
    faulty.py(STUDY.format(slug=SLUG, n=SOAK_N, abandon=ABANDON_S))
    soak = Soak(faulty, random.Random(SEED))
    asyncio.run(_soak(soak))
    final = faulty.py(FINAL.format(slug=SLUG))
    answers = Counter(tuple(a) for a in final["answers"])
    counts = {**soak.counts, "completed": final["statuses"].get("completed", 0),
              "interrupted": final["interrupted_events"], "restarted": final["attempts"] - SOAK_N,
              "answers": sum(answers.values())}
    print(f"\nsoak of {SOAK_N} sessions: {dict(sorted(counts.items()))}")
    assert soak.errors == []
    assert final["statuses"] == {"completed": SOAK_N}, final["statuses"]
    assert not {"running", "scheduled"} & set(final["all_statuses"]), final["all_statuses"]
    for sid, seqs in final["seqs"].items():
        assert seqs == list(range(1, len(seqs) + 1)), f"session {sid}: events lost or twice: {seqs}"
    assert max(answers.values()) == 1, [a for a, n in answers.items() if n > 1]
    assert set(answers) == set(soak.given)  # every answer given is stored, nothing else
    assert soak.counts["kills"] >= 1 and soak.counts["tab_closes"] >= 1
    # every fault interrupts a session; a closed tab whose worker was then killed is one session hit twice
    hit = soak.counts["kills"] + soak.counts["tab_closes"] - soak.counts["closed_then_worker_died"]
    assert counts["interrupted"] >= hit, counts
