"""Celery tasks. They only orchestrate: take ids, re-fetch, check state, call a service."""

from __future__ import annotations

import socket
from collections.abc import Callable

from celery import Task, shared_task
from celery.signals import worker_init, worker_ready
from django.utils import timezone

from studyapp.consumers import HEALTH_GROUP_PREFIX


@shared_task(name="studyapp.health_check")
def health_check(probe: str) -> str:
    """Answer a dashboard probe through the Channels layer, proving worker ↔ Redis ↔ ASGI work."""
    from studyapp import events_bus

    worker = socket.gethostname()
    events_bus.publish_health(HEALTH_GROUP_PREFIX + probe[:64], {"worker": worker, "at": timezone.now().isoformat()})
    return worker


SESSION_SOFT_LIMIT_S = 3 * 3600
SESSION_HARD_LIMIT_S = SESSION_SOFT_LIMIT_S + 120


@shared_task(name="studyapp.run_session", acks_late=True, reject_on_worker_lost=False,
             soft_time_limit=SESSION_SOFT_LIMIT_S, time_limit=SESSION_HARD_LIMIT_S)
def run_session(session_id: int) -> dict[str, object]:
    """Run one live session in this worker. Idempotent: the service claims the session first,
    so a redelivered message for a session that ended or is held by a live worker does nothing.
    ``reject_on_worker_lost=False``: a killed worker's session is interrupted, not replayed blind."""
    from studyapp.live_services import RUNNING_STATUSES
    from studyapp.models import Session
    from studyapp.session_runner import run_live_session

    status = Session.objects.filter(pk=session_id).values_list("status", flat=True).first()
    if status not in RUNNING_STATUSES:  # ended, aborted or interrupted meanwhile: nothing to do
        return {"session": int(session_id), "result": "skipped", "detail": f"status {status}", "events": 0}
    outcome = run_live_session(int(session_id))
    return {"session": outcome.session_id, "result": outcome.result, "detail": outcome.detail,
            "events": outcome.events}


@shared_task(name="studyapp.check_interrupted")
def check_interrupted() -> list[int]:
    """Periodic (beat): running sessions whose worker stopped beating become ``interrupted``."""
    from studyapp.live_services import sessions_check_interrupted
    from studyapp.session_runner import LiveConfig

    return sessions_check_interrupted(stale_after_s=LiveConfig.from_env().stale_after_s)


@shared_task(name="studyapp.prune_jobs")
def prune_jobs() -> list[str]:
    """Periodic (beat): report/export/pilot jobs untouched for PERSONALAB_JOBS_KEEP_DAYS go."""
    from studyapp.jobs import jobs_keep_days, jobs_prune

    return jobs_prune(older_than_s=jobs_keep_days() * 86400)


@worker_ready.connect
def _check_on_start(**_: object) -> None:
    """The next worker to start notices sessions a killed one left behind."""
    check_interrupted.delay()


def _job_progress(task: Task) -> Callable[[float, str], None]:
    """Forward job progress to Celery's result backend (not in eager mode: no backend there)."""

    def report(fraction: float, message: str) -> None:
        if not task.request.is_eager:
            task.update_state(state="PROGRESS", meta={"fraction": fraction, "message": message})

    return report


@shared_task(bind=True, name="studyapp.build_report", acks_late=True)
def build_report(self: Task, study_id: int, include_pilot: bool, user_id: int | None) -> dict[str, object]:
    """Write the study report into var/jobs/<task id>/ (the service does the work and the audit)."""
    from studyapp import jobs

    return jobs.report_job_run(job_id=self.request.id, study_id=int(study_id), include_pilot=bool(include_pilot),
                               user_id=user_id, progress=_job_progress(self))


@shared_task(bind=True, name="studyapp.build_export", acks_late=True)
def build_export(self: Task, study_id: int, include_pilot: bool, include_excluded: bool,
                 user_id: int | None) -> dict[str, object]:
    """Write the export and its zip into var/jobs/<task id>/."""
    from studyapp import jobs

    return jobs.export_job_run(job_id=self.request.id, study_id=int(study_id), include_pilot=bool(include_pilot),
                               include_excluded=bool(include_excluded), user_id=user_id,
                               progress=_job_progress(self))


# Not acks_late: a redelivered pilot would enroll a second set of simulated participants.
@shared_task(bind=True, name="studyapp.run_pilot")
def run_pilot(self: Task, study_id: int, participants: int, seed: int, user_id: int | None) -> dict[str, object]:
    """The dashboard's "Run pilot": simulated participants, then the report, into var/jobs/<task id>/."""
    from studyapp import jobs

    return jobs.pilot_job_run(job_id=self.request.id, study_id=int(study_id), participants=int(participants),
                              seed=int(seed), user_id=user_id, progress=_job_progress(self))


@worker_init.connect
def _warm_report_imports(**_: object) -> None:
    """Load the analysis stack (pandas, scipy, pingouin, matplotlib) once in the worker's parent, before
    the pool forks, so a report job spends its seconds computing rather than importing."""
    import studyapp.analysis  # noqa: F401
    import studyapp.report_input  # noqa: F401
