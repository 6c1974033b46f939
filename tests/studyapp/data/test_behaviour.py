"""The manipulation check: measures from stored events, and the designed personality visible in them.

The contrasts are measured on the real PyBullet arm (pilot's fast physics), playing the paper's 12
personalities in both conditions over a few seeds, then reading only the events a session stores.
"""

from __future__ import annotations

from collections.abc import Iterator
from statistics import mean

import pytest

from cognition.personality import STUDY_PERSONALITIES, Personality
from cognition.play import build_game
from studyapp.data.behaviour import MEASURES, behaviour_measures, placement_measures
from studyapp.live.events import split_event, validate

SEEDS = (0, 1)


def _stored(events) -> list[tuple[str, dict]]:
    """The events as a session stores them (schema-checked payloads)."""
    out = []
    for event in events:
        kind, _, payload = split_event(event.to_dict())
        out.append((kind, validate(kind, payload)))
    return out


def _line(a, b, n):
    return [[a[i] + (b[i] - a[i]) * k / n for i in range(3)] for k in range(n + 1)]


def test_placement_measures_of_a_known_path():
    """Up 0.1 m over the block, across 0.3 m with a 0.05 m sideways bulge, down: values by hand."""
    grasp, release = [0.0, 0.0, 0.0], [0.3, 0.0, 0.0]
    approach = _line([0.0, 0.0, 0.2], [0.0, 0.0, 0.0], 4)
    lift = _line(grasp, [0.0, 0.0, 0.1], 2)
    across = _line([0.0, 0.0, 0.1], [0.15, 0.05, 0.1], 3)[1:] + _line([0.15, 0.05, 0.1], [0.3, 0.0, 0.1], 3)[1:]
    down = _line([0.3, 0.0, 0.1], release, 2)[1:]
    points = approach + lift[1:] + across + down
    path = {"action": "pick_place_precise", "hz": 20.0, "points": points,
            "marks": {"grasp": [len(approach), *grasp], "release": [len(points), *release]}}
    m = placement_measures(path)
    assert m["pre_grasp_height"] == pytest.approx(0.2)
    assert m["post_grasp_height"] == pytest.approx(0.1)
    assert m["straightness"] == pytest.approx(2 * (0.15**2 + 0.05**2) ** 0.5 / 0.3)
    assert m["peak_speed"] == pytest.approx((0.15**2 + 0.05**2) ** 0.5 / 3 * 20)  # a step of the bulge
    length = 0.2 + 0.1 + 2 * (0.15**2 + 0.05**2) ** 0.5 + 0.1
    assert m["mean_speed"] == pytest.approx(length / ((len(points) - 1) / 20))


def test_behaviour_csv_documents_every_measure():
    from studyapp.data.export import codebook

    assert tuple(codebook.columns("behaviour.csv")[-len(MEASURES):]) == MEASURES


def test_a_session_without_events_or_paths_has_counts_and_no_path_measures():
    assert set(behaviour_measures([])) == set(MEASURES)
    game = build_game(Personality.parse("C=-1,A=-1"), verbal=True, seed=3)
    game.run()
    m = behaviour_measures(_stored(game.events))  # the text board records no arm path
    assert m["n_actions"] > 0 and m["n_paths"] == 0 and m["peak_speed"] is None and m["straightness"] is None
    assert m["n_verbal"] > 0 and m["speech_volume"] is not None and m["style_tags"]


@pytest.mark.parametrize("personality", STUDY_PERSONALITIES, ids=lambda p: p.label)
def test_not_speaking_never_speaks(personality):
    for seed in SEEDS:
        game = build_game(personality, verbal=False, seed=seed)
        game.run()
        stored = _stored(game.events)
        assert behaviour_measures(stored)["n_verbal"] == 0
        assert not any(kind == "sentence" for kind, _ in stored)
        assert behaviour_measures(stored)["style_tags"] == "" and behaviour_measures(stored)["speech_volume"] is None


def _pybullet_sessions() -> Iterator[tuple[Personality, bool, dict]]:
    from robot.embodiment import PyBulletEmbodiment

    body = PyBulletEmbodiment(seed=0, physics_hz=30, memo_board=True)  # the pilots' fast physics
    body.setup()
    try:
        for personality in STUDY_PERSONALITIES:
            for seed in SEEDS:
                verbal = seed % 2 == 0  # both conditions for every personality
                game = build_game(personality, verbal=verbal, seed=seed)
                body.reset(seed)
                body.clock = game.clock
                game.dispatcher.embodiment = body
                end = game.run()
                assert end.valid, (personality.label, seed)
                yield personality, verbal, behaviour_measures(_stored(game.events))
    finally:
        body.close()


@pytest.fixture(scope="module")
def sessions() -> list[tuple[Personality, bool, dict]]:
    return list(_pybullet_sessions())


def _by_pole(sessions, pole: str, measure: str) -> float:
    values = [m[measure] for p, _, m in sessions if pole in p.poles() and m[measure] is not None]
    assert len(values) >= 2 * len(SEEDS), (pole, measure)
    return mean(values)


@pytest.mark.slow
def test_every_arm_session_stores_its_placement_paths(sessions):
    for _, _, m in sessions:
        assert m["n_paths"] >= m["n_placements"] > 0
        assert m["peak_speed"] > m["mean_speed"] > 0 and m["straightness"] >= 1.0 - 1e-6


@pytest.mark.slow
def test_extravert_placements_reach_higher_and_faster_than_introvert(sessions):
    for measure in ("pre_grasp_height", "post_grasp_height", "peak_speed", "mean_speed"):
        assert _by_pole(sessions, "HE", measure) > _by_pole(sessions, "LE", measure), measure


@pytest.mark.slow
def test_disagreeable_and_unscrupulous_paths_are_less_straight(sessions):
    assert _by_pole(sessions, "LA", "straightness") > _by_pole(sessions, "HA", "straightness")
    assert _by_pole(sessions, "LC", "straightness") > _by_pole(sessions, "HC", "straightness")


@pytest.mark.slow
def test_disagreeable_robots_replace_more_and_unscrupulous_ones_place_wrongly_more(sessions):
    assert _by_pole(sessions, "LA", "n_replacements") > _by_pole(sessions, "HA", "n_replacements")
    assert _by_pole(sessions, "LC", "n_wrong_placements") > _by_pole(sessions, "HC", "n_wrong_placements")


@pytest.mark.slow
def test_the_not_speaking_arm_never_speaks(sessions):
    assert all(m["n_verbal"] == 0 for _, verbal, m in sessions if not verbal)
    assert all(m["n_verbal"] > 0 for _, verbal, m in sessions if verbal)
