"""The study's rules for its questionnaires: when a session takes answers, the audit log, and the
session completing once its last instrument is in. Registered with ``questionnaires.host`` in
``apps.py``, so questionnaires follows the session lifecycle without importing the study app.
"""

from __future__ import annotations

from typing import Any

from studyapp.audit import services as audit
from studyapp.journey.sessions import session_complete
from studyapp.models import Session, Study


class StudyQuestionnaireHost:
    """``questionnaires.host.StudyHost`` for this project's studies and sessions."""

    def questionnaire_open(self, session: Session) -> bool:
        """Answers are taken only while the session waits for its questionnaires (its game is over)."""
        return session.status == Session.Status.QUESTIONNAIRE

    def audit(
        self, *, actor: Any, action: str, study: Study, target: str, details: dict[str, Any], data: object = None
    ) -> None:
        """Questionnaire writes go to the study's one audit log, like every other write."""
        audit.audit_record(actor=actor, action=action, study=study, target=target, details=details, data=data)

    def all_submitted(self, session: Session) -> None:
        """The last instrument is in: the session (and after the last one, the participant) is completed."""
        session_complete(session=session)
