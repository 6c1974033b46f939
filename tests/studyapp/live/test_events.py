"""The one documented event schema: it covers every cognition event and rejects bad payloads."""

from __future__ import annotations

import dataclasses

import pytest

from cognition.events import EVENT_TYPES
from studyapp.live import events as event_schema
from studyapp.live.events import EventSchemaError, validate


def test_every_cognition_event_is_documented_field_for_field():
    for kind, cls in EVENT_TYPES.items():
        fields = {f.name for f in dataclasses.fields(cls)} - {"t"}
        assert set(event_schema.SCHEMA[kind]) == fields, kind
        assert kind in event_schema.__doc__


def test_session_kinds_are_documented():
    for kind in event_schema.SESSION_KINDS:
        assert f"    {kind} " in event_schema.__doc__, kind


def test_a_real_game_validates_event_for_event():
    from cognition.personality import Personality
    from cognition.play import play_game

    for verbal in (True, False):
        events = play_game(Personality.parse("C=1,E=-1,A=0"), verbal=verbal, seed=2)
        for event in events:
            kind, t, payload = event_schema.split_event(event.to_dict())
            assert validate(kind, payload) is payload and isinstance(t, float)


@pytest.mark.parametrize("kind,payload,message", [
    ("nope", {}, event_schema.ERR_UNKNOWN_KIND.format(kind="nope")),
    ("turn", {"turn": "human"}, event_schema.ERR_MISSING.format(kind="turn", field="board")),
    ("turn", {"turn": 3, "board": "..."}, event_schema.ERR_TYPE.format(kind="turn", field="turn", type="int",
                                                                       expected="str")),
    ("reminder", {"waited_s": True}, event_schema.ERR_TYPE.format(kind="reminder", field="waited_s", type="bool",
                                                                   expected="float|int")),
    ("turn", {"turn": "human", "board": ".", "x": 1}, event_schema.ERR_EXTRA.format(kind="turn", fields=["x"])),
    ("turn", [], event_schema.ERR_NOT_OBJECT),
])
def test_bad_payloads_are_refused_with_a_clear_message(kind, payload, message):
    with pytest.raises(EventSchemaError) as err:
        validate(kind, payload)
    assert str(err.value) == message


def test_optional_fields_may_be_left_out():
    validate("speech", {"text": "Hi", "lang": "en-GB", "volume": 0.75, "rate": 1.0, "pitch": 1.0})


def test_envelope_is_what_browsers_read():
    env = event_schema.envelope(seq=4, attempt=2, t=1.23456, kind="turn", payload={"turn": "human", "board": "x"},
                                sent=10.0)
    assert env == {"type": "event", "seq": 4, "attempt": 2, "t": 1.235, "kind": "turn",
                   "payload": {"turn": "human", "board": "x"}, "sent": 10.0}


def test_start_records_the_study_pole_rule():
    start = {"personality": "C=1,E=1,A=0", "weights": {"C": 1.0, "E": 1.0, "A": 0.0}, "condition": "speaking",
             "verbal": True, "seed": 3, "attempt": 1, "language": "en", "threshold": 2.0,
             "comfort": {"C": 5.0, "E": 5.0, "A": 0.0}, "resumed": False, "embodiment": "text"}
    with pytest.raises(EventSchemaError) as err:
        validate("start", start)
    assert str(err.value) == event_schema.ERR_MISSING.format(kind="start", field="pole_rule")
    validate("start", {**start, "pole_rule": "weighted", "memory_persistence": "participant", "memory_from": None,
                       "self_correction": "at_end", "dominance_rule": "sum"})
