"""A live session's status walk: launch, claim, heartbeat, pause, abort, game over, interrupt, restart.

Keyword-only and atomic like the design services. Every status change is also a ``status``
event (``record.status_event``), so the session's record shows who paused or stopped it and why.
Workers are asked for a session through the task registry after commit (``infra.queue``).
"""

from __future__ import annotations

import logging
import os
import socket
from collections.abc import Callable
from datetime import timedelta
from typing import Any

from django.db import transaction
from django.db.models import Q
from django.utils import timezone
from django.utils.translation import gettext_noop
from kombu import exceptions as kombu_exceptions

from cognition.seeds import derived_seed
from studyapp import errors
from studyapp.audit.services import actor_label, audit_record
from studyapp.errors import StudyError
from studyapp.infra import queue
from studyapp.journey.sessions import session_start
from studyapp.live import state as live_state
from studyapp.live.record import event_record, status_event
from studyapp.models import Session

RUNNING_STATUSES = (Session.Status.RUNNING, Session.Status.PAUSED)

NOT_INTERRUPTED = "Session {session} is {status}: only an interrupted session can be restarted or resumed."
NOTHING_TO_RESUME = "Session {session} has no stored board to resume from; restart it instead."
NOT_ACTIVE = "Session {session} is {status}, so it cannot be paused, resumed or aborted."
ABORT_NEEDS_REASON = "Please give a reason for aborting the session."

PAUSED_BY_TIMEOUT = "timeout"
PAUSED_BY_EXPERIMENTER = "experimenter"

#: The participant pressed Start while the broker was down: the session is scheduled again.
LAUNCH_QUEUE_DOWN = gettext_noop(
    "The game cannot start right now: the robot's server is not reachable. Please wait a minute "
    "and press Start again, or come back later with the same link. Nothing you did is lost.")
#: An experimenter's restart or resume could not be handed to a worker: the session stays interrupted.
RELAUNCH_QUEUE_DOWN = ("Session {session} could not be handed to a worker because the task queue is not reachable "
                       "({error}); it stays interrupted. Try again once the broker runs.")
REASON_QUEUE_DOWN = "the task queue was not reachable"
REASON_WORKER_STOPPED = "the worker stopped (no heartbeat)"
REASON_NEVER_CLAIMED = "no worker picked the session up within {seconds:.0f} s"
#: Publishing gives up quickly: the participant is waiting for an answer on the page.
PUBLISH_RETRY = {"max_retries": 2, "interval_start": 0.0, "interval_step": 0.5, "interval_max": 0.5}

log = logging.getLogger(__name__)


def worker_name() -> str:
    """This process as a worker identity (host + pid), so a heartbeat proves who holds a session."""
    return f"{socket.gethostname()}:{os.getpid()}"


def _control_after_commit(session_id: int, command: dict[str, Any], **state: Any) -> None:
    """Tell the worker (and the live state) only once the status change is committed: a rolled-back
    pause or abort must not stop a game whose row still says it runs."""

    def send() -> None:
        if state:
            live_state.set_state(session_id, **state)
        live_state.push_control(session_id, command)

    transaction.on_commit(send)


# --- start, claim, heartbeat -------------------------------------------------------------------
@transaction.atomic
def session_launch(*, session: Session) -> Session:
    """The participant starts the game: the session runs and a worker is asked, after commit."""
    session = session_start(session=session)
    session.worker = ""
    session.heartbeat_at = None
    session.queued_at = timezone.now()
    session.save(update_fields=["worker", "heartbeat_at", "queued_at"])
    status_event(session, Session.Status.RUNNING, "started", "participant")
    _hand_to_worker_on_commit(session.pk, _unlaunch)
    return session


def _hand_to_worker_on_commit(session_id: int, on_unreachable: Callable[[int, Exception], str]) -> None:
    """Publish ``run_session`` after commit; if the broker is down, ``on_unreachable`` undoes the
    launch (so nothing stays running without a worker) and its message is raised to the caller."""

    def publish() -> None:
        try:
            queue.task(queue.RUN_SESSION).apply_async(args=(session_id,), retry=True, retry_policy=PUBLISH_RETRY)
        except (OSError, ConnectionError, kombu_exceptions.OperationalError) as exc:
            log.warning("session %s not queued: %s", session_id, exc)
            raise StudyError(on_unreachable(session_id, exc)) from exc

    transaction.on_commit(publish)


