"""What a participant's browser may receive: a whitelisted projection of stored events.

Blinding (DESIGN.md): the participant gets only what a person at the table could see or hear —
whose turn it is, the board, the robot's sentences and how they sound, the turn chime, reminders
and the status they need (waiting, playing, paused, game over). Everything else a session
records — personality, poles, weights, seed, condition, plans, comfort, action ids, memory,
perception of the user, wizard overrides, who paused or aborted and why, the generator — stays
with the experimenters. The projection is a whitelist per kind: a field or kind added to the
schema later reaches no participant until it is named here on purpose.

The monitor keeps the full events; the participant consumer's live stream and its replay both
pass through :func:`participant_event`, and its greeting through :func:`participant_summary`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

#: Kinds a participant receives, each with the payload fields they keep (renamed kinds below).
EVENT_FIELDS: Mapping[str, tuple[str, ...]] = {
    "start": (),  # a new attempt begins: the page empties its board (nothing about the robot)
    "turn": ("turn", "board"),
    "human_move": ("cell", "board"),
    "perception": ("board",),  # only the board the robot sees, which is the board on the table
    "speech": ("text", "lang", "volume", "rate", "pitch"),  # what is heard, as it is heard
    "sound": ("notes_hz", "note_s", "gap_s", "volume"),
    "reminder": (),
    "end": ("board",),
    "status": ("status",),
}
#: A perception reaches the participant as a plain board update.
RENAMED_KINDS: Mapping[str, str] = {"perception": "board"}
#: Statuses the participant page knows how to show; any other status is not sent.
PARTICIPANT_STATUSES = frozenset({"scheduled", "running", "paused", "interrupted", "aborted", "questionnaire",
                                  "completed"})
#: Values a turn may take.
TURNS = frozenset({"robot", "human"})
#: Transient notices a participant receives, with the fields they keep.
NOTICE_FIELDS: Mapping[str, tuple[str, ...]] = {
    "move_refused": ("cell", "message"),
    "board": ("board",),
    "robot_getting_ready": ("fraction", "eta_s"),
    "robot_unavailable": (),
}
#: What the participant's greeting keeps of the session summary.
SUMMARY_FIELDS = ("index", "status", "language", "webcam", "last_seq")
#: Envelope keys kept around the projected payload.
ENVELOPE_FIELDS = ("seq", "attempt", "t", "sent")


def _pick(payload: Mapping[str, Any], fields: tuple[str, ...]) -> dict[str, Any]:
    return {name: payload[name] for name in fields if name in payload}


def participant_event(envelope: Mapping[str, Any]) -> dict[str, Any] | None:
    """A stored event's websocket envelope as the participant sees it, or None when they see nothing."""
    kind = envelope.get("kind")
    fields = EVENT_FIELDS.get(kind) if isinstance(kind, str) else None
    if fields is None:
        return None
    payload = envelope.get("payload")
    if not isinstance(payload, Mapping):
        return None
    kept = _pick(payload, fields)
    if kind == "status" and kept.get("status") not in PARTICIPANT_STATUSES:
        return None
    if kind == "turn" and kept.get("turn") not in TURNS:
        return None
    out: dict[str, Any] = {"type": "event", **_pick(envelope, ENVELOPE_FIELDS)}
    out["kind"] = RENAMED_KINDS.get(kind, kind)
    out["payload"] = kept
    return out


def participant_notice(notice: Mapping[str, Any]) -> dict[str, Any] | None:
    """A transient notice as the participant sees it, or None."""
    kind = notice.get("kind")
    fields = NOTICE_FIELDS.get(kind) if isinstance(kind, str) else None
    if fields is None:
        return None
    return {"type": "notice", "kind": kind, **_pick(notice, fields)}


def participant_summary(summary: Mapping[str, Any]) -> dict[str, Any]:
    """The session summary a participant's page is greeted with (no reason, condition or identity)."""
    out = _pick(summary, SUMMARY_FIELDS)
    if out.get("status") not in PARTICIPANT_STATUSES:
        out["status"] = "scheduled"
    return out
