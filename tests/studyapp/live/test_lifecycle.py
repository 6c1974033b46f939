"""Nothing stays running without a worker: unclaimed and dead-worker sessions are interrupted, and a
launch whose publish reaches no broker is undone and tells the participant in words."""

from __future__ import annotations

from datetime import timedelta

import pytest
from django.utils import timezone
from kombu import exceptions as kombu_exceptions

from studyapp.errors import StudyError
from studyapp.live import lifecycle as live_services
from studyapp.models import Session, SessionEvent


@pytest.fixture
def broker_down(monkeypatch) -> None:
    from studyapp import tasks

    def refuse(args, **kw):
        raise kombu_exceptions.OperationalError("Error 111 connecting to redis: Connection refused.")

    monkeypatch.setattr(tasks.run_session, "apply_async", refuse)


def _statuses(session: Session) -> list[tuple[str, str]]:
    return [(e.payload["status"], e.payload["reason"])
            for e in SessionEvent.objects.filter(session=session, kind="status").order_by("seq")]


@pytest.mark.django_db(transaction=True)
def test_a_session_no_worker_claims_is_interrupted_after_the_bound(redis, participant, sent, published):
    session = live_services.session_launch(session=participant.sessions.get())
    assert published == [session.pk] and session.queued_at is not None
    assert live_services.sessions_check_interrupted(stale_after_s=30, unclaimed_after_s=60) == []
    Session.objects.filter(pk=session.pk).update(queued_at=timezone.now() - timedelta(seconds=61))
    assert live_services.sessions_check_interrupted(stale_after_s=30, unclaimed_after_s=60) == [session.pk]
    session.refresh_from_db()
    assert session.status == Session.Status.INTERRUPTED
    assert session.status_reason == live_services.REASON_NEVER_CLAIMED.format(seconds=60)
    assert session.heartbeat_at is None  # the case the old query missed: it compared a NULL heartbeat


@pytest.mark.django_db(transaction=True)
def test_a_claimed_session_without_heartbeat_counts_as_stale(redis, participant, sent, published):
    session = live_services.session_launch(session=participant.sessions.get())
    Session.objects.filter(pk=session.pk).update(worker="w1", heartbeat_at=None)
    assert live_services.sessions_check_interrupted(stale_after_s=30) == [session.pk]
    session.refresh_from_db()
    assert session.status_reason == live_services.REASON_WORKER_STOPPED


@pytest.mark.django_db(transaction=True)
def test_an_in_process_pilot_game_is_not_an_orphan(redis, participant, sent):
    from studyapp.journey.sessions import session_start

    session = session_start(session=participant.sessions.get())
    Session.objects.filter(pk=session.pk).update(started_at=timezone.now() - timedelta(hours=1))
    assert live_services.sessions_check_interrupted(stale_after_s=30, unclaimed_after_s=60) == []


@pytest.mark.django_db(transaction=True)
def test_a_launch_reaching_no_broker_goes_back_to_scheduled(redis, participant, sent, broker_down):
    with pytest.raises(StudyError) as err:
        live_services.session_launch(session=participant.sessions.get())
    assert err.value.message == live_services.LAUNCH_QUEUE_DOWN
    assert "wait" in err.value.message and "come back" in err.value.message
    session = participant.sessions.get()
    assert session.status == Session.Status.SCHEDULED and session.started_at is None
    assert _statuses(session) == [("running", "started"), ("scheduled", live_services.REASON_QUEUE_DOWN)]


@pytest.mark.django_db(transaction=True)
def test_a_restart_reaching_no_broker_stays_interrupted(redis, participant, sent, published, monkeypatch):
    session = live_services.session_launch(session=participant.sessions.get())
    live_services.session_interrupt(session_id=session.pk, reason="test")
    from studyapp import tasks

    def refuse(args, **kw):
        raise kombu_exceptions.OperationalError("Connection refused.")

    monkeypatch.setattr(tasks.run_session, "apply_async", refuse)
    with pytest.raises(StudyError) as err:
        live_services.session_restart(session_id=session.pk, actor="tester")
    assert err.value.message.startswith(f"Session {session.index} could not be handed to a worker")
    session.refresh_from_db()
    assert session.status == Session.Status.INTERRUPTED
    assert session.status_reason == live_services.REASON_QUEUE_DOWN