@transaction.atomic
def _unlaunch(session_id: int, error: Exception) -> str:
    """The participant's Start reached no broker: back to scheduled, so Start can be pressed again."""
    session = Session.objects.select_for_update().get(pk=session_id)
    if session.status == Session.Status.RUNNING and not session.worker:
        session.status = Session.Status.SCHEDULED
        session.started_at = None
        session.queued_at = None
        session.save(update_fields=["status", "started_at", "queued_at"])
        status_event(session, Session.Status.SCHEDULED, REASON_QUEUE_DOWN, "system")
    return LAUNCH_QUEUE_DOWN


def _interrupt_unqueued(session_id: int, error: Exception) -> str:
    """A restart or resume reached no broker: interrupted again, with the reason, for a later try."""
    session = session_interrupt(session_id=session_id, reason=REASON_QUEUE_DOWN, worker="")
    index = session.index if session else Session.objects.get(pk=session_id).index
    return RELAUNCH_QUEUE_DOWN.format(session=index, error=error)


@transaction.atomic
def session_claim(*, session_id: int, worker: str, stale_after_s: float) -> Session | None:
    """Take a running session for this worker, unless a live worker already holds it.

    This is what makes ``run_session`` idempotent under ``acks_late`` redelivery: a second
    delivery finds the session held (fresh heartbeat) or no longer running, and does nothing.
    """
    session = Session.objects.select_for_update().filter(pk=session_id).first()
    if session is None or session.status not in RUNNING_STATUSES:
        return None
    fresh = session.heartbeat_at is not None and \
        timezone.now() - session.heartbeat_at < timedelta(seconds=stale_after_s)
    if session.worker and session.worker != worker and fresh:
        return None
    session.worker = worker
    session.heartbeat_at = timezone.now()
    session.save(update_fields=["worker", "heartbeat_at"])
    return session


def session_heartbeat(*, session_id: int, worker: str) -> bool:
    """Prove this worker still runs the session; False means someone took it away."""
    return Session.objects.filter(pk=session_id, worker=worker, status__in=RUNNING_STATUSES).update(
        heartbeat_at=timezone.now()) == 1


def session_release(*, session_id: int, worker: str) -> None:
    """The worker stops holding the session (it ended, or the worker shuts down cleanly)."""
    Session.objects.filter(pk=session_id, worker=worker).update(worker="")


def session_store_snapshot(*, session_id: int, worker: str, snapshot: dict[str, Any]) -> bool:
    """Keep the last consistent board and memories with the session (resume reads it)."""
    return Session.objects.filter(pk=session_id, worker=worker).update(
        memory={"snapshot": snapshot, "at": timezone.now().isoformat()}) == 1


# --- status walk while running -----------------------------------------------------------------
@transaction.atomic
def session_pause(*, session_id: int, reason: str, by: Any = "system") -> Session:
    """Pause visibly (experimenter, or the participant did not move in time)."""
    session = Session.objects.select_for_update().get(pk=session_id)
    if session.status == Session.Status.PAUSED:
        return session
    if session.status != Session.Status.RUNNING:
        raise StudyError(NOT_ACTIVE.format(session=session.index, status=session.status))
    session.status = Session.Status.PAUSED
    session.paused_at = timezone.now()
    session.status_reason = reason[:300]
    session.save(update_fields=["status", "paused_at", "status_reason"])
    status_event(session, Session.Status.PAUSED, reason, actor_label(by))
    _control_after_commit(session.pk, {"op": "pause", "reason": reason}, paused=reason)
    audit_record(actor=by, study=session.participant.study, action="session_pause",
                 target=f"{session.participant.code}/{session.index}", details={"reason": reason})
    return session


