"""A worker must outlive a restart of the broker: one guard around kombu's Redis transport.

With kombu 5.7 / celery 5.7, when the Redis broker goes away while a task with ``acks_late`` runs
(every live game does), the worker's consumer collects the broken connection, which detaches the
transport from its channels, and reconnects with new ones. Two things then still reach the old
channel and die with an ``AttributeError`` (``'NoneType' object has no attribute 'hostname'`` /
``'client'``) while building a connection pool from the detached transport: closing it (which puts
its unacknowledged messages back) and acknowledging, when the game ends, the message it delivered.
Either is an "Unrecoverable error" that stops the whole worker, its running games with it, and
with it ``make run`` (tests/faults/test_redis_restart.py showed both). Nothing can go through a
detached transport: an unacknowledged message stays in Redis's unacked set, where the next
connection's visibility sweep restores it as kombu always does (a redelivered ``run_session`` of a
finished game does nothing), and a Redis that restarted empty holds none. So on a detached channel
these three steps are skipped and said in the log; every other case runs kombu's own code.
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable
from typing import Any

log = logging.getLogger(__name__)

SKIPPED = "the broker connection is gone: %s skipped; the message(s) stay in Redis for the next connection"
GUARDED = ("restore_unacked", "ack", "reject")


def _detached(qos: Any) -> bool:
    """The channel's transport was taken away (its connection was collected after an error)."""
    transport = getattr(qos.channel, "connection", None)
    return getattr(transport, "client", None) is None


def _guard(name: str, original: Callable[..., Any]) -> Callable[..., Any]:
    @functools.wraps(original)
    def guarded(self: Any, *args: Any, **kwargs: Any) -> Any:
        client = kwargs.get("client", args[0] if name == "restore_unacked" and args else None)
        if client is None and _detached(self):
            log.warning(SKIPPED, f"{name} of {len(self._delivered)} unacknowledged message(s)")
            if name == "restore_unacked":
                self._delivered.clear()
            return None
        return original(self, *args, **kwargs)

    guarded._personalab_original = original  # type: ignore[attr-defined]
    return guarded


def apply() -> None:
    """Install the guard once (idempotent); a kombu without the Redis QoS is left alone."""
    try:
        from kombu.transport.redis import QoS
    except ImportError:  # the redis transport is not installed: nothing to guard
        return
    for name in GUARDED:
        method = getattr(QoS, name)
        if not hasattr(method, "_personalab_original"):
            setattr(QoS, name, _guard(name, method))
