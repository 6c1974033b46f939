"""Every read the dashboard, the exports and the commands make. No writes here."""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass

from django.db.models import Count, Prefetch, Q, QuerySet

from studyapp import errors
from studyapp.errors import StudyError
from studyapp.models import Condition, Participant, Personality, ScheduleEntry, Session, Study


def study_get(*, slug: str) -> Study:
    """The study with this slug, or a researcher-readable error."""
    try:
        return Study.objects.get(slug=slug)
    except Study.DoesNotExist as exc:
        raise StudyError(errors.UNKNOWN_STUDY.format(slug=slug)) from exc


def study_list() -> QuerySet[Study]:
    """Studies with their real (non-pilot) participant counts."""
    return Study.objects.annotate(
        n_participants=Count("participants", filter=Q(participants__pilot=False), distinct=True),
        n_pilot=Count("participants", filter=Q(participants__pilot=True), distinct=True),
    )


@dataclass(frozen=True)
class BalanceCell:
    """How often a personality meets participants at a session position: enrolled vs planned."""

    filled: int
    planned: int


@dataclass(frozen=True)
class BalanceTable:
    """The balance of one condition, personality × session position."""

    condition: Condition
    positions: tuple[int, ...]
    rows: tuple[tuple[Personality, tuple[BalanceCell, ...], BalanceCell], ...]
    enrolled: int
    planned: int
    completed: int = 0      # rows whose participant finished every session
    dropped_out: int = 0    # participants who dropped out and gave their row back for a replacement

    @property
    def in_progress(self) -> int:
        """Rows held by someone who has not finished yet."""
        return self.enrolled - self.completed


def study_balance(*, study: Study) -> list[BalanceTable]:
    """Per condition, personality × position counts of real participants against the plan."""
    positions = tuple(range(1, study.sessions_per_participant + 1))
    personalities = list(study.personalities.all())
    tables = []
    for condition in study.conditions.all():
        entries = ScheduleEntry.objects.filter(row__condition=condition, row__pilot=False)
        planned = Counter(entries.values_list("personality_id", "position"))
        filled = Counter(
            entries.filter(row__participant__isnull=False).values_list("personality_id", "position")
        )
        rows = []
        for p in personalities:
            cells = tuple(BalanceCell(filled[(p.id, pos)], planned[(p.id, pos)]) for pos in positions)
            total = BalanceCell(sum(c.filled for c in cells), sum(c.planned for c in cells))
            rows.append((p, cells, total))
        n_rows = condition.schedule_rows.filter(pilot=False)
        tables.append(
            BalanceTable(
                condition=condition,
                positions=positions,
                rows=tuple(rows),
                enrolled=n_rows.filter(participant__isnull=False).count(),
                planned=n_rows.count(),
                completed=n_rows.filter(participant__status=Participant.Status.COMPLETED).count(),
                dropped_out=condition.participants.filter(pilot=False, status=Participant.Status.DROPPED_OUT).count(),
            )
        )
    return tables


def participant_list(*, study: Study, include_pilot: bool = True) -> QuerySet[Participant]:
    """Participants with their sessions (schedule order) and condition, for the dashboard."""
    qs = study.participants.select_related("condition").prefetch_related(
        Prefetch("sessions", queryset=Session.objects.select_related("personality").order_by("index"))
    )
    return qs if include_pilot else qs.filter(pilot=False)


def session_by_id(*, participant: Participant, session_id: object) -> Session | None:
    """The participant's own session from an id a request carries; None for garbage, an unknown id
    or someone else's session (one answer for all three). The participant already loaded (with its
    study) is attached, so the lookup joins nothing."""
    try:
        pk = int(str(session_id))
    except ValueError:
        return None
    try:
        session = Session.objects.get(pk=pk, participant=participant)
    except (Session.DoesNotExist, OverflowError):  # OverflowError: an id beyond the database's integers
        return None
    session.participant = participant
    return session


def schedule_rows(*, study: Study, include_pilot: bool = False) -> Iterator[dict[str, object]]:
    """One row per enrolled participant's session, in the ``export_schedule`` CSV layout."""
    sessions = (
        Session.objects.filter(participant__study=study)
        .select_related("participant__condition", "personality")
        .order_by("participant__created_at", "participant__id", "index")
    )
    if not include_pilot:
        sessions = sessions.filter(participant__pilot=False)
    for s in sessions:
        yield {
            "participant": s.participant.code,
            "condition": s.participant.condition.key,
            "session_index": s.index,
            "personality": s.personality.label,
            "w_c": s.personality.w_c,
            "w_e": s.personality.w_e,
            "w_a": s.personality.w_a,
        }
