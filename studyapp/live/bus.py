"""The one place that sends to the Channels layer: live session messages, after commit.

Zulip's rule: events leave only once the row that records them is committed, so a browser never
sees something the database does not hold (and a replay after reconnecting shows the same).
Sending runs on one long-lived asyncio loop per process, because channels-redis pools its
connections per loop: ``async_to_sync`` from a worker thread would reconnect on every event and
cost tens of milliseconds each time.
"""

from __future__ import annotations

import asyncio
import logging
import threading
from collections.abc import Mapping
from concurrent.futures import Future
from typing import Any

from django.db import transaction

log = logging.getLogger(__name__)

SESSION_GROUP_PREFIX = "session."
HEALTH_GROUP_PREFIX = "health."
MONITOR_GROUP = "monitor.sessions"
#: Kinds the monitor's overview page needs (the per-session page joins the session group).
OVERVIEW_KINDS = frozenset({"start", "status", "turn", "end", "error"})
SEND_TIMEOUT_S = 5.0



def session_group(session_id: int) -> str:
    """The Channels group of one session (participant page and monitor both join it)."""
    return f"{SESSION_GROUP_PREFIX}{int(session_id)}"


class _LoopThread:
    """A daemon thread owning an event loop, so every send reuses the layer's connections."""

    def __init__(self) -> None:
        self._loop: asyncio.AbstractEventLoop | None = None
        self._lock = threading.Lock()

    def loop(self) -> asyncio.AbstractEventLoop:
        with self._lock:
            if self._loop is None or self._loop.is_closed():
                loop = asyncio.new_event_loop()
                thread = threading.Thread(target=loop.run_forever, name="events-bus", daemon=True)
                thread.start()
                self._loop = loop
            return self._loop

    def submit(self, coro: Any) -> Future[Any]:
        return asyncio.run_coroutine_threadsafe(coro, self.loop())


_RUNNER = _LoopThread()


async def _group_send(groups: tuple[str, ...], message: dict[str, Any]) -> None:
    from channels.layers import get_channel_layer

    layer = get_channel_layer()
    for group in groups:
        await layer.group_send(group, message)


def _send_now(groups: tuple[str, ...], message: dict[str, Any], wait: bool) -> None:
    future = _RUNNER.submit(_group_send(groups, message))
    if wait:
        try:
            future.result(timeout=SEND_TIMEOUT_S)
        except Exception:  # a slow or absent layer must never break a participant's session
            log.exception("could not send %s to %s", message.get("type"), groups)


def _send(groups: tuple[str, ...], message: dict[str, Any], *, wait: bool = True) -> None:
    """Send once the current transaction commits (immediately outside a transaction)."""
    transaction.on_commit(lambda: _send_now(groups, message, wait))


def publish_event(session_id: int, envelope: Mapping[str, Any]) -> None:
    """A stored event goes to the session's group (and, if it matters there, the overview)."""
    message = {"type": "session.event", "event": dict(envelope)}
    groups: tuple[str, ...] = (session_group(session_id),)
    if envelope.get("kind") in OVERVIEW_KINDS:
        groups += (MONITOR_GROUP,)
        message = {**message, "session_id": int(session_id)}
    _send(groups, message)


def publish_notice(session_id: int, notice: Mapping[str, Any]) -> None:
    """A transient message (not stored): e.g. a refused click, a viewer that is ready."""
    _send((session_group(session_id),), {"type": "session.notice", "notice": dict(notice)})


def publish_health(group: str, reply: Mapping[str, Any]) -> None:
    """A worker's answer to a dashboard health probe (the probe's own group; nothing is stored)."""
    _send((group,), {"type": "health.reply", **reply})
