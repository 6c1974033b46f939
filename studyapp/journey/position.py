"""Where a participant is in the journey, derived only from stored rows (so reopening the link resumes).

consent → demographics → for each session in schedule order: the session step, then each of the
study's questionnaires → thank-you. Nothing is stored about "where they are" besides the data itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from questionnaires import selectors as q_selectors
from studyapp.models import Participant, Session


class Step(StrEnum):
    """The page a participant's link leads to."""

    WELCOME = "welcome"          # before consent (welcome and the consent page)
    DECLINED = "declined"
    WITHDRAWN = "withdrawn"
    DEMOGRAPHICS = "demographics"
    SESSION = "session"
    QUESTIONNAIRE = "questionnaire"
    THANKS = "thanks"


@dataclass(frozen=True)
class Position:
    """The step, and for session/questionnaire steps which session and instrument."""

    step: Step
    session: Session | None = None
    instrument: str | None = None
    session_count: int = 0


WAITING_STATUSES = (
    Session.Status.SCHEDULED, Session.Status.RUNNING, Session.Status.PAUSED, Session.Status.INTERRUPTED,
)


def participant_position(*, participant: Participant) -> Position:
    """The one step this participant must see now."""
    if participant.status == Participant.Status.DECLINED or participant.declined_at is not None:
        return Position(Step.DECLINED)
    if participant.status in (Participant.Status.WITHDRAWN, Participant.Status.DROPPED_OUT):
        return Position(Step.WITHDRAWN)
    if participant.consent_at is None:
        return Position(Step.WELCOME)
    if participant.demographics_at is None:
        return Position(Step.DEMOGRAPHICS)
    sessions = list(participant.sessions.order_by("index"))
    n = len(sessions)
    for session in sessions:
        if session.status in (Session.Status.COMPLETED, Session.Status.ABORTED):
            continue
        if session.status == Session.Status.QUESTIONNAIRE:
            done = q_selectors.submitted_instruments(session=session)
            for name in q_selectors.study_instruments(study=participant.study):
                if name not in done:
                    return Position(Step.QUESTIONNAIRE, session=session, instrument=name, session_count=n)
        return Position(Step.SESSION, session=session, session_count=n)
    return Position(Step.THANKS, session_count=n)
