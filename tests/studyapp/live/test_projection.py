"""The participant's projection of events: a whitelist per kind, nothing of the manipulation.

A real headless game (``cognition.play``) supplies every cognition kind as the Dispatcher emits
it; the session kinds are built as the runner and the lifecycle record them, with values chosen
to be recognisable (an experimenter's name, an abort reason, a seed).
"""

from __future__ import annotations

import json

import pytest

from cognition.personality import Personality
from cognition.play import play_game
from studyapp.live import events as event_schema
from studyapp.live import projection
from studyapp.models import Session

SEED = 987_654_321
SECRETS = ("HC+LA", "C=1,E=0,A=-1", "w_c", "weights", "not_speaking", "speaking", "motivate_", "comfort",
           "personality", "condition", "experimenter_erin", "Erin's abort reason", str(SEED), "plan", "pole",
           "params", "wizard", "generator", "model:", "rules:", "threshold", "memory", "emotion", "attention",
           "expected", "engine")


def _session_events() -> list[tuple[str, dict]]:
    return [
        ("path", {"action": "pick_place_precise", "hz": 20.0, "points": [[0.0, 0.1, 0.2, 0.3]],
                  "marks": {"grasp": 0}}),
        ("start", {"personality": "C=1,E=0,A=-1", "weights": {"C": 1.0, "E": 0.0, "A": -1.0},
                   "condition": "not_speaking", "verbal": False, "seed": SEED, "attempt": 1, "language": "en",
                   "threshold": 0.4, "comfort": {"C": 0.5, "E": 0.5, "A": 0.5}, "resumed": False,
                   "embodiment": "text", "generator": "model:HC+LA", "pole_rule": "weighted",
                   "memory_persistence": "participant", "memory_from": 3,
                   "self_correction": "at_end", "dominance_rule": "sum"}),
        ("speech", {"text": "Your turn.", "lang": "en-GB", "volume": 1.0, "rate": 1.1, "pitch": 1.15,
                    "action": "motivate_HA"}),
        ("sound", {"kind": "tone", "notes_hz": [660.0, 880.0], "note_s": 0.2, "gap_s": 0.05, "volume": 0.75}),
        ("turn", {"turn": "human", "board": "R../.../..."}),
        ("reminder", {"waited_s": 12.5}),
        ("status", {"status": "paused", "reason": "experimenter", "by": "experimenter_erin"}),
        ("status", {"status": "aborted", "reason": "Erin's abort reason", "by": "experimenter_erin"}),
        ("wizard", {"emotion": "happy", "attention": "distracted", "by": "experimenter_erin"}),
    ]


@pytest.fixture(scope="module")
def stored() -> list[dict]:
    """A whole game's events, as envelopes of stored rows (every kind the schema knows)."""
    game = play_game(Personality.parse("C=1,E=0,A=-1"), verbal=True, seed=3)
    rows = [event_schema.split_event(e.to_dict()) for e in game]
    rows = [(kind, t, payload) for kind, t, payload in rows] + [(k, 1.0, p) for k, p in _session_events()]
    out = []
    for seq, (kind, t, payload) in enumerate(rows, start=1):
        event_schema.validate(kind, payload)
        out.append(event_schema.envelope(seq=seq, attempt=1, t=t, kind=kind, payload=payload, sent=1.0))
    assert {e["kind"] for e in out} >= set(event_schema.SCHEMA) - {"correction", "error"}
    return out


def test_no_secret_reaches_the_participant(stored):
    seen = [v for v in (projection.participant_event(e) for e in stored) if v is not None]
    wire = json.dumps(seen)
    for secret in SECRETS:
        assert secret not in wire, secret
    assert "Your turn." in wire and '"board"' in wire  # what is heard and seen does arrive


def test_only_what_a_person_at_the_table_perceives(stored):
    kinds = {projection.participant_event(e)["kind"] for e in stored if projection.participant_event(e)}
    assert kinds == {"start", "speech", "sound", "turn", "human_move", "board", "reminder", "end", "status"}
    for kind in ("plan", "action", "memory", "sentence", "wizard", "correction", "error"):
        assert projection.participant_event({"kind": kind, "seq": 1, "payload": {"x": 1}}) is None


def test_fields_are_whitelisted_per_kind(stored):
    for e in stored:
        view = projection.participant_event(e)
        if view is None:
            continue
        assert set(view) <= {"type", "seq", "attempt", "t", "sent", "kind", "payload"}
        assert set(view["payload"]) <= set(projection.EVENT_FIELDS[e["kind"]])
    start = projection.participant_event(stored[-8])
    assert start == {"type": "event", "seq": stored[-8]["seq"], "attempt": 1, "t": 1.0, "sent": 1.0,
                     "kind": "start", "payload": {}}
    status = projection.participant_event(stored[-2])
    assert status["payload"] == {"status": "aborted"}


def test_whitelist_names_only_documented_fields():
    for kind, fields in projection.EVENT_FIELDS.items():
        assert set(fields) <= set(event_schema.SCHEMA[kind]), kind


def test_unknown_status_turn_or_payload_is_not_sent():
    assert projection.participant_event({"kind": "status", "payload": {"status": "HC+LA"}}) is None
    assert projection.participant_event({"kind": "turn", "payload": {"turn": "wizard", "board": "."}}) is None
    assert projection.participant_event({"kind": "turn", "payload": "not an object"}) is None
    assert projection.participant_event({"payload": {}}) is None


def test_statuses_cover_every_session_status():
    assert projection.PARTICIPANT_STATUSES == set(Session.Status.values)


def test_notices_and_summary_are_whitelisted():
    assert projection.participant_notice({"kind": "board", "board": "R../", "by": "erin"}) == {
        "type": "notice", "kind": "board", "board": "R../"}
    assert projection.participant_notice({"kind": "viewer_ready", "port": 4242}) is None
    summary = {"session_id": 7, "index": 2, "status": "paused", "reason": "Erin's abort reason", "attempt": 3,
               "verbal": True, "language": "it", "webcam": False, "personality": "HC+LA", "participant": "P01",
               "last_seq": 40}
    assert projection.participant_summary(summary) == {"index": 2, "status": "paused", "language": "it",
                                                       "webcam": False, "last_seq": 40}
