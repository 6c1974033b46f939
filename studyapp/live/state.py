"""The live, non-durable state a running session shares between processes, kept in Redis.

The worker that runs the robot and the web server that holds the participant's websocket are
different processes (possibly machines). What passes between them while a session runs goes
through Redis under one key family per session, named here only:

- ``moves``: the participant's clicks (a list; the worker BLPOPs it while waiting for a turn),
  and ``claim``, which lets exactly one click answer each turn;
- ``frames``: webcam frames in transit (a short capped list; pixels are never written to disk);
- ``control``: experimenter commands (pause, resume, abort, wizard overrides) for the worker;
- ``state``: what the page needs to refuse an impossible click at once (whose turn, the board);
- ``viewer``: ``host:port`` of the session's viser server (in the worker), so the proxy can find it;
- ``presence`` / ``left``: the participant's open game sockets (channel names) and, once the last
  one closed, when (wall-clock seconds): the maintenance check tells a participant who left.

One key family is not per session: ``personalab:admission:*``, the waiting room's first-come
first-served line of session ids (``queue``), when each joined it (``since``) and the lock that
lets one process at a time admit.

Durable facts (status, events) live in the database; this is only the wire.
"""

from __future__ import annotations

import json
import time
from typing import Any

from studyapp.infra.config import redis_client, redis_endpoint

PREFIX = "personalab:session:"
FRAMES_KEPT = 3
FRAME_TTL_S = 10
STATE_TTL_S = 6 * 3600


def key(session_id: int, part: str) -> str:
    """The Redis key of one part of a session's live state."""
    return f"{PREFIX}{session_id}:{part}"


_CLIENTS: dict[str, Any] = {}


def client() -> Any:
    """One pooled Redis client per endpoint and process (redis-py clients are thread-safe)."""
    url = redis_endpoint().url
    if url not in _CLIENTS:
        _CLIENTS[url] = redis_client()
    return _CLIENTS[url]


# --- moves -------------------------------------------------------------------------------------
def push_move(session_id: int, cell: int, *, r: Any = None) -> None:
    """Queue a participant's click for the worker."""
    (r or client()).rpush(key(session_id, "moves"), json.dumps({"cell": cell}))


def pop_move(session_id: int, timeout_s: float, *, r: Any = None) -> int | None:
    """Wait up to ``timeout_s`` for the next click; None when nothing came."""
    item = (r or client()).blpop([key(session_id, "moves")], timeout=max(0.01, timeout_s))
    if item is None:
        return None
    try:
        cell = json.loads(item[1])["cell"]
    except (ValueError, KeyError, TypeError):
        return -1
    return cell if isinstance(cell, int) else -1


def clear_moves(session_id: int, *, r: Any = None) -> None:
    """Forget clicks made before the robot asked (they were not answers to this turn)."""
    (r or client()).delete(key(session_id, "moves"))


def claim_turn(session_id: int, *, r: Any = None) -> bool:
    """Atomically take the current human turn for one click (SET NX): a double click, or two tabs
    in two web processes, cannot queue two moves for one turn."""
    return bool((r or client()).set(key(session_id, "claim"), "1", nx=True, ex=STATE_TTL_S))


def release_turn(session_id: int, *, r: Any = None) -> None:
    """A new turn starts, or the robot refused the click: the next click may claim the turn."""
    (r or client()).delete(key(session_id, "claim"))


# --- frames ------------------------------------------------------------------------------------
def push_frame(session_id: int, data: bytes, *, r: Any = None) -> None:
    """Hand one encoded webcam frame to the worker; only the newest few are kept, briefly."""
    r = r or client()
    k = key(session_id, "frames")
    pipe = r.pipeline()
    pipe.lpush(k, data)
    pipe.ltrim(k, 0, FRAMES_KEPT - 1)
    pipe.expire(k, FRAME_TTL_S)
    pipe.execute()


def pop_frame(session_id: int, timeout_s: float, *, r: Any = None) -> bytes | None:
    """The newest waiting frame (older ones are stale and dropped), or None."""
    r = r or client()
    item = r.blpop([key(session_id, "frames")], timeout=max(0.01, timeout_s))
    if item is None:
        return None
    r.delete(key(session_id, "frames"))
    return bytes(item[1])


# --- control -----------------------------------------------------------------------------------
def push_control(session_id: int, command: dict[str, Any], *, r: Any = None) -> None:
    """Queue an experimenter command for the worker running the session."""
    (r or client()).rpush(key(session_id, "control"), json.dumps(command))


def pop_controls(session_id: int, *, r: Any = None) -> list[dict[str, Any]]:
    """Every waiting command, oldest first (non-blocking)."""
    r = r or client()
    k = key(session_id, "control")
    pipe = r.pipeline()
    pipe.lrange(k, 0, -1)
    pipe.delete(k)
    raw, _ = pipe.execute()
    out: list[dict[str, Any]] = []
    for item in raw:
        try:
            value = json.loads(item)
        except ValueError:
            continue
        if isinstance(value, dict):
            out.append(value)
    return out


