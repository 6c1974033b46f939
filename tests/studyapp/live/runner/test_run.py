"""The session runner in-process: a whole game with a bot clicking through Redis, the snapshot
it keeps, and a resume from the last consistent board after an interruption."""

from __future__ import annotations

import threading

import pytest

from studyapp.live import events as event_schema
from studyapp.live import lifecycle as live_services
from studyapp.live import state as live_state
from studyapp.live.runner.config import LiveConfig
from studyapp.live.runner.run import run_live_session
from studyapp.models import Session, SessionEvent

pytestmark = pytest.mark.django_db(transaction=True)

# The heartbeat thread stays idle: the in-memory test database is not shared between threads.
# The rule mapping, asked for explicitly: these games need no trained model.
CONFIG = LiveConfig(embodiment="text", viewer=False, heartbeat_s=3600, stale_after_s=5, poll_s=0.02, generator="rules")


def _start(participant) -> Session:
    from studyapp.journey.sessions import session_start

    session = participant.sessions.get()
    return session_start(session=session)


def test_a_whole_game_is_stored_event_for_event(redis, participant, sent, clicking_bot):
    session = _start(participant)
    stop, moves = threading.Event(), []
    clicking_bot(session.pk, stop, moves)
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
    assert rows[0].payload["pole_rule"] == "weighted"  # a new study's default: the paper's rule
    assert sum(1 for r in rows if r.kind == "human_move") == len(moves)
    assert len(sent) >= len(rows)  # every stored event was sent (plus board notices)
    assert run_live_session(session.pk, config=CONFIG, worker="w-again").result == "skipped"  # idempotent


def test_resume_continues_from_the_last_board(redis, participant, sent, monkeypatch, clicking_bot):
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
    clicking_bot(session.pk, stop, moves)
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


def test_the_study_pole_rule_drives_the_live_game(redis, participant, sent, clicking_bot):
    """A study that keeps the catalogue rule: each action the robot has the pole of shows that pole."""
    from cognition.actions import get_action
    from cognition.personality import Personality

    study = participant.study
    study.pole_rule = "catalogue"
    study.save(update_fields=["pole_rule"])
    session = _start(participant)
    stop, moves = threading.Event(), []
    clicking_bot(session.pk, stop, moves)
    try:
        assert run_live_session(session.pk, config=CONFIG, worker="w-test").result == "completed"
    finally:
        stop.set()
    rows = list(SessionEvent.objects.filter(session=session).order_by("seq"))
    assert rows[0].kind == "start" and rows[0].payload["pole_rule"] == "catalogue"
    poles = Personality.parse(session.personality.as_text).poles()
    owned = [r.payload for r in rows if r.kind == "action" and get_action(r.payload["action"]).pole in poles]
    assert owned and all(a["pole"] == get_action(a["action"]).pole for a in owned)


@pytest.mark.parametrize("persistence", ["participant", "session"])
def test_the_next_session_starts_from_the_memory_the_last_one_ended_with(redis, sent, clicking_bot, persistence):
    """Memory carried over (the paper's: tailored to the user) or fresh, as the study says, and recorded."""
    from django.utils import timezone

    from studyapp.design import services
    from studyapp.journey.sessions import session_start
    from studyapp.live.selectors import carried_memory
    from studyapp.models import Study

    study = services.study_create(name="Two", slug="two", seed=3, status=Study.Status.OPEN, sessions_per_participant=2,
                                  participants_per_condition=1, memory_persistence=persistence)
    participant = services.participant_enroll(study=study)
    participant.consent_at = participant.demographics_at = timezone.now()
    participant.save()
    first, second = participant.sessions.order_by("index")
    session_start(session=first)
    stop = threading.Event()
    clicking_bot(first.pk, stop, [])
    try:
        assert run_live_session(first.pk, config=CONFIG, worker="w-test").result == "completed"
    finally:
        stop.set()
    first.refresh_from_db()
    ended = first.memory["episodic_end"]
    assert ended["condition"] == ("speaking" if participant.condition.verbal else "not_speaking")
    start = SessionEvent.objects.get(session=first, kind="start").payload
    assert start["memory_persistence"] == persistence and start["memory_from"] is None  # a first session
    second = Session.objects.select_related("participant__study").get(pk=second.pk)
    expected = (ended, 1) if persistence == "participant" else (None, None)
    assert carried_memory(session=second) == expected
