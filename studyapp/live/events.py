"""The one documented schema of stored session events (SessionEvent.payload) and their wire form.

Every event a live session stores is a row ``SessionEvent(session, seq, attempt, t, kind,
payload)``. ``t`` is seconds since the attempt started; ``seq`` increases across attempts, so a
browser that reconnects asks for "everything after seq N" and loses nothing. The payload of
each kind has the fields below (name → JSON types; ``?`` marks optional keys). The cognition
kinds are the Dispatcher's typed events (``cognition.events``) minus ``kind`` and ``t``, which
move to the row; the session kinds are added by the session runner.

Cognition kinds
    action      a robot action: action, pole, verbal, role (task|complementary|motivational),
                params (behavioural parameters), comfort (after), expected_comfort (plan's
                prediction), cell, placed_cell, ok, duration_s, detail
    path        the end effector's path of the action just before it (arm embodiments only):
                action, hz, points ([x, y, z] in metres at k/hz s after the action began),
                marks ({"grasp"|"release": [index of the first point at or after it, x, y, z]})
    human_move  the participant's move: cell, valid, board, reason
    perception  user emotion/attention with its source (camera|wizard|bot|sim|default), board,
                comfort after the asynchronous effect, misaligned
    plan        a (re)plan: steps, engine, reason, solve_ms, comfort
    sentence    the sentence chosen for a verbal action (text, language, user state, style)
    memory      Episodic Memory learning: action, state, expected, observed, reward, comfort
    correction  the robot fixes a misplaced block: source_cell, target_cell, colour, reason
    error       a non-fatal or fatal failure: message, fatal
    end         the game is over: board, valid, robot_started, n_actions, n_plans, stats
Session kinds
    start       an attempt begins: personality (text and weights), condition, verbal, seed,
                attempt, language, threshold, initial comfort, resumed, embodiment,
                generator?, pole_rule (which pole drives each action: weighted|catalogue),
                memory_persistence (participant|session), memory_from (the index of the
                session whose final Episodic Memory this game starts from, or None),
                self_correction (when the robot re-centres its own blocks: at_end|now|human),
                dominance_rule (who starts: sum|sum_robot_ties|either_pole|human_first)
    speech      what the browser speaks: text, lang (BCP-47), volume, rate, pitch
    sound       the Not-Speaking turn chime: notes_hz, note_s, gap_s, volume
    turn        whose turn it is now: turn (robot|human), board
    reminder    the participant has not moved for a while: waited_s
    status      a status change: status, reason, by (system|worker|<username>)
    wizard      an experimenter override of perception: emotion, attention (None = released), by

The websocket envelope (participant page and monitor) is
``{"type": "event", "seq", "attempt", "t", "kind", "payload", "sent": unix seconds}``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from cognition.events import EVENT_TYPES

NUM = (int, float)
STR = (str,)
BOOL = (bool,)
INT = (int,)
DICT = (dict,)
LIST = (list,)
NONE = (type(None),)

ERR_UNKNOWN_KIND = "unknown event kind {kind!r}"
ERR_MISSING = "event {kind!r} lacks the field {field!r}"
ERR_TYPE = "event {kind!r} field {field!r} has type {type}, expected {expected}"
ERR_EXTRA = "event {kind!r} has undocumented fields {fields}"
ERR_NOT_OBJECT = "an event payload must be a JSON object"


class EventSchemaError(ValueError):
    """A payload does not match the documented schema (a programming error, caught in tests)."""


Field = tuple[tuple[type, ...], bool]  # (accepted types, required)


def _f(*types: tuple[type, ...], required: bool = True) -> Field:
    merged: tuple[type, ...] = tuple(t for group in types for t in group)
    return merged, required


SCHEMA: Mapping[str, Mapping[str, Field]] = {
    "action": {
        "action": _f(STR), "pole": _f(STR, NONE), "verbal": _f(BOOL), "role": _f(STR),
        "params": _f(DICT), "comfort": _f(DICT), "expected_comfort": _f(DICT, NONE),
        "cell": _f(INT, NONE), "placed_cell": _f(INT, NONE), "ok": _f(BOOL),
        "duration_s": _f(NUM), "detail": _f(STR),
    },
    "path": {"action": _f(STR), "hz": _f(NUM), "points": _f(LIST), "marks": _f(DICT)},
    "human_move": {"cell": _f(INT), "valid": _f(BOOL), "board": _f(STR), "reason": _f(STR)},
    "perception": {
        "emotion": _f(STR), "attention": _f(STR), "source": _f(STR), "board": _f(STR),
        "comfort": _f(DICT), "misaligned": _f(LIST),
    },
    "plan": {"steps": _f(LIST), "engine": _f(STR), "reason": _f(STR), "solve_ms": _f(NUM),
             "comfort": _f(DICT)},
    "sentence": {
        "action": _f(STR), "sentence": _f(STR, NONE), "language": _f(STR), "emotion": _f(STR),
        "attention": _f(STR), "language_style": _f(LIST, NONE),
    },
    "memory": {"action": _f(STR), "state": _f(STR), "expected": _f(STR), "observed": _f(STR),
               "reward": _f(NUM), "comfort": _f(DICT, NONE)},
    "correction": {"source_cell": _f(INT), "target_cell": _f(INT), "colour": _f(STR),
                   "reason": _f(STR)},
    "error": {"message": _f(STR), "fatal": _f(BOOL)},
    "end": {"board": _f(STR), "valid": _f(BOOL), "robot_started": _f(BOOL), "n_actions": _f(INT),
            "n_plans": _f(INT), "stats": _f(DICT)},
    "start": {
        "personality": _f(STR), "weights": _f(DICT), "condition": _f(STR), "verbal": _f(BOOL),
        "seed": _f(INT), "attempt": _f(INT), "language": _f(STR), "threshold": _f(NUM),
        "comfort": _f(DICT), "resumed": _f(BOOL), "embodiment": _f(STR),
        "generator": _f(STR, required=False), "pole_rule": _f(STR),
        "memory_persistence": _f(STR), "memory_from": _f(INT, NONE),
        "self_correction": _f(STR), "dominance_rule": _f(STR),
    },
    "speech": {"text": _f(STR), "lang": _f(STR), "volume": _f(NUM), "rate": _f(NUM),
               "pitch": _f(NUM), "action": _f(STR, NONE, required=False)},
    "sound": {"kind": _f(STR, required=False), "notes_hz": _f(LIST), "note_s": _f(NUM),
              "gap_s": _f(NUM), "volume": _f(NUM)},
    "turn": {"turn": _f(STR), "board": _f(STR)},
    "reminder": {"waited_s": _f(NUM)},
    "status": {"status": _f(STR), "reason": _f(STR), "by": _f(STR)},
    "wizard": {"emotion": _f(STR, NONE), "attention": _f(STR, NONE), "by": _f(STR)},
}

COGNITION_KINDS = frozenset(EVENT_TYPES)
SESSION_KINDS = frozenset(SCHEMA) - COGNITION_KINDS


def _type_name(value: object) -> str:
    return type(value).__name__


def validate(kind: str, payload: Any) -> dict[str, Any]:
    """Check a payload against its kind's schema; returns it unchanged when valid."""
    fields = SCHEMA.get(kind)
    if fields is None:
        raise EventSchemaError(ERR_UNKNOWN_KIND.format(kind=kind))
    if not isinstance(payload, dict):
        raise EventSchemaError(ERR_NOT_OBJECT)
    for name, (types, required) in fields.items():
        if name not in payload:
            if required:
                raise EventSchemaError(ERR_MISSING.format(kind=kind, field=name))
            continue
        value = payload[name]
        # bool is an int in Python; an int field must not silently accept True.
        if isinstance(value, bool) and bool not in types:
            ok = False
        else:
            ok = isinstance(value, types)
        if not ok:
            expected = "|".join(sorted({t.__name__ for t in types}))
            raise EventSchemaError(ERR_TYPE.format(kind=kind, field=name, type=_type_name(value),
                                                   expected=expected))
    extra = sorted(set(payload) - set(fields))
    if extra:
        raise EventSchemaError(ERR_EXTRA.format(kind=kind, fields=extra))
    return payload


def split_event(event_dict: Mapping[str, Any]) -> tuple[str, float, dict[str, Any]]:
    """A cognition event's ``to_dict()`` → (kind, t, payload) as stored."""
    body = dict(event_dict)
    kind = str(body.pop("kind"))
    t = float(body.pop("t"))
    return kind, t, body


def envelope(*, seq: int, attempt: int, t: float, kind: str, payload: Mapping[str, Any],
             sent: float | None = None) -> dict[str, Any]:
    """The websocket form of a stored event (what the participant page and monitor read)."""
    out: dict[str, Any] = {"type": "event", "seq": seq, "attempt": attempt, "t": round(t, 3),
                           "kind": kind, "payload": dict(payload)}
    if sent is not None:
        out["sent"] = sent
    return out
