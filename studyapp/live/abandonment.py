"""A participant who leaves a running game: noticed, the session interrupted and its slot freed,
and the game resumed from the last board when they come back.

The participant's game socket marks them present or gone in Redis (``state.presence_*``); the
maintenance check (``tasks.check_interrupted``) interrupts a running session whose participant
has been gone longer than the study's ``abandon_after_s``. The worker notices at its next
heartbeat (the session is no longer running) and stops, which frees its live slot.
"""

from __future__ import annotations

import time

from django.db import transaction

from studyapp.live import state as live_state
from studyapp.live.lifecycle import RUNNING_STATUSES, session_interrupt, session_restart, session_resume
from studyapp.models import Session

REASON_ABANDONED = "the participant left (disconnected for more than {seconds} s)"
_ABANDONED_PREFIX = REASON_ABANDONED.split("{", 1)[0]
RETURNED_BY = "participant"


def participant_connected(*, session_id: int, channel: str) -> None:
    """The participant's page is open: they are here (the page's sync then calls ``session_return``)."""
    live_state.presence_join(session_id, channel)


def participant_disconnected(*, session_id: int, channel: str) -> None:
    """The participant's page closed (tab closed, network lost): the clock of abandonment starts."""
    live_state.presence_leave(session_id, channel)


def was_abandoned(session: Session) -> bool:
    """Interrupted because the participant left (not by a crash the experimenter should look at)."""
    return session.status == Session.Status.INTERRUPTED and session.status_reason.startswith(_ABANDONED_PREFIX)


@transaction.atomic
def session_return(*, session_id: int) -> Session | None:
    """Resume a game its participant had left, now that they are back (from the last board, or an
    empty one if none was stored); None if there is none to resume."""
    session = Session.objects.select_for_update().filter(pk=session_id).first()
    if session is None or not was_abandoned(session):
        return None
    if (session.memory or {}).get("snapshot"):
        return session_resume(session_id=session_id, actor=RETURNED_BY)
    return session_restart(session_id=session_id, actor=RETURNED_BY)


def sessions_check_abandoned(*, now: float | None = None) -> list[int]:
    """Interrupt the running sessions whose participant has been gone longer than their study allows."""
    now = time.time() if now is None else now
    marked: list[int] = []
    running = Session.objects.filter(status__in=RUNNING_STATUSES).values_list(
        "pk", "participant__study__abandon_after_s")
    for session_id, limit in running:
        count, left_at = live_state.presence(session_id)
        if count or left_at is None or now - left_at <= limit:
            continue
        if session_interrupt(session_id=session_id, reason=REASON_ABANDONED.format(seconds=limit)):
            live_state.clear(session_id)
            marked.append(session_id)
    return marked