@transaction.atomic
def session_unpause(*, session_id: int, reason: str = "resumed", by: Any = "system") -> Session:
    """Back to running after a pause."""
    session = Session.objects.select_for_update().get(pk=session_id)
    if session.status == Session.Status.RUNNING:
        return session
    if session.status != Session.Status.PAUSED:
        raise StudyError(NOT_ACTIVE.format(session=session.index, status=session.status))
    session.status = Session.Status.RUNNING
    session.paused_at = None
    session.status_reason = ""
    session.save(update_fields=["status", "paused_at", "status_reason"])
    status_event(session, Session.Status.RUNNING, reason, actor_label(by))
    _control_after_commit(session.pk, {"op": "resume"}, paused="")
    audit_record(actor=by, study=session.participant.study, action="session_unpause",
                 target=f"{session.participant.code}/{session.index}", details={"reason": reason})
    return session


@transaction.atomic
def session_abort(*, session_id: int, reason: str, actor: Any) -> Session:
    """Stop a session for good (with the experimenter's reason, audited); events are kept."""
    reason = (reason or "").strip()
    if not reason:
        raise StudyError(ABORT_NEEDS_REASON)
    session = Session.objects.select_for_update().select_related("participant__study").get(pk=session_id)
    if session.status not in (*RUNNING_STATUSES, Session.Status.INTERRUPTED, Session.Status.SCHEDULED):
        raise StudyError(NOT_ACTIVE.format(session=session.index, status=session.status))
    session.status = Session.Status.ABORTED
    session.status_reason = reason[:300]
    session.ended_at = timezone.now()
    session.save(update_fields=["status", "status_reason", "ended_at"])
    status_event(session, Session.Status.ABORTED, reason, actor_label(actor))
    _control_after_commit(session.pk, {"op": "abort", "reason": reason})
    audit_record(actor=actor, study=session.participant.study, action="session_abort",
                          target=f"{session.participant.code}/{session.index}", details={"reason": reason})
    return session


@transaction.atomic
def session_game_over(*, session_id: int, t: float, episodic_end: dict[str, Any] | None = None) -> Session:
    """The board is complete: the questionnaire comes next (the participant page follows).

    ``episodic_end``: the Episodic Memory the game ended with, kept for the participant's next
    session when the study carries memory over.
    """
    session = session_finish_game(session=Session.objects.get(pk=session_id))
    session.worker = ""
    fields = ["worker"]
    if episodic_end is not None:
        session.memory = {**(session.memory or {}), "episodic_end": episodic_end}
        fields.append("memory")
    session.save(update_fields=fields)
    event_record(session_id=session_id, kind="status", t=t,
                 payload={"status": Session.Status.QUESTIONNAIRE, "reason": "board complete", "by": "worker"})
    return session


@transaction.atomic
def session_interrupt(*, session_id: int, reason: str, worker: str | None = None) -> Session | None:
    """Mark a session interrupted (worker died, crashed or ran out of time); events are kept."""
    session = Session.objects.select_for_update().filter(pk=session_id).first()
    if session is None or session.status not in RUNNING_STATUSES:
        return None
    if worker is not None and session.worker not in ("", worker):
        return None
    session.status = Session.Status.INTERRUPTED
    session.status_reason = reason[:300]
    session.worker = ""
    session.save(update_fields=["status", "status_reason", "worker"])
    status_event(session, Session.Status.INTERRUPTED, reason, "system")
    return session


def sessions_check_interrupted(*, stale_after_s: float, unclaimed_after_s: float = 120.0) -> list[int]:
    """Nothing stays running without a worker: mark interrupted the sessions whose worker stopped
    beating for ``stale_after_s`` (killed), and those no worker claimed within ``unclaimed_after_s``
    of being queued (no worker serves the live queue, or the message was lost)."""
    now = timezone.now()
    stale = Session.objects.filter(status__in=RUNNING_STATUSES).exclude(worker="").filter(
        Q(heartbeat_at__lt=now - timedelta(seconds=stale_after_s)) | Q(heartbeat_at__isnull=True))
    queued_before = now - timedelta(seconds=unclaimed_after_s)
    # queued_at is set only when a session is handed to the live queue: a pilot's game, played
    # in-process by its job, is never mistaken for an orphan.
    unclaimed = Session.objects.filter(status__in=RUNNING_STATUSES, worker="", queued_at__lt=queued_before)
    found = [(pk, REASON_WORKER_STOPPED) for pk in stale.values_list("pk", flat=True)]
    found += [(pk, REASON_NEVER_CLAIMED.format(seconds=unclaimed_after_s))
              for pk in unclaimed.values_list("pk", flat=True)]
    marked: list[int] = []
    for session_id, reason in found:
        if session_interrupt(session_id=session_id, reason=reason):
            live_state.clear(session_id)
            marked.append(session_id)
    return marked


