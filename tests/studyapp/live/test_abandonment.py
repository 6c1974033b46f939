"""A participant who leaves: present/gone in Redis, interrupted after the study's time (slot freed:
the worker's heartbeat fails), and the game resumed from the last board when they come back."""

from __future__ import annotations

import time

import pytest

from studyapp.live import abandonment
from studyapp.live import lifecycle as live_services
from studyapp.models import Session, SessionEvent


def _claimed(participant) -> Session:
    session = live_services.session_launch(session=participant.sessions.get())
    assert live_services.session_claim(session_id=session.pk, worker="w1", stale_after_s=30) is not None
    return session


@pytest.mark.django_db(transaction=True)
def test_a_participant_gone_too_long_is_interrupted_and_the_slot_freed(redis, participant, sent, published):
    session = _claimed(participant)
    limit = participant.study.abandon_after_s
    abandonment.participant_connected(session_id=session.pk, channel="tab-1")
    abandonment.participant_connected(session_id=session.pk, channel="tab-2")
    abandonment.participant_disconnected(session_id=session.pk, channel="tab-1")
    assert abandonment.sessions_check_abandoned(now=time.time() + limit + 60) == []  # tab 2 is still open
    abandonment.participant_disconnected(session_id=session.pk, channel="tab-2")
    assert abandonment.sessions_check_abandoned(now=time.time() + limit - 5) == []  # not long enough yet
    assert abandonment.sessions_check_abandoned(now=time.time() + limit + 1) == [session.pk]
    session.refresh_from_db()
    assert session.status == Session.Status.INTERRUPTED
    assert session.status_reason == abandonment.REASON_ABANDONED.format(seconds=limit)
    assert live_services.session_heartbeat(session_id=session.pk, worker="w1") is False  # the worker stops


@pytest.mark.django_db(transaction=True)
def test_a_participant_never_seen_is_not_taken_for_gone(redis, participant, sent, published):
    _claimed(participant)
    assert abandonment.sessions_check_abandoned(now=time.time() + 10**6) == []


@pytest.mark.django_db(transaction=True)
def test_coming_back_resumes_from_the_last_board(redis, participant, sent, published):
    session = _claimed(participant)
    board = ["R", None, None, None, "B", None, None, None, None]
    assert live_services.session_store_snapshot(session_id=session.pk, worker="w1", snapshot={"board": board})
    abandonment.participant_connected(session_id=session.pk, channel="tab-1")
    abandonment.participant_disconnected(session_id=session.pk, channel="tab-1")
    assert abandonment.sessions_check_abandoned(now=time.time() + 10**4) == [session.pk]
    published.clear()
    abandonment.participant_connected(session_id=session.pk, channel="tab-9")
    back = abandonment.session_return(session_id=session.pk)
    assert back is not None and back.status == Session.Status.RUNNING and back.attempt == 2
    assert back.memory["snapshot"]["board"] == board
    assert published == [session.pk]
    last = SessionEvent.objects.filter(session=session, kind="status").order_by("-seq").first()
    assert last.payload == {"status": "running", "reason": "resumed from the last board", "by": "participant"}


@pytest.mark.django_db(transaction=True)
def test_a_crash_interruption_waits_for_the_experimenter(redis, participant, sent, published):
    session = _claimed(participant)
    live_services.session_interrupt(session_id=session.pk, reason=live_services.REASON_WORKER_STOPPED)
    abandonment.participant_connected(session_id=session.pk, channel="tab-1")
    assert abandonment.session_return(session_id=session.pk) is None
    session.refresh_from_db()
    assert session.status == Session.Status.INTERRUPTED
