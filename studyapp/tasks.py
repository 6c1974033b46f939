"""Celery tasks. They only orchestrate: take ids, re-fetch, check state, call a service.

Services reach these by name (``infra.queue``), never by importing this module, which imports them.
"""

from __future__ import annotations

import socket
from collections.abc import Callable

from celery import Task, shared_task
from celery.signals import worker_init, worker_ready
from django.utils import timezone

from studyapp.celery import CHECK_INTERRUPTED_EVERY_S, PRUNE_JOBS_EXPIRES_S
from studyapp.data import jobs
from studyapp.design.dropouts import participants_drop_inactive
from studyapp.infra import model_training, queue
from studyapp.live import bus as events_bus
from studyapp.live.abandonment import sessions_check_abandoned
from studyapp.live.admission import admission_advance
from studyapp.live.lifecycle import RUNNING_STATUSES, sessions_check_interrupted
from studyapp.live.runner.config import LiveConfig
from studyapp.live.runner.run import run_live_session
from studyapp.models import Session


@shared_task(name=queue.HEALTH_CHECK)
def health_check(probe: str) -> str:
    """Answer a dashboard probe through the Channels layer, proving worker ↔ Redis ↔ ASGI work."""
    worker = socket.gethostname()
    events_bus.publish_health(events_bus.HEALTH_GROUP_PREFIX + probe[:64],
                              {"worker": worker, "at": timezone.now().isoformat()})
    return worker


SESSION_SOFT_LIMIT_S = 3 * 3600
SESSION_HARD_LIMIT_S = SESSION_SOFT_LIMIT_S + 120


@shared_task(name=queue.RUN_SESSION, acks_late=True, reject_on_worker_lost=False, ignore_result=True,
             soft_time_limit=SESSION_SOFT_LIMIT_S, time_limit=SESSION_HARD_LIMIT_S)
def run_session(session_id: int) -> dict[str, object]:
    """Run one live session in this worker. Idempotent: the service claims the session first,
    so a redelivered message for a session that ended or is held by a live worker does nothing.
    ``reject_on_worker_lost=False``: a killed worker's session is interrupted, not replayed blind.
    ``ignore_result``: the outcome is in the session's row and events; publishing then needs only
    the broker, so a broker outage at Start is one clear error (not a result-store failure)."""
    status = Session.objects.filter(pk=session_id).values_list("status", flat=True).first()
    if status not in RUNNING_STATUSES:  # ended, aborted or interrupted meanwhile: nothing to do
        return {"session": int(session_id), "result": "skipped", "detail": f"status {status}", "events": 0}
    outcome = run_live_session(int(session_id))
    admission_advance()  # this slot is free again: the first one waiting starts
    return {"session": outcome.session_id, "result": outcome.result, "detail": outcome.detail,
            "events": outcome.events}


@shared_task(name=queue.CHECK_INTERRUPTED, expires=CHECK_INTERRUPTED_EVERY_S)
def check_interrupted() -> list[int]:
    """Periodic (beat): running sessions whose worker stopped beating, that no worker claimed, or
    whose participant left become ``interrupted`` (bounds: PERSONALAB_STALE_S / _UNCLAIMED_S /
    Study.abandon_after_s, plus the check's period)."""
    config = LiveConfig.from_env()
    marked = sessions_check_interrupted(stale_after_s=config.stale_after_s,
                                        unclaimed_after_s=config.unclaimed_after_s) + sessions_check_abandoned()
    admission_advance()  # slots freed here (or by a game that ended) go to the waiting room
    return marked


@shared_task(name=queue.PRUNE_JOBS, expires=PRUNE_JOBS_EXPIRES_S)
def prune_jobs() -> list[str]:
    """Periodic (beat): report/export/pilot jobs untouched for PERSONALAB_JOBS_KEEP_DAYS go."""
    return jobs.jobs_prune(older_than_s=jobs.jobs_keep_days() * 86400)


@shared_task(name=queue.TRAIN_GENERATOR, ignore_result=True)
def train_generator() -> dict[str, object]:
    """The Personality Generator's first training (``make run`` or the dashboard's retry queue it);
    a second one while it runs, or once the model exists, does nothing."""
    status = model_training.train_once()
    return {"state": status.state, "error": status.error}


@shared_task(name=queue.DROP_INACTIVE)
def drop_inactive() -> list[int]:
    """Periodic (beat): consented participants inactive past their study's time drop out; rows go back."""
    return participants_drop_inactive()


@worker_ready.connect
def _check_on_start(**_: object) -> None:
    """The next worker to start notices sessions a killed one left behind."""
    check_interrupted.apply_async(expires=CHECK_INTERRUPTED_EVERY_S)


def _job_progress(task: Task) -> Callable[[float, str], None]:
    """Forward job progress to Celery's result backend (not in eager mode: no backend there)."""

    def report(fraction: float, message: str) -> None:
        if not task.request.is_eager:
            task.update_state(state="PROGRESS", meta={"fraction": fraction, "message": message})

    return report


@shared_task(bind=True, name=queue.BUILD_REPORT, acks_late=True)
def build_report(self: Task, study_id: int, include_pilot: bool, user_id: int | None,
                 include_dropouts: bool = False) -> dict[str, object]:
    """Write the study report into var/jobs/<task id>/ (the service does the work and the audit)."""
    return jobs.report_job_run(job_id=self.request.id, study_id=int(study_id), include_pilot=bool(include_pilot),
                               user_id=user_id, progress=_job_progress(self), include_dropouts=bool(include_dropouts))


@shared_task(bind=True, name=queue.BUILD_EXPORT, acks_late=True)
def build_export(self: Task, study_id: int, include_pilot: bool, include_excluded: bool,
                 user_id: int | None) -> dict[str, object]:
    """Write the export and its zip into var/jobs/<task id>/."""
    return jobs.export_job_run(job_id=self.request.id, study_id=int(study_id), include_pilot=bool(include_pilot),
                               include_excluded=bool(include_excluded), user_id=user_id,
                               progress=_job_progress(self))


# Not acks_late: a redelivered pilot would enroll a second set of simulated participants.
@shared_task(bind=True, name=queue.RUN_PILOT)
def run_pilot(self: Task, study_id: int, participants: int, seed: int, user_id: int | None) -> dict[str, object]:
    """The dashboard's "Run pilot": simulated participants, then the report, into var/jobs/<task id>/."""
    return jobs.pilot_job_run(job_id=self.request.id, study_id=int(study_id), participants=int(participants),
                              seed=int(seed), user_id=user_id, progress=_job_progress(self))


@shared_task(bind=True, name=queue.RUN_POWER, acks_late=True)
def run_power(self: Task, study_id: int, effects: str, participants: list[int], simulations: int, alpha: float,
              target: float, seed: int, user_id: int | None) -> dict[str, object]:
    """The dashboard's "Power analysis": simulated studies through the report's tests, into var/jobs/<task id>/."""
    return jobs.power_job_run(job_id=self.request.id, study_id=int(study_id), effects=str(effects),
                              participants=[int(n) for n in participants], simulations=int(simulations),
                              alpha=float(alpha), target=float(target), seed=int(seed), user_id=user_id,
                              progress=_job_progress(self))


@worker_init.connect
def _warm_report_imports(**_: object) -> None:
    """Load the analysis stack (pandas, scipy, pingouin, matplotlib) once in the worker's parent, before
    the pool forks, so a report job spends its seconds computing rather than importing."""
    import studyapp.data.analysis  # noqa: F401
    import studyapp.data.report_input  # noqa: F401
