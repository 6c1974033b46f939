"""Reads of live sessions for the participant page, the monitor and the viewer proxy. No writes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from django.db.models import QuerySet

from studyapp.live import events as event_schema
from studyapp.models import Participant, Session, SessionEvent

ACTIVE_STATUSES = (Session.Status.RUNNING, Session.Status.PAUSED, Session.Status.INTERRUPTED)
OPEN_STATUSES = (Session.Status.SCHEDULED, *ACTIVE_STATUSES)
REPLAY_LIMIT = 5000


def participant_live_session(*, participant: Participant) -> Session | None:
    """The session the participant's game page is about: the first one not yet played out."""
    return (participant.sessions.select_related("personality").filter(status__in=OPEN_STATUSES)
            .order_by("index").first())


def events_since(*, session_id: int, after_seq: int = 0, limit: int = REPLAY_LIMIT) -> list[dict[str, Any]]:
    """Stored events after ``after_seq`` in websocket form (a reconnecting browser's replay)."""
    rows = (SessionEvent.objects.filter(session_id=session_id, seq__gt=after_seq)
            .order_by("seq").values("seq", "attempt", "t", "kind", "payload")[:limit])
    return [event_schema.envelope(**row) for row in rows]


def live_sessions() -> QuerySet[Session]:
    """Sessions an experimenter may want to watch or act on now (running, paused, interrupted)."""
    return (Session.objects.filter(status__in=ACTIVE_STATUSES)
            .select_related("participant__study", "participant__condition", "personality")
            .order_by("-started_at", "id"))


def recent_sessions(limit: int = 20) -> QuerySet[Session]:
    """Sessions whose game ended recently (questionnaire, completed, aborted)."""
    return (Session.objects.exclude(status__in=OPEN_STATUSES).exclude(started_at=None)
            .select_related("participant__study", "participant__condition", "personality")
            .order_by("-started_at")[:limit])


def session_for_monitor(*, session_id: int) -> Session | None:
    """One session with what the monitor header shows."""
    return (Session.objects.select_related("participant__study", "participant__condition", "personality")
            .filter(pk=session_id).first())


@dataclass(frozen=True)
class SessionSummary:
    """The JSON the monitor and the participant page get on connecting."""

    session_id: int
    index: int
    status: str
    reason: str
    attempt: int
    verbal: bool
    language: str
    webcam: bool
    personality: str
    participant: str
    last_seq: int

    def to_dict(self) -> dict[str, Any]:
        """JSON-safe form."""
        return dict(self.__dict__)


def session_summary(*, session: Session) -> SessionSummary:
    """The experimenters' summary (a participant gets ``live.projection.participant_summary`` of it)."""
    participant = session.participant
    last = SessionEvent.objects.filter(session=session).order_by("-seq").values_list("seq", flat=True).first()
    return SessionSummary(
        session_id=session.pk, index=session.index, status=session.status, reason=session.status_reason,
        attempt=session.attempt, verbal=participant.condition.verbal, language=participant.study.language,
        webcam=participant.study.webcam,
        personality=session.personality.label, participant=participant.code, last_seq=last or 0,
    )


def speech_event_of_participant(*, participant: Participant, seq: int) -> SessionEvent | None:
    """A stored speech event of one of this participant's sessions (the WAV fallback renders it)."""
    session = participant_live_session(participant=participant)
    if session is None:
        return None
    return SessionEvent.objects.filter(session=session, seq=seq, kind="speech").first()
