"""Reads of live sessions for the participant page, the monitor and the viewer proxy. No writes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from django.db.models import QuerySet

from studyapp.live import events as event_schema
from studyapp.models import MemoryPersistence, Participant, Session, SessionEvent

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


def carried_memory(*, session: Session) -> tuple[dict[str, Any] | None, int | None]:
    """The Episodic Memory a new game starts from, and the index of the session it comes from.

    When the study carries memory over, it is the one the participant's latest earlier session
    ended its game with; otherwise (or for a first session) (None, None): the initial table.
    """
    if session.participant.study.memory_persistence != MemoryPersistence.PARTICIPANT:
        return None, None
    earlier = (Session.objects.filter(participant_id=session.participant_id, index__lt=session.index)
               .exclude(memory=None).order_by("-index").only("index", "memory"))
    for previous in earlier:
        end = (previous.memory or {}).get("episodic_end")
        if end:
            return end, previous.index
    return None, None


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


# --- the waiting room -----------------------------------------------------------------------------
#: Until a game has been played here, a game is assumed to take this long (for the expected wait).
DEFAULT_GAME_S = 600.0
GAMES_FOR_MEAN = 50


def busy_slots() -> int:
    """Live slots taken: sessions handed to the live queue that still run, are paused or wait for
    their worker (a pilot's in-process game never was handed, so it takes none)."""
    return Session.objects.filter(status__in=(Session.Status.RUNNING, Session.Status.PAUSED),
                                  queued_at__isnull=False).count()


def mean_game_s() -> float:
    """How long the recent games took from start to board complete."""
    rows = (Session.objects.exclude(game_ended_at=None).exclude(started_at=None)
            .order_by("-game_ended_at").values_list("started_at", "game_ended_at")[:GAMES_FOR_MEAN])
    spans = [(end - start).total_seconds() for start, end in rows if end > start]
    return sum(spans) / len(spans) if spans else DEFAULT_GAME_S


def expected_wait_s(*, place: int, capacity: int, mean_s: float | None = None) -> float:
    """About how long the one at ``place`` waits: every slot frees once per game, in turn."""
    mean_s = mean_game_s() if mean_s is None else mean_s
    return round(place * mean_s / max(1, capacity), 1)


@dataclass(frozen=True)
class WaitingRow:
    """One session in the waiting room, as the monitor shows it."""

    session: Session
    place: int
    waited_s: float
    expected_wait_s: float


def waiting_room(*, line: list[tuple[int, float]], capacity: int, now: float) -> list[WaitingRow]:
    """The line (from ``live.state.admission_line``) with each session's row, place and waits."""
    sessions = Session.objects.select_related("participant__study", "participant__condition").in_bulk(
        [sid for sid, _ in line])
    mean_s = mean_game_s()
    return [WaitingRow(session=sessions[sid], place=place, waited_s=round(max(0.0, now - since), 1),
                       expected_wait_s=expected_wait_s(place=place, capacity=capacity, mean_s=mean_s))
            for place, (sid, since) in enumerate(line, start=1) if sid in sessions]
