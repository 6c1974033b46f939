"""The Celery tasks by name: services enqueue work without importing ``studyapp.tasks``.

``studyapp.tasks`` imports the services it calls, so services reach a task through the app's
registry (filled when ``StudyappConfig.ready`` imports the tasks module) rather than by importing
it back: the import graph stays one-way (tasks → services) with no exception. The names and the
queue each task runs on live in ``infra.routing``.
"""

from __future__ import annotations

from celery import Task

from studyapp.celery import app
from studyapp.infra.routing import (  # noqa: F401 - the names services use, re-exported here
    BUILD_EXPORT,
    BUILD_REPORT,
    CHECK_INTERRUPTED,
    DROP_INACTIVE,
    HEALTH_CHECK,
    PRUNE_JOBS,
    RUN_PILOT,
    RUN_POWER,
    RUN_SESSION,
    TRAIN_GENERATOR,
)


def task(name: str) -> Task:
    """The registered task called ``name`` (eager mode and test doubles apply as for the task itself)."""
    return app.tasks[name]
