"""A participant's sessions in order: the next scheduled one starts, a questionnaire completes it."""

from __future__ import annotations

from django.db import transaction
from django.utils import timezone

from studyapp import errors
from studyapp.errors import StudyError
from studyapp.models import Participant, Session


@transaction.atomic
def session_start(*, session: Session) -> Session:
    """Mark a session running (only the next scheduled one of a consenting participant)."""
    session = Session.objects.select_for_update().select_related("participant").get(pk=session.pk)
    if session.participant.consent_at is None:
        raise StudyError(errors.PARTICIPANT_NO_CONSENT)
    if session.status != Session.Status.SCHEDULED:
        raise StudyError(errors.SESSION_NOT_STARTABLE.format(session=session.index, status=session.status))
    previous = session.participant.sessions.filter(index__lt=session.index).exclude(
        status=Session.Status.COMPLETED
    )
    if previous.exists():
        raise StudyError(errors.SESSION_OUT_OF_ORDER.format(session=session.index, previous=previous.first().index))
    session.status = Session.Status.RUNNING
    session.started_at = timezone.now()
    session.save(update_fields=["status", "started_at"])
    return session



@transaction.atomic
def session_complete(*, session: Session) -> Session:
    """The questionnaire is in: the session is completed, and so is the participant after the last."""
    session = Session.objects.select_for_update().select_related("participant").get(pk=session.pk)
    if session.status != Session.Status.QUESTIONNAIRE:
        raise StudyError(errors.SESSION_NOT_IN_QUESTIONNAIRE.format(session=session.index, status=session.status))
    session.status = Session.Status.COMPLETED
    session.ended_at = timezone.now()
    session.save(update_fields=["status", "ended_at"])
    participant = session.participant
    if not participant.sessions.exclude(status__in=[Session.Status.COMPLETED, Session.Status.ABORTED]).exists():
        participant.status = Participant.Status.COMPLETED
        participant.save(update_fields=["status"])
    return session
