"""Erasure on request: everything recorded about one participant goes; a tombstone says it happened.

A participant (or the ethics board on their behalf) may ask for their data to be erased. Their
sessions go with their events, questionnaire answers, codes and page views; demographics, panel id
and link are blanked. The participant row stays as a tombstone with status ``erased`` so the code
is never given to someone else and the schedule row goes to a replacement. Old job directories
that name the participant are deleted (they are copies; a new export or report is made without
them). The audit log keeps one ``participant_erase`` entry: who, when, which code — no content.
"""

from __future__ import annotations

from typing import Any

from django.db import transaction
from django.utils import timezone

from studyapp.audit.services import audit_record
from studyapp.data.jobs import jobs_delete_mentioning
from studyapp.errors import StudyError
from studyapp.journey.retention import scrub_identifying
from studyapp.live.lifecycle import RUNNING_STATUSES
from studyapp.models import Participant

ERASE_WHILE_RUNNING = ("Participant {code} is in session {index} right now ({status}). Abort that session on its "
                       "monitor page first (or let the participant withdraw), then erase.")
ALREADY_ERASED = "Participant {code} was already erased."


@transaction.atomic
def participant_erase(*, participant: Participant, actor: Any) -> Participant:
    """Erase a participant's recorded data; refused while one of their games runs."""
    participant = Participant.objects.select_for_update().select_related("study").get(pk=participant.pk)
    if participant.status == Participant.Status.ERASED:
        raise StudyError(ALREADY_ERASED.format(code=participant.code))
    running = participant.sessions.filter(status__in=RUNNING_STATUSES).order_by("index").first()
    if running is not None:
        raise StudyError(ERASE_WHILE_RUNNING.format(code=participant.code, index=running.index,
                                                    status=running.get_status_display().lower()))
    sessions = participant.sessions.count()
    participant.page_views.all().delete()
    participant.sessions.all().delete()  # events, responses, answers and codes go with them
    scrub_identifying(participant, at=timezone.now())
    participant.status = Participant.Status.ERASED
    participant.schedule_row = None  # the next enrollment of this condition takes the row
    participant.released_row = None
    participant.save(update_fields=["status", "schedule_row", "released_row"])
    jobs = jobs_delete_mentioning(study=participant.study, code=participant.code)
    audit_record(actor=actor, action="participant_erase", study=participant.study, target=participant.code,
                 details={"sessions": sessions, "job_directories_deleted": len(jobs)})
    return participant
