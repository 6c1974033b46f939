"""The session runner in-process: a whole game with a bot clicking through Redis, the snapshot
it keeps, and a resume from the last consistent board after an interruption."""

from __future__ import annotations

import threading
import time

import pytest

from studyapp.live import events as event_schema
from studyapp.live import lifecycle as live_services
from studyapp.live import state as live_state
from studyapp.live.runner.config import LiveConfig
from studyapp.live.runner.run import run_live_session
from studyapp.models import Session, SessionEvent

pytestmark = pytest.mark.django_db(transaction=True)

# The heartbeat thread stays idle: the in-memory test database is not shared between threads.
CONFIG = LiveConfig(embodiment="text", viewer=False, heartbeat_s=3600, stale_after_s=5, poll_s=0.02)


def _bot(session_id: int, stop: threading.Event, moves: list[int]) -> threading.Thread:
    from cognition.game import GamePlayer, parse_board

    def run() -> None:
        while not stop.is_set():
            state = live_state.get_state(session_id)
            if state.get("turn") == "human":
                cells = parse_board(state["board"])
                legal = GamePlayer(cells).legal_cells("B") or [i for i, c in enumerate(cells) if c is None]
                live_state.push_move(session_id, legal[0])
                moves.append(legal[0])
                time.sleep(0.1)
            time.sleep(0.01)

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    return thread


def _start(participant) -> Session:
    from studyapp.journey.sessions import session_start

    session = participant.sessions.get()
    return session_start(session=session)


def test_a_whole_game_is_stored_event_for_event(redis, participant, sent):
    session = _start(participant)
    stop, moves = threading.Event(), []
    _bot(session.pk, stop, moves)
    try:
        outcome = run_live_session(session.pk, config=CONFIG, worker="w-test")
    finally:
        stop.set()
    assert outcome.result == "completed", outcome
    session.refresh_from_db()
    assert session.status == Session.Status.QUESTIONNAIRE and session.worker == ""
    assert session.memory and session.memory["snapshot"]["version"] == 1
    rows = list(SessionEvent.objects.filter(session=session).order_by("seq"))
    for row in rows:
        event_schema.validate(row.kind, row.payload)
    kinds = [r.kind for r in rows]
    assert kinds[0] == "start" and kinds[-2:] == ["end", "status"]
    assert sum(1 for r in rows if r.kind == "human_move") == len(moves)
    assert len(sent) >= len(rows)  # every stored event was sent (plus board notices)
    assert run_live_session(session.pk, config=CONFIG, worker="w-again").result == "skipped"  # idempotent


def test_resume_continues_from_the_last_board(redis, participant, sent, monkeypatch):
    session = _start(participant)
    stop, moves = threading.Event(), []
    real_pop = live_state.pop_move

    def pop_then_interrupt(session_id, timeout, **kw):
        if len(moves) >= 1 and Session.objects.get(pk=session_id).status == Session.Status.RUNNING:
            live_services.session_interrupt(session_id=session_id, reason="test: worker lost")
        return real_pop(session_id, timeout, **kw)

    monkeypatch.setattr(live_state, "pop_move", pop_then_interrupt)
    from studyapp import tasks

    monkeypatch.setattr(tasks.run_session, "apply_async", lambda args, **kw: None)  # this test runs it itself
    _bot(session.pk, stop, moves)
    try:
        first = run_live_session(session.pk, config=CONFIG, worker="w1")
        assert first.result == "aborted" and "interrupted" in first.detail
        session.refresh_from_db()
        board_before = session.memory["snapshot"]["board"]
        assert sum(c is not None for c in board_before) >= 1
        monkeypatch.setattr(live_state, "pop_move", real_pop)
        live_services.session_resume(session_id=session.pk, actor="tester")
        second = run_live_session(session.pk, config=CONFIG, worker="w2")
    finally:
        stop.set()
    assert second.result == "completed", second
    starts = list(SessionEvent.objects.filter(session=session, kind="start").order_by("seq"))
    assert [s.payload["resumed"] for s in starts] == [False, True]
    assert [s.attempt for s in starts] == [1, 2]
    first_turn = SessionEvent.objects.filter(session=session, kind="turn", attempt=2).order_by("seq").first()
    if first_turn is not None:  # the resumed game's board starts from the stored one
        placed = first_turn.payload["board"].replace("/", "")
        assert all(placed[i] != "." for i, c in enumerate(board_before) if c is not None)
    end = SessionEvent.objects.get(session=session, kind="end")
    assert end.payload["valid"] is True
