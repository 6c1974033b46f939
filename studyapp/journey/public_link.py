"""The study's public link: arrivals from a panel or a poster become participants at consent.

``/join/<code>/`` carries no slot: the welcome and the consent are shown first, and only a person
who consents is enrolled — through the same race-free ``participant_enroll`` (least-filled
condition, next row) — and given their own secret link. A panel id (Prolific ``PROLIFIC_PID``,
SONA ``id``, or the parameter a custom panel names) is stored once per study: the same id always
returns to its participant, never to a second slot.
"""

from __future__ import annotations

import secrets
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from django.db import IntegrityError, transaction
from django.utils.translation import gettext, gettext_noop

from studyapp.audit.services import audit_record
from studyapp.design.services import participant_enroll
from studyapp.errors import StudyError
from studyapp.journey.consent import participant_consent
from studyapp.models import Panel, Participant, Study

LINK_NOT_ACTIVE = gettext_noop("This study link is not active.")
PANEL_ID_MISSING = gettext_noop("This link must be opened from {panel}, which adds your participant id to it. "
                    "Please go back to {panel} and open the study from there.")
PANEL_ID_TOO_LONG = gettext_noop("The participant id in this link is too long to be genuine.")
PANEL_ID_MAX = 128
PROLIFIC_EXTRA = ("STUDY_ID", "SESSION_ID")


class StudyClosedError(StudyError):
    """Nobody more can join: the study is closed, or every schedule row is taken."""


@dataclass(frozen=True)
class Arrival:
    """Who arrived on the public link, as far as the URL says."""

    panel_id: str = ""
    extra: dict[str, str] = field(default_factory=dict)


def new_join_code() -> str:
    """An unguessable public code (192 bits): the link can be posted, but not guessed."""
    return secrets.token_urlsafe(24)


def study_by_join_code(*, code: str) -> Study | None:
    """The study whose public link is active under ``code`` (None: unknown, disabled or rotated)."""
    if not code or len(code) > 43:
        return None
    return Study.objects.filter(join_code=code, join_enabled=True).first()


def panel_param(study: Study) -> str:
    """The URL parameter carrying the person's panel id ('' for studies without a panel)."""
    return {Panel.PROLIFIC: "PROLIFIC_PID", Panel.SONA: "id", Panel.CUSTOM: study.panel_param}.get(study.panel, "")


def arrival_from_query(*, study: Study, query: Mapping[str, str]) -> Arrival:
    """Read the panel id (required when the study has a panel) and the panel's extra fields."""
    param = panel_param(study)
    if not param:
        return Arrival()
    panel_id = str(query.get(param, "")).strip()
    if not panel_id:
        raise StudyError(gettext(PANEL_ID_MISSING).format(panel=study.get_panel_display()))
    if len(panel_id) > PANEL_ID_MAX:
        raise StudyError(gettext(PANEL_ID_TOO_LONG))
    extra = {k: str(query[k])[:PANEL_ID_MAX] for k in PROLIFIC_EXTRA if study.panel == Panel.PROLIFIC and k in query}
    return Arrival(panel_id=panel_id, extra=extra)


def participant_of_arrival(*, study: Study, arrival: Arrival) -> Participant | None:
    """The participant this panel id already belongs to, if any."""
    if not arrival.panel_id:
        return None
    return study.participants.filter(panel_id=arrival.panel_id).first()


@transaction.atomic
def participant_join(*, study: Study, arrival: Arrival) -> Participant:
    """Consent on the public link: enroll (least-filled condition, next row) and record consent.

    The study row is locked before the panel id is looked up, so two simultaneous arrivals with
    the same id serialise: the second finds the first's participant instead of taking a slot.
    """
    study = Study.objects.select_for_update().get(pk=study.pk)
    existing = participant_of_arrival(study=study, arrival=arrival)
    if existing is not None:
        return existing
    try:
        with transaction.atomic():
            try:
                participant = participant_enroll(study=study, actor="public link")
            except StudyError as exc:  # with generated codes: closed or full, nothing else
                raise StudyClosedError(exc.message) from exc
            participant.panel_id, participant.panel_extra = arrival.panel_id, arrival.extra
            participant.save(update_fields=["panel_id", "panel_extra"])
    except IntegrityError:  # the unique (study, panel_id) constraint: someone was faster
        existing = participant_of_arrival(study=study, arrival=arrival)
        if existing is None:
            raise
        return existing
    return participant_consent(participant=participant)


@transaction.atomic
def study_join_link_set(*, study: Study, enabled: bool, rotate: bool = False, actor: Any) -> Study:
    """Turn the public link on or off, or give it a new code (the old link stops working at once)."""
    study = Study.objects.select_for_update().get(pk=study.pk)
    if rotate or (enabled and not study.join_code):
        study.join_code = new_join_code()
    study.join_enabled = enabled
    study.save(update_fields=["join_code", "join_enabled"])
    audit_record(actor=actor, study=study, action="join_link", target=study.slug,
                 details={"enabled": enabled, "rotated": rotate})
    return study
