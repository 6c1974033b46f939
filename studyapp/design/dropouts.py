"""Dropouts keep the design balanced: an inactive participant's schedule row goes to the next arrival.

A participant who consented and then stops (no page seen for the study's ``dropout_after_s``,
default 2 hours, and no game running) becomes ``dropped_out``. Their completed sessions are kept
(exports flag them); their sessions not yet played are aborted; their schedule row is released, so
``participant_enroll`` gives it to the next person — counterbalancing is completed by replacements,
the usual practice in counterbalanced lab designs.
"""

from __future__ import annotations

from datetime import datetime, timedelta

from django.db import transaction
from django.db.models import Q
from django.db.models.functions import Coalesce, Greatest
from django.utils import timezone

from studyapp.audit.services import audit_record
from studyapp.models import Participant, Session, Study

DROPPED_REASON = "the participant dropped out (inactive for {hours:g} h)"
PLAYING = (Session.Status.RUNNING, Session.Status.PAUSED)


def _inactive(study: Study, now: datetime) -> list[int]:
    """Consented, unfinished participants of ``study`` not seen since its dropout time, none playing."""
    cutoff = now - timedelta(seconds=study.dropout_after_s)
    return list(
        Participant.objects.filter(study=study, pilot=False, status=Participant.Status.ACTIVE,
                                   consent_at__isnull=False, schedule_row__isnull=False)
        .annotate(seen=Greatest(Coalesce("last_seen_at", "consent_at"), "consent_at"))
        .filter(seen__lt=cutoff)
        .exclude(sessions__status__in=PLAYING)
        .values_list("pk", flat=True)
    )


@transaction.atomic
def participant_drop_out(*, participant_id: int, now: datetime) -> bool:
    """Mark one participant dropped out and release their row (False if they came back meanwhile)."""
    p = Participant.objects.select_for_update().select_related("study", "schedule_row").get(pk=participant_id)
    cutoff = now - timedelta(seconds=p.study.dropout_after_s)
    seen = max(t for t in (p.last_seen_at, p.consent_at) if t is not None)
    if p.status != Participant.Status.ACTIVE or p.schedule_row is None or seen >= cutoff or \
            p.sessions.filter(status__in=PLAYING).exists():
        return False
    reason = DROPPED_REASON.format(hours=p.study.dropout_after_s / 3600)
    row = p.schedule_row
    p.sessions.filter(Q(status=Session.Status.SCHEDULED) | Q(status=Session.Status.INTERRUPTED)).update(
        status=Session.Status.ABORTED, status_reason=reason[:300], ended_at=now)
    p.status, p.released_row, p.schedule_row = Participant.Status.DROPPED_OUT, row, None
    p.save(update_fields=["status", "released_row", "schedule_row"])
    audit_record(actor="system", study=p.study, action="participant_dropout", target=p.code,
                 details={"row": row.index, "condition": p.condition.key, "reason": reason})
    return True


def participants_drop_inactive(*, now: datetime | None = None) -> list[int]:
    """Periodic: every open study's inactive participants drop out; returns their ids."""
    now = now or timezone.now()
    dropped: list[int] = []
    for study in Study.objects.filter(status=Study.Status.OPEN):
        dropped += [pk for pk in _inactive(study, now) if participant_drop_out(participant_id=pk, now=now)]
    return dropped
