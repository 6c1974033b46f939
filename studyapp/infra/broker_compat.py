"""A worker must outlive a restart of the broker: one guard around kombu's Redis transport.

With kombu 5.7 / celery 5.7, when the Redis broker goes away while a task with ``acks_late`` runs
(every live game does), the worker's consumer collects the broken connection (which detaches the
transport) and then closes it again; the second close asks the channel to put its unacknowledged
messages back, builds a new connection pool from the detached transport, and dies with
``AttributeError: 'NoneType' object has no attribute 'hostname'`` — an "Unrecoverable error" that
stops the whole worker, its running games with it, and with it ``make run``
(tests/faults/test_redis_restart.py showed it). There is nothing to put back through a detached
transport: the messages stay in Redis's unacked set, from which the next connection's visibility
sweep restores them as kombu always does (and a Redis that restarted empty holds none). So when
the transport is detached, the restore is skipped and said in the log; every other case runs
kombu's own code unchanged.
"""

from __future__ import annotations

import logging
from typing import Any

log = logging.getLogger(__name__)

SKIPPED = ("the broker connection is gone: %d unacknowledged message(s) stay in Redis for the next "
           "connection to restore")


def apply() -> None:
    """Install the guard once (idempotent); a kombu without the Redis QoS is left alone."""
    try:
        from kombu.transport.redis import QoS
    except ImportError:  # the redis transport is not installed: nothing to guard
        return
    if getattr(QoS.restore_unacked, "_personalab_guard", False):
        return
    original = QoS.restore_unacked

    def restore_unacked(self: Any, client: Any = None) -> Any:
        transport = getattr(self.channel, "connection", None)
        if client is None and getattr(transport, "client", None) is None:
            log.warning(SKIPPED, len(self._delivered))
            self._delivered.clear()
            return None
        return original(self, client)

    restore_unacked._personalab_guard = True  # type: ignore[attr-defined]
    restore_unacked._personalab_original = original  # type: ignore[attr-defined]
    QoS.restore_unacked = restore_unacked
