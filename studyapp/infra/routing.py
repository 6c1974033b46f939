"""Task names and the Celery queue each one runs on, so a game can never wait behind a report.

Three queues, each served by its own worker processes: ``live`` (one process per running game,
held for the game's whole duration), ``jobs`` (exports, reports, pilots: minutes of CPU) and
``maintenance`` (the periodic checks and the dashboard's health probe: short, and never queued
behind the other two). Pure data, no imports: settings, the Celery app, the task registry
(``infra.queue``) and the stack supervisor all read it.
"""

from __future__ import annotations

HEALTH_CHECK = "studyapp.health_check"
RUN_SESSION = "studyapp.run_session"
CHECK_INTERRUPTED = "studyapp.check_interrupted"
PRUNE_JOBS = "studyapp.prune_jobs"
DROP_INACTIVE = "studyapp.drop_inactive"
BUILD_REPORT = "studyapp.build_report"
BUILD_EXPORT = "studyapp.build_export"
RUN_PILOT = "studyapp.run_pilot"
RUN_POWER = "studyapp.run_power"
TRAIN_GENERATOR = "studyapp.train_generator"

LIVE = "live"
JOBS = "jobs"
MAINTENANCE = "maintenance"
QUEUES: tuple[str, ...] = (LIVE, JOBS, MAINTENANCE)

#: Every task by name → its queue (a test checks that every registered task is here).
TASK_QUEUES: dict[str, str] = {
    RUN_SESSION: LIVE,
    BUILD_EXPORT: JOBS,
    BUILD_REPORT: JOBS,
    RUN_PILOT: JOBS,
    RUN_POWER: JOBS,
    TRAIN_GENERATOR: JOBS,
    CHECK_INTERRUPTED: MAINTENANCE,
    PRUNE_JOBS: MAINTENANCE,
    DROP_INACTIVE: MAINTENANCE,
    HEALTH_CHECK: MAINTENANCE,
}

#: The Celery ``task_routes`` setting built from :data:`TASK_QUEUES`.
TASK_ROUTES: dict[str, dict[str, str]] = {name: {"queue": q} for name, q in TASK_QUEUES.items()}

UNKNOWN_QUEUE = "Unknown queue {name!r}: choose among {choices} (comma-separated)."


def parse_queues(text: str) -> tuple[str, ...]:
    """``"live,jobs"`` → ``("live", "jobs")``; empty means every queue; a typo is refused in words."""
    names = tuple(dict.fromkeys(part.strip() for part in text.split(",") if part.strip()))
    for name in names:
        if name not in QUEUES:
            raise ValueError(UNKNOWN_QUEUE.format(name=name, choices=", ".join(QUEUES)))
    return names or QUEUES
