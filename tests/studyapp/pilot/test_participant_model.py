"""The simulated participant's perception model: directions, keying, styles, determinism."""

from __future__ import annotations

import random
import statistics

import pytest

from questionnaires.instruments import get_instrument
from questionnaires.scoring import scale_scores
from studyapp.pilot.participant_model import (
    Mood,
    ResponseStyle,
    answer_instrument,
    impression_table,
    observe_all,
    open_impression,
)

CALM = ResponseStyle(sensitivity=1.0, acquiescence=0.0, extremity=0.0, noise_sd=0.4, rushes=False,
                     fails_attention=False)


def _action(action: str, **params) -> dict:
    return {"kind": "action", "action": action, "params": params}


EXTROVERT = [_action("tell_joke"), _action("visible_move_horizontal", velocity="high", amplitude="high",
                                              acceleration="mid", trajectory="direct"),
             _action("say_enthusiastic"), _action("pick_place_precise", velocity="high", amplitude="high",
                                                   acceleration="mid", trajectory="direct")] * 2
INTROVERT = [_action("retract", velocity="low", amplitude="low", acceleration="mid", trajectory="direct"),
             _action("prefer_private_conversation"), _action("hide_gripper", velocity="low", amplitude="low",
                                                              acceleration="mid", trajectory="direct")] * 2
DISAGREEABLE = [_action("replace_human", velocity="mid", amplitude="mid", acceleration="high",
                        trajectory="indirect"), _action("provocative_question"),
                _action("threatening_move_sagittal", velocity="mid", amplitude="mid", acceleration="high",
                        trajectory="indirect")] * 2
CARELESS = [_action("pick_place_wrong", velocity="mid", amplitude="mid", acceleration="mid",
                    trajectory="indirect"), _action("random_move"), _action("thoughtless_remark")] * 2


def test_table_covers_every_catalogue_action():
    from cognition.actions import CATALOGUE

    assert set(CATALOGUE) <= set(impression_table()["action"])


def test_perceived_directions():
    assert observe_all(EXTROVERT, sensitivity=1).scores()["extraversion"] > 3.8
    assert observe_all(INTROVERT, sensitivity=1).scores()["extraversion"] < 2.2
    assert observe_all(DISAGREEABLE, sensitivity=1).scores()["agreeableness"] < 2.2
    assert observe_all(CARELESS, sensitivity=1).scores()["conscientiousness"] < 2.2
    neutral = observe_all([], sensitivity=1).scores()
    assert all(v == 3.0 for v in neutral.values())


def test_answers_score_back_to_the_impression_through_the_real_keying():
    bfi = get_instrument("bfi10")
    rng = random.Random(1)
    scores = observe_all(EXTROVERT, sensitivity=1).scores()
    e = [scale_scores(bfi, answer_instrument(bfi, scores, CALM, rng))["extraversion"] for _ in range(200)]
    scores = observe_all(INTROVERT, sensitivity=1).scores()
    i = [scale_scores(bfi, answer_instrument(bfi, scores, CALM, rng))["extraversion"] for _ in range(200)]
    assert statistics.mean(e) - statistics.mean(i) > 1.5


def test_attention_check_and_rushers():
    bfi = get_instrument("bfi10")
    rng = random.Random(2)
    ok = answer_instrument(bfi, observe_all([], sensitivity=1).scores(), CALM, rng)
    assert ok["bfi10_attention"] == 5 and len(ok) == 11
    failing = ResponseStyle(**{**CALM.__dict__, "fails_attention": True})
    assert all(answer_instrument(bfi, {}, failing, rng)["bfi10_attention"] != 5 for _ in range(20))
    rusher = ResponseStyle(**{**CALM.__dict__, "rushes": True})
    values = [answer_instrument(bfi, {}, rusher, rng)["bfi10_1"] for _ in range(200)]
    assert set(values) == {1, 2, 3, 4, 5}


def test_godspeed_answers_are_in_range():
    gs = get_instrument("godspeed")
    scores = observe_all(DISAGREEABLE, sensitivity=1)
    answers = answer_instrument(gs, {**scores.scores(), **scores.godspeed_scores()}, CALM, random.Random(3))
    assert answers and all(1 <= v <= 5 for v in answers.values())


