"""Queue the Personality Generator's training on the jobs queue (``make run``, the dashboard's retry).

The training itself and its status file are ``infra.model_training``; this module only publishes,
so the web process never trains and a broker that is down becomes a status the banner can show.
"""

from __future__ import annotations

from kombu import exceptions as kombu_exceptions

from studyapp.infra import queue
from studyapp.infra.model_training import TrainingStatus, training_queued, write_status

ERR_NOT_QUEUED = "the training could not be queued (is the worker stack running?): {error}"


def training_enqueue() -> TrainingStatus | None:
    """Ask a jobs worker to train the generator; None when a model exists, the running one if any."""
    from cognition.generator.store import model_available

    if model_available():
        return None
    status, new = training_queued()
    if not new:
        return status  # one is already queued or running
    try:
        queue.task(queue.TRAIN_GENERATOR).apply_async()
    except (OSError, ConnectionError, kombu_exceptions.OperationalError) as exc:
        status.state, status.message = "failed", "not queued"
        status.error = ERR_NOT_QUEUED.format(error=exc)
        write_status(status)
    return status
