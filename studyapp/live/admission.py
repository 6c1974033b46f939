"""The waiting room: when every live slot is taken, Start puts the participant in a first come,
first served line that shows their place and expected wait, and the game starts by itself when
a slot frees.

Capacity is a setting (``PERSONALAB_LIVE_CAPACITY``; default: the live slots ``make run`` starts,
from the cores and the measured ``sessions_per_worker``, see ``infra.capacity``). Places are
given and slots filled under one Redis lock, so two web processes never admit past capacity.
``admission_advance`` fills freed slots; the worker calls it when a game ends and the maintenance
check every 10 s. Someone gone from the page for ``GONE_GRACE_S`` loses their place (a reload
does not).
"""

from __future__ import annotations

import logging
import os
import time
from dataclasses import dataclass
from typing import Any

from redis.exceptions import RedisError

from studyapp.errors import StudyError
from studyapp.infra.capacity import BAD_NUMBER, worker_plan
from studyapp.live import selectors as live_selectors
from studyapp.live import state as live_state
from studyapp.live.lifecycle import session_launch
from studyapp.models import Session

GONE_GRACE_S = 30.0

log = logging.getLogger(__name__)


def live_capacity(env: dict[str, str] | None = None) -> int:
    """How many games may run at once in this deployment."""
    env = dict(os.environ) if env is None else env
    raw = env.get("PERSONALAB_LIVE_CAPACITY", "")
    if not raw:
        return worker_plan(env).live
    if not raw.isdigit() or int(raw) < 1:
        raise ValueError(BAD_NUMBER.format(name="PERSONALAB_LIVE_CAPACITY", value=raw))
    return int(raw)


@dataclass(frozen=True)
class Admission:
    """What Start gave: the game, or a place in the line and about how long it will take."""

    admitted: bool
    place: int = 0
    expected_wait_s: float = 0.0

    def to_message(self) -> dict[str, Any]:
        """The participant page's ``waiting`` message (nothing about other participants)."""
        return {"type": "waiting", "place": self.place, "expected_wait_s": self.expected_wait_s}


def session_request_start(*, session: Session) -> Admission:
    """The participant pressed Start (or their waiting page asks again): start now if a slot is
    free for them in line order, else keep (or give) their place."""
    capacity = live_capacity()
    with live_state.admission_lock():
        line = [sid for sid, _ in live_state.admission_line()]
        free = capacity - live_selectors.busy_slots()
        if session.pk not in line:
            if free > len(line):  # a slot nobody waiting ahead of them can take
                session_launch(session=session)
                return Admission(admitted=True)
            live_state.admission_join(session.pk)
            line.append(session.pk)
        place = line.index(session.pk) + 1
        if place <= free:
            session_launch(session=session)  # a StudyError (broker down) keeps the place
            live_state.admission_leave(session.pk)
            return Admission(admitted=True)
    return Admission(admitted=False, place=place,
                     expected_wait_s=live_selectors.expected_wait_s(place=place, capacity=capacity))


def admission_advance(*, now: float | None = None) -> list[int]:
    """Fill freed slots from the head of the line; drop who left or started elsewhere."""
    now = time.time() if now is None else now
    launched: list[int] = []
    with live_state.admission_lock():
        free = live_capacity() - live_selectors.busy_slots()
        for session_id, _since in live_state.admission_line():
            if free <= 0:
                break
            session = Session.objects.filter(pk=session_id).first()
            count, left_at = live_state.presence(session_id)
            gone = count == 0 and (left_at is None or now - left_at > GONE_GRACE_S)
            if session is None or session.status != Session.Status.SCHEDULED or gone:
                live_state.admission_leave(session_id)
                continue
            if count == 0:
                continue  # a reload in progress: keep the place, try the next one
            try:
                session_launch(session=session)
            except StudyError as exc:  # the broker is down: everyone keeps their place
                log.warning("waiting room: session %s not started: %s", session_id, exc.message)
                break
            live_state.admission_leave(session_id)
            launched.append(session_id)
            free -= 1
    return launched


def waiting_room() -> list[live_selectors.WaitingRow] | None:
    """The line as the monitor shows it; None when Redis cannot be read (the monitor says so)."""
    try:
        line = live_state.admission_line()
    except (OSError, RedisError) as exc:
        log.warning("waiting room unreadable: %s", exc)
        return None
    return live_selectors.waiting_room(line=line, capacity=live_capacity(), now=time.time())
