"""The Celery application: the workers that run robot sessions, pilots and reports."""

from __future__ import annotations

import os

from celery import Celery

from studyapp.infra import broker_compat
from studyapp.infra.routing import CHECK_INTERRUPTED, DROP_INACTIVE, MAINTENANCE, PRUNE_JOBS

os.environ.setdefault("DJANGO_SETTINGS_MODULE", "studyapp.settings")
broker_compat.apply()  # a broker restart must not stop the worker (see the module)

app = Celery("personalab")
app.config_from_object("django.conf:settings", namespace="CELERY")
app.autodiscover_tasks(["studyapp"])

CHECK_INTERRUPTED_EVERY_S = 10.0
PRUNE_JOBS_EVERY_S = 6 * 3600.0
DROP_INACTIVE_EVERY_S = 600.0
PRUNE_JOBS_EXPIRES_S = 3600.0
#: Periodic work, run by the one worker started with -B (``make run`` starts it so): sessions whose
#: worker stopped beating become ``interrupted``; old finished jobs' files are pruned; inactive
#: participants drop out and give their schedule row back. Each message expires before the next one
#: is due, so a stopped maintenance worker never finds a pile on return.
app.conf.beat_schedule = {
    "check-interrupted-sessions": {"task": CHECK_INTERRUPTED, "schedule": CHECK_INTERRUPTED_EVERY_S,
                                   "options": {"queue": MAINTENANCE, "expires": CHECK_INTERRUPTED_EVERY_S}},
    "prune-old-jobs": {"task": PRUNE_JOBS, "schedule": PRUNE_JOBS_EVERY_S,
                       "options": {"queue": MAINTENANCE, "expires": PRUNE_JOBS_EXPIRES_S}},
    "drop-inactive-participants": {"task": DROP_INACTIVE, "schedule": DROP_INACTIVE_EVERY_S,
                                   "options": {"queue": MAINTENANCE, "expires": DROP_INACTIVE_EVERY_S}},
}