# --- state -------------------------------------------------------------------------------------
def set_state(session_id: int, *, r: Any = None, **fields: Any) -> None:
    """Publish what the web side needs to pre-check clicks (turn, board, status)."""
    r = r or client()
    k = key(session_id, "state")
    r.hset(k, mapping={name: json.dumps(value) for name, value in fields.items()})
    r.expire(k, STATE_TTL_S)


def get_state(session_id: int, *, r: Any = None) -> dict[str, Any]:
    """The published live state (empty when no worker runs the session)."""
    raw = (r or client()).hgetall(key(session_id, "state"))
    out: dict[str, Any] = {}
    for name, value in raw.items():
        try:
            out[name.decode() if isinstance(name, bytes) else name] = json.loads(value)
        except ValueError:
            continue
    return out


# --- viewer ------------------------------------------------------------------------------------
def set_viewer(session_id: int, host: str, port: int, *, r: Any = None) -> None:
    """Record where the session's viser server listens, as the web server reaches it."""
    (r or client()).set(key(session_id, "viewer"), f"{host}:{port}", ex=STATE_TTL_S)


def viewer(session_id: int, *, r: Any = None) -> tuple[str, int] | None:
    """(host, port) of a running session's viser server, or None."""
    value = (r or client()).get(key(session_id, "viewer"))
    if value is None:
        return None
    host, _, port = (value.decode() if isinstance(value, bytes) else str(value)).rpartition(":")
    try:
        return (host or "127.0.0.1"), int(port)
    except ValueError:
        return None


# --- presence ----------------------------------------------------------------------------------
def presence_join(session_id: int, channel: str, *, r: Any = None) -> None:
    """A participant's game socket opened: they are here (whatever they left before)."""
    pipe = (r or client()).pipeline()
    pipe.sadd(key(session_id, "presence"), channel)
    pipe.expire(key(session_id, "presence"), STATE_TTL_S)
    pipe.delete(key(session_id, "left"))
    pipe.execute()


def presence_leave(session_id: int, channel: str, *, now: float | None = None, r: Any = None) -> None:
    """A participant's game socket closed; when it was their last one, note the time they left."""
    r = r or client()
    r.srem(key(session_id, "presence"), channel)
    if r.scard(key(session_id, "presence")) == 0:
        r.set(key(session_id, "left"), repr(time.time() if now is None else now), ex=STATE_TTL_S)


def presence(session_id: int, *, r: Any = None) -> tuple[int, float | None]:
    """(open sockets, when the last one closed or None): ``(0, None)`` means never seen."""
    r = r or client()
    pipe = r.pipeline()
    pipe.scard(key(session_id, "presence"))
    pipe.get(key(session_id, "left"))
    count, left = pipe.execute()
    try:
        return int(count), (float(left) if left is not None else None)
    except ValueError:
        return int(count), None


# --- admission (the waiting room) ---------------------------------------------------------------
ADMISSION = "personalab:admission:"
ADMISSION_LOCK_S = 30


def admission_lock(*, r: Any = None) -> Any:
    """The one lock under which places are given and slots are filled (every web process, the checks)."""
    return (r or client()).lock(ADMISSION + "lock", timeout=ADMISSION_LOCK_S, blocking_timeout=ADMISSION_LOCK_S)


def admission_line(*, r: Any = None) -> list[tuple[int, float]]:
    """The waiting room, first come first: (session id, joined at wall-clock seconds)."""
    r = r or client()
    ids = [int(x) for x in r.lrange(ADMISSION + "queue", 0, -1)]
    since = r.hgetall(ADMISSION + "since")
    joined = {int(k): float(v) for k, v in since.items()}
    return [(i, joined.get(i, 0.0)) for i in ids]


def admission_join(session_id: int, *, now: float | None = None, r: Any = None) -> None:
    """Put a session at the end of the line (callers check it is not in it yet)."""
    pipe = (r or client()).pipeline()
    pipe.rpush(ADMISSION + "queue", session_id)
    pipe.hset(ADMISSION + "since", str(session_id), repr(time.time() if now is None else now))
    pipe.execute()


def admission_leave(session_id: int, *, r: Any = None) -> None:
    """Take a session out of the line (admitted, or gone)."""
    pipe = (r or client()).pipeline()
    pipe.lrem(ADMISSION + "queue", 0, session_id)
    pipe.hdel(ADMISSION + "since", str(session_id))
    pipe.execute()


def clear(session_id: int, *, r: Any = None) -> None:
    """Drop everything live about a session (it ended or was reset); presence stays, it is about
    the participant, not the game."""
    r = r or client()
    r.delete(*(key(session_id, part) for part in ("moves", "frames", "control", "state", "viewer", "claim")))
