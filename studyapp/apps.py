"""Django app config for the study app."""

from typing import Any

from django.apps import AppConfig
from django.db.models.signals import post_migrate


def ensure_roles(**kwargs: Any) -> None:
    """The experimenter roles exist after every migrate and every test-database flush."""
    from django.contrib.auth.models import Group

    from studyapp.roles import ROLES

    for name in ROLES:
        Group.objects.get_or_create(name=name)


class StudyappConfig(AppConfig):
    """Studies, participants, sessions, events and the experimenter dashboard."""

    name = "studyapp"
    default_auto_field = "django.db.models.BigAutoField"

    def ready(self) -> None:
        """Roles are data the app relies on (a flush must not lose them); questionnaires need our session rules;
        the tasks are registered by name, so services find them through ``infra.queue`` in every process; logins
        are audited."""
        from questionnaires import host
        from studyapp import tasks  # noqa: F401 - registers the Celery tasks
        from studyapp.audit import logins
        from studyapp.journey.questionnaire_host import StudyQuestionnaireHost

        post_migrate.connect(ensure_roles, sender=self, dispatch_uid="studyapp.ensure_roles")
        host.register(StudyQuestionnaireHost())
        logins.connect()
