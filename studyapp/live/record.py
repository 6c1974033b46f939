"""Storing a live session's events: numbered under the session's row lock, sent after commit.

Events are numbered here (``seq`` = last + 1 under the session's row lock), so the worker and
the web server may both record events (the worker its decisions, the web side an experimenter's
pause) without ever sharing a counter.
"""

from __future__ import annotations

import time
from typing import Any

from django.db import transaction
from django.db.models import Max
from django.utils import timezone

from studyapp.live import bus as events_bus
from studyapp.live import events as event_schema
from studyapp.models import Session, SessionEvent


@transaction.atomic
def event_record(*, session_id: int, kind: str, payload: dict[str, Any], t: float,
                 attempt: int | None = None) -> SessionEvent:
    """Store one event (schema-checked) and send it to the session's group after commit."""
    event_schema.validate(kind, payload)
    session = Session.objects.select_for_update().only("id", "attempt").get(pk=session_id)
    last = SessionEvent.objects.filter(session_id=session_id).aggregate(m=Max("seq"))["m"] or 0
    row = SessionEvent.objects.create(session_id=session_id, seq=last + 1,
                                      attempt=attempt if attempt is not None else session.attempt,
                                      t=round(float(t), 3), kind=kind, payload=payload)
    events_bus.publish_event(session_id, event_schema.envelope(
        seq=row.seq, attempt=row.attempt, t=row.t, kind=kind, payload=payload, sent=time.time()))
    return row


def status_event(session: Session, status: str, reason: str, by: str) -> None:
    t = 0.0
    if session.started_at is not None:
        t = max(0.0, (timezone.now() - session.started_at).total_seconds())
    event_record(session_id=session.pk, kind="status", t=t,
                 payload={"status": status, "reason": reason, "by": by})


def _actor_label(actor: Any) -> str:
    if getattr(actor, "is_authenticated", False):
        return str(actor.username)
    return str(actor or "system")
