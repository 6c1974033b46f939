"""Retention: a study keeps identifying data only for its retention period after a participation ends.

Past it, ``purge_study`` removes what could identify a person (demographics, open text answers, the
panel id and what the panel sent along, the secret link) and keeps the anonymous scores, so the
analysis still runs while nobody can be traced back. The purge is audited like an erasure: a
tombstone naming who, when and how many — never what was removed.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime, timedelta

from django.db import transaction
from django.db.models import Max, QuerySet
from django.utils import timezone

from questionnaires.models import Answer
from studyapp.audit.services import audit_record
from studyapp.models import Participant, Study, new_token

#: A participation in one of these states is over; its clock starts at the last thing that happened.
ENDED_STATUSES = (Participant.Status.COMPLETED, Participant.Status.WITHDRAWN, Participant.Status.DECLINED,
                  Participant.Status.DROPPED_OUT)
PURGE_SUMMARY = ("{verb} the identifying data of {count} participant(s) of study {slug} whose participation "
                 "ended more than {days} days ago (before {cutoff}): demographics, {answers} open text "
                 "answer(s), panel ids and links; anonymous scores kept.")
PURGE_CODES = "Participants: {codes}."


@dataclass(frozen=True)
class PurgeResult:
    """What a purge removed (or, on a dry run, would remove)."""

    codes: list[str]
    open_answers: int
    cutoff: datetime
    dry_run: bool


def participation_ended_at(participant: Participant) -> datetime | None:
    """The last moment of an ended participation (None while it goes on)."""
    if participant.status not in ENDED_STATUSES:
        return None
    last_session = participant.sessions.aggregate(at=Max("ended_at"))["at"]
    moments = [participant.withdrawn_at, participant.declined_at, participant.last_seen_at,
               participant.demographics_at, participant.consent_at, last_session]
    return max((m for m in moments if m is not None), default=participant.created_at)


def open_answers(participant: Participant) -> QuerySet[Answer]:
    """The participant's free-text answers that still hold text."""
    return Answer.objects.filter(response__session__participant=participant).exclude(text="")


def scrub_identifying(participant: Participant, *, at: datetime) -> int:
    """Blank what identifies the person and kill the old link; returns how many open answers were blanked."""
    blanked = open_answers(participant).update(text="")
    participant.age = None
    participant.gender = ""
    participant.robot_experience = ""
    participant.panel_id = ""
    participant.panel_extra = {}
    participant.token = new_token()
    participant.purged_at = at
    participant.save(update_fields=["age", "gender", "robot_experience", "panel_id", "panel_extra", "token",
                                    "purged_at"])
    return blanked


def purge_due(*, study: Study, now: datetime) -> list[Participant]:
    """Participants of the study past the retention period and not purged yet."""
    cutoff = now - timedelta(days=study.retention_days)
    due = []
    for p in study.participants.filter(status__in=ENDED_STATUSES, purged_at__isnull=True).order_by("code"):
        ended = participation_ended_at(p)
        if ended is not None and ended < cutoff:
            due.append(p)
    return due


@transaction.atomic
def study_purge(*, study: Study, actor: object, dry_run: bool = False, now: datetime | None = None) -> PurgeResult:
    """Remove the identifying data past the retention period; a dry run only counts."""
    now = now or timezone.now()
    due = purge_due(study=study, now=now)
    cutoff = now - timedelta(days=study.retention_days)
    if dry_run:
        return PurgeResult(codes=[p.code for p in due], open_answers=sum(open_answers(p).count() for p in due),
                           cutoff=cutoff, dry_run=True)
    blanked = sum(scrub_identifying(p, at=now) for p in due)
    if due:
        audit_record(actor=actor, action="study_purge", study=study, target=study.slug,
                     details={"participants": len(due), "retention_days": study.retention_days,
                              "cutoff": cutoff.isoformat()})
    return PurgeResult(codes=[p.code for p in due], open_answers=blanked, cutoff=cutoff, dry_run=False)


def purge_summary(result: PurgeResult, *, study: Study) -> str:
    """The purge in words, for the command's output."""
    verb = "Would remove" if result.dry_run else "Removed"
    text = PURGE_SUMMARY.format(verb=verb, count=len(result.codes), slug=study.slug, days=study.retention_days,
                                cutoff=result.cutoff.date().isoformat(), answers=result.open_answers)
    return text + (" " + PURGE_CODES.format(codes=", ".join(result.codes)) if result.codes else "")