def test_never_reads_the_personality_and_is_deterministic():
    bfi = get_instrument("bfi10")
    leaked = [{**e, "personality": "C=1,E=1,A=1", "pole": "HE"} for e in INTROVERT]
    a = answer_instrument(bfi, observe_all(INTROVERT, sensitivity=1).scores(), CALM, random.Random(5))
    b = answer_instrument(bfi, observe_all(leaked, sensitivity=1).scores(), CALM, random.Random(5))
    assert a == b


def test_reactions_follow_the_table():
    rng = random.Random(4)
    angry = 0
    for _ in range(300):
        mood = Mood()
        mood.react(_action("provocative_question"), rng, CALM)
        angry += mood.emotion == "anger"
    assert 0.25 < angry / 300 < 0.55
    distracted = 0
    for _ in range(300):
        mood = Mood()
        mood.react(_action("wait"), rng, CALM)
        distracted += mood.attention == "distracted"
    assert 0.35 < distracted / 300 < 0.65


def test_open_impression_names_strong_traits():
    text = open_impression(observe_all(DISAGREEABLE, sensitivity=1).scores(), "en", random.Random(0))
    assert "rude" in text
    assert "scortese" in open_impression(observe_all(DISAGREEABLE, sensitivity=1).scores(), "it", random.Random(0))


def test_gestures_read_less_clearly_than_words():
    """Legibility scales what the arm says without words; a sentence's cue is taken at face value."""
    gesture = [_action("visible_move_horizontal", velocity="high", amplitude="high", acceleration="mid",
                       trajectory="direct")]
    words = [_action("say_enthusiastic")]
    clear = observe_all(gesture, sensitivity=1, legibility=1.0).cues["extraversion"]
    vague = observe_all(gesture, sensitivity=1, legibility=0.4).cues["extraversion"]
    assert vague == pytest.approx(0.4 * clear)
    assert observe_all(words, sensitivity=1, legibility=0.4).cues == observe_all(words, sensitivity=1).cues


def test_ratings_commit_to_impressions_by_gain_and_shift_by_bias():
    style = ResponseStyle(**{**CALM.__dict__, "gain": 0.5, "trait_bias": {"extraversion": 0.3}, "session_sd": 0.0})
    offsets = style.session_offsets(random.Random(0))
    assert offsets["extraversion"] == pytest.approx(0.3) and offsets["agreeableness"] == 0.0
    targets = style.rating_targets({"extraversion": 5.0, "agreeableness": 1.0}, offsets)
    assert targets == pytest.approx({"extraversion": 4.3, "agreeableness": 2.0})


def test_a_bots_bias_lasts_across_sessions_while_its_mood_varies():
    style = ResponseStyle.draw(random.Random(3))
    rng = random.Random(4)
    sessions = [style.session_offsets(rng)["extraversion"] for _ in range(400)]
    assert statistics.mean(sessions) == pytest.approx(style.trait_bias["extraversion"], abs=0.06)
    assert 0.25 < statistics.stdev(sessions) < 0.45


def _population_scores(events: list[dict], n: int, seed: int) -> list[float]:
    """Extraversion scores of n drawn bots who all watched the same session."""
    bfi = get_instrument("bfi10")
    out = []
    for i in range(n):
        rng = random.Random(f"{seed}:{i}")
        style = ResponseStyle.draw(rng, rush_rate=0.0, attention_fail_rate=0.0)
        impression = observe_all(events, sensitivity=style.sensitivity, legibility=style.legibility)
        targets = style.rating_targets(impression.scores(), style.session_offsets(rng))
        out.append(scale_scores(bfi, answer_instrument(bfi, targets, style, rng))["extraversion"])
    return out


def test_a_population_of_bots_disagrees_like_people_do():
    """Calibration: ratings spread as in the paper's Table 2 (SD ≈ 0.6-0.9 per pole), and opposite
    poles overlap — detectable, never a perfect separation (U = 0) as with identical raters."""
    high, low = _population_scores(EXTROVERT, 200, 1), _population_scores(INTROVERT, 200, 2)
    assert 0.5 < statistics.stdev(high) < 1.1 and 0.5 < statistics.stdev(low) < 1.1
    assert 0.8 < statistics.mean(high) - statistics.mean(low) < 2.5
    overlap = sum(h <= lo for h in high[:60] for lo in low[:60]) / 3600  # P(high rater ≤ low rater)
    assert 0.01 < overlap < 0.3
