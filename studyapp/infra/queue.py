"""The Celery tasks by name: services enqueue work without importing ``studyapp.tasks``.

``studyapp.tasks`` imports the services it calls, so services reach a task through the app's
registry (filled when ``StudyappConfig.ready`` imports the tasks module) rather than by importing
it back: the import graph stays one-way (tasks → services) with no exception.
"""

from __future__ import annotations

from celery import Task

from studyapp.celery import app

HEALTH_CHECK = "studyapp.health_check"
RUN_SESSION = "studyapp.run_session"
CHECK_INTERRUPTED = "studyapp.check_interrupted"
PRUNE_JOBS = "studyapp.prune_jobs"
BUILD_REPORT = "studyapp.build_report"
BUILD_EXPORT = "studyapp.build_export"
RUN_PILOT = "studyapp.run_pilot"
RUN_POWER = "studyapp.run_power"


def task(name: str) -> Task:
    """The registered task called ``name`` (eager mode and test doubles apply as for the task itself)."""
    return app.tasks[name]