@transaction.atomic
def session_restart(*, session_id: int, actor: Any) -> Session:
    """Play an interrupted session again from an empty board: fresh seed, same personality."""
    session = Session.objects.select_for_update().select_related("participant__study").get(pk=session_id)
    if session.status != Session.Status.INTERRUPTED:
        raise StudyError(NOT_INTERRUPTED.format(session=session.index, status=session.status))
    old_seed = session.seed
    session.seed = derived_seed(session.seed, "restart", session.attempt + 1)
    session.attempt += 1
    session.memory = None
    session.status = Session.Status.RUNNING
    session.status_reason = ""
    session.worker = ""
    session.heartbeat_at = None
    session.started_at = timezone.now()
    session.queued_at = session.started_at
    session.save()
    status_event(session, Session.Status.RUNNING, "restarted", actor_label(actor))
    audit_record(actor=actor, study=session.participant.study, action="session_restart",
                          target=f"{session.participant.code}/{session.index}",
                          details={"attempt": session.attempt, "old_seed": old_seed, "seed": session.seed})
    _hand_to_worker_on_commit(session.pk, _interrupt_unqueued)
    return session


@transaction.atomic
def session_resume(*, session_id: int, actor: Any) -> Session:
    """Continue an interrupted session from its last stored consistent board and memories."""
    session = Session.objects.select_for_update().select_related("participant__study").get(pk=session_id)
    if session.status != Session.Status.INTERRUPTED:
        raise StudyError(NOT_INTERRUPTED.format(session=session.index, status=session.status))
    if not (session.memory or {}).get("snapshot"):
        raise StudyError(NOTHING_TO_RESUME.format(session=session.index))
    session.attempt += 1
    session.status = Session.Status.RUNNING
    session.status_reason = ""
    session.worker = ""
    session.heartbeat_at = None
    session.queued_at = timezone.now()
    session.save()
    status_event(session, Session.Status.RUNNING, "resumed from the last board", actor_label(actor))
    audit_record(actor=actor, study=session.participant.study, action="session_resume",
                          target=f"{session.participant.code}/{session.index}",
                          details={"attempt": session.attempt})
    _hand_to_worker_on_commit(session.pk, _interrupt_unqueued)
    return session


@transaction.atomic
def session_finish_game(*, session: Session, actor: Any = None) -> Session:
    """The board is complete (or the experimenter ends the game by hand): questionnaire is next.

    Ending by hand is refused while a worker plays the session (it would keep playing into a
    session already at its questionnaire), and it is recorded as a ``status`` event by the
    experimenter, so the export tells a hand-ended game from a completed board.
    """
    session = Session.objects.select_for_update().get(pk=session.pk)
    if session.status not in (Session.Status.RUNNING, Session.Status.PAUSED):
        raise StudyError(errors.SESSION_NOT_RUNNING.format(session=session.index, status=session.status))
    if actor is not None and session.worker:
        raise StudyError(errors.SESSION_PLAYED_BY_WORKER.format(session=session.index))
    session.status = Session.Status.QUESTIONNAIRE
    session.game_ended_at = timezone.now()
    session.save(update_fields=["status", "game_ended_at"])
    if actor is not None:
        label = actor_label(actor)
        t = (session.game_ended_at - session.started_at).total_seconds() if session.started_at else 0.0
        event_record(session_id=session.pk, kind="status", t=t, payload={
            "status": Session.Status.QUESTIONNAIRE, "reason": "game ended by the experimenter", "by": label})
        audit_record(actor=actor, study=session.participant.study, action="session_game_done",
                     target=f"{session.participant.code}/{session.index}")
    return session
