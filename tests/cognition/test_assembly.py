"""The one Dispatcher builder: same seed, same game; a stored snapshot continues the same game."""

from __future__ import annotations

import json

from cognition.assembly import DispatcherEdges, build_dispatcher
from cognition.clock import SimClock
from cognition.generator import RuleBasedGenerator
from cognition.personality import Personality
from cognition.play import build_game, reproducible_engine
from cognition.seeds import stream
from cognition.sim_user import SimulatedUser
from cognition.text_embodiment import TextEmbodiment

PERSONALITY = Personality.parse("C=1,E=0,A=-1")


def _edges(seed: int, events: list) -> tuple[DispatcherEdges, TextEmbodiment, SimulatedUser]:
    clock = SimClock()
    body = TextEmbodiment(clock)
    body.setup()
    body.reset(seed)
    user = SimulatedUser(stream(seed, "user"), clock, error_p=0.1)

    def emit(event) -> None:
        events.append(event)
        user.on_event(event)

    edges = DispatcherEdges(embodiment=body, human=user, perception=user, generator=RuleBasedGenerator(),
                            clock=clock, emit=emit)
    return edges, body, user


def _kinds_and_board(events: list) -> tuple[list[str], str]:
    return [e.kind for e in events], events[-1].board


def test_builder_plays_the_same_game_as_headless_play():
    """cognition.play wires its game through the builder: identical edges give an identical game."""
    played = build_game(PERSONALITY, verbal=False, seed=11, sentences=False)
    played.run()
    events: list = []
    edges, _, _ = _edges(11, events)
    build_dispatcher(PERSONALITY, verbal=False, seed=11, engine=reproducible_engine("kairos"), edges=edges).run()
    assert _kinds_and_board(events) == _kinds_and_board(played.events)


def test_snapshot_resumes_through_the_builder():
    events: list = []
    edges, body, _ = _edges(4, events)
    first = build_dispatcher(PERSONALITY, verbal=False, seed=4, engine=reproducible_engine("kairos"), edges=edges)
    first.start()
    for _ in range(5):
        assert first.step()
    snapshot = json.loads(json.dumps(first.snapshot()))
    resumed = build_dispatcher(PERSONALITY, verbal=False, seed=4, engine=reproducible_engine("kairos"),
                               edges=edges, snapshot=snapshot)
    assert resumed.episodic.to_dict() == first.episodic.to_dict()
    end = resumed.run()
    assert end.valid and end.board.count("R") + end.board.count("B") == 9
    assert any(e.kind == "plan" and e.reason == "resume" for e in events)


def test_a_new_game_can_start_from_a_stored_episodic_memory():
    """The participant's previous session's memory: the new game learns on from it."""
    events: list = []
    edges, _, _ = _edges(5, events)
    first = build_dispatcher(PERSONALITY, verbal=False, seed=5, engine=reproducible_engine("kairos"), edges=edges)
    first.run()
    learned = json.loads(json.dumps(first.episodic.to_dict()))
    assert learned != build_dispatcher(PERSONALITY, verbal=False, seed=6, engine=reproducible_engine("kairos"),
                                       edges=edges).episodic.to_dict()  # the game taught it something
    edges, _, _ = _edges(6, [])
    second = build_dispatcher(PERSONALITY, verbal=False, seed=6, engine=reproducible_engine("kairos"), edges=edges,
                              episodic=learned)
    assert second.episodic.to_dict() == learned
