"""Writes the participant journey makes outside the questionnaires: consent, declining, demographics."""

from __future__ import annotations

from django.db import transaction
from django.utils import timezone
from django.utils.translation import gettext_lazy as _

from questionnaires.forms import MAX_AGE, MIN_AGE
from studyapp.audit.services import audit_record
from studyapp.errors import StudyError
from studyapp.models import Participant

CONSENT_ALREADY_DECLINED = _("You declined to take part, so this link can no longer be used.")
CONSENT_ALREADY_GIVEN = _("You have already given your consent.")
CONSENT_REQUIRED = _("Please give your consent first.")
AGE_OUT_OF_RANGE = _("Please enter your age in years, from {low} to {high}.")


def participant_actor(participant: Participant) -> str:
    """How the audit log and session events name a participant who acted (never their token)."""
    return f"participant:{participant.code}"


@transaction.atomic
def participant_consent(*, participant: Participant) -> Participant:
    """Record consent: only from here on does anything about the participant get recorded."""
    participant = Participant.objects.select_for_update().get(pk=participant.pk)
    if participant.declined_at is not None:
        raise StudyError(str(CONSENT_ALREADY_DECLINED))
    if participant.consent_at is not None:
        return participant  # a second click on "I agree" changes nothing
    participant.consent_at = timezone.now()
    participant.status = Participant.Status.ACTIVE
    participant.save(update_fields=["consent_at", "status"])
    audit_record(actor=participant_actor(participant), action="participant_consent", study=participant.study,
                 target=participant.code)
    return participant


@transaction.atomic
def participant_decline(*, participant: Participant) -> Participant:
    """Record that the participant declined; the link then only shows a polite goodbye."""
    participant = Participant.objects.select_for_update().get(pk=participant.pk)
    if participant.consent_at is not None:
        raise StudyError(str(CONSENT_ALREADY_GIVEN))
    if participant.declined_at is None:
        participant.declined_at = timezone.now()
        participant.status = Participant.Status.DECLINED
        participant.save(update_fields=["declined_at", "status"])
        audit_record(actor=participant_actor(participant), action="participant_decline", study=participant.study,
                     target=participant.code)
    return participant


@transaction.atomic
def participant_demographics(
    *, participant: Participant, age: int, gender: str, robot_experience: str
) -> Participant:
    """Store the demographics once; a resubmission (second tab, back button) changes nothing."""
    participant = Participant.objects.select_for_update().get(pk=participant.pk)
    if participant.consent_at is None:
        raise StudyError(str(CONSENT_REQUIRED))
    if participant.demographics_at is not None:
        return participant
    if not MIN_AGE <= age <= MAX_AGE:
        raise StudyError(AGE_OUT_OF_RANGE.format(low=MIN_AGE, high=MAX_AGE))
    participant.age = age
    participant.gender = gender[:40]
    participant.robot_experience = robot_experience[:40]
    participant.demographics_at = timezone.now()
    participant.save(update_fields=["age", "gender", "robot_experience", "demographics_at"])
    return participant
