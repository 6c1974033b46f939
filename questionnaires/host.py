"""The study rules questionnaires rely on, provided by the app that owns studies and sessions.

Responses hang off the host's sessions (ForeignKeys by name), but *when* a session takes answers,
how a write is audited and what happens once its last instrument is in are the host's rules. The
host registers them once at start-up (its ``AppConfig.ready``), so this package never imports it
and the arrow keeps pointing one way.
"""

from __future__ import annotations

from typing import Any, Protocol

from django.core.exceptions import ImproperlyConfigured
from django.db.models import Model

NO_HOST = "No study host is registered for questionnaires: call questionnaires.host.register() in AppConfig.ready()."


class StudyHost(Protocol):
    """What a questionnaire write asks of the study; every call happens inside the write's transaction."""

    def questionnaire_open(self, session: Model) -> bool:
        """Whether the session is waiting for its questionnaires (asked with its row locked when writing)."""
        ...

    def audit(
        self, *, actor: Any, action: str, study: Model, target: str, details: dict[str, Any], data: object = None
    ) -> None:
        """Record one questionnaire write in the study's audit log."""
        ...

    def all_submitted(self, session: Model) -> None:
        """Every instrument of the session is submitted: the study moves the session on."""
        ...


_host: StudyHost | None = None


def register(study_host: StudyHost) -> None:
    """Install the host; a second call replaces it (the latest registration wins)."""
    global _host
    _host = study_host


def host() -> StudyHost:
    """The registered host; a clear error instead of a silent default when none was registered."""
    if _host is None:
        raise ImproperlyConfigured(NO_HOST)
    return _host
