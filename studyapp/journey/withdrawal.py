"""A participant withdraws: participation ends, a running game stops, the slot goes to a replacement.

Withdrawing is the participant's right at any time after consenting (before, declining is the way
out). It is idempotent: a second click, a second tab or the back button changes nothing and
writes nothing. What was recorded stays until a researcher erases it on request; the withdrawal
itself is in the audit log (who, when, which sessions stopped, which schedule row was freed).
"""

from __future__ import annotations

from django.db import transaction
from django.utils import timezone
from django.utils.translation import gettext_lazy as _

from studyapp.audit.services import audit_record
from studyapp.errors import StudyError
from studyapp.journey.consent import participant_actor
from studyapp.live.lifecycle import session_abort
from studyapp.models import Participant, Session

WITHDRAW_NOTHING_TO_END = _("Your participation has already ended, so there is nothing to withdraw from.")
WITHDRAW_REASON = "the participant withdrew"
#: Sessions a withdrawal stops (a game in progress, or one still to come).
STOPPED_STATUSES = (Session.Status.SCHEDULED, Session.Status.RUNNING, Session.Status.PAUSED,
                    Session.Status.INTERRUPTED)


@transaction.atomic
def participant_withdraw(*, participant: Participant) -> Participant:
    """End the participation: stop open sessions, free the schedule row, record it once."""
    participant = Participant.objects.select_for_update().select_related("study", "schedule_row").get(
        pk=participant.pk)
    if participant.status == Participant.Status.WITHDRAWN:
        return participant
    if participant.status != Participant.Status.ACTIVE:
        raise StudyError(str(WITHDRAW_NOTHING_TO_END))
    actor = participant_actor(participant)
    stopped = []
    for session in participant.sessions.filter(status__in=STOPPED_STATUSES).order_by("index"):
        session_abort(session_id=session.pk, reason=WITHDRAW_REASON, actor=actor)
        stopped.append(session.index)
    row = participant.schedule_row
    participant.status = Participant.Status.WITHDRAWN
    participant.withdrawn_at = timezone.now()
    participant.schedule_row = None  # the next enrollment of this condition takes the row
    participant.save(update_fields=["status", "withdrawn_at", "schedule_row"])
    audit_record(actor=actor, action="participant_withdraw", study=participant.study, target=participant.code,
                 details={"stopped_sessions": stopped, "freed_row": row.index if row else None})
    return participant
