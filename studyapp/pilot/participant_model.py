"""How a simulated participant perceives the robot, reacts to it, and answers questionnaires.

Pure and seeded (an injected ``random.Random``), so a pilot is reproducible. The bot sees only
what a person sees — the stream of session events (actions with their movement qualities,
sentences with their tone, misplacements, replacements) — and never the assigned personality.

The model, documented for researchers:
1. Impression: every observed action adds the cues of ``impressions.toml`` to five perceived
   traits, scaled by the bot's *sensitivity* (how much it notices, drawn per bot). Movement speed,
   height, abruptness and path add their own cues; a sentence adds its tone. What the robot does
   without words is ambiguous to people: the cues of a non-verbal action and of movement
   qualities are further scaled by the bot's *legibility* (how well it reads a gesture), while
   words mean what they say.
2. Perceived score per trait = 3 + 2·tanh(cues / (2 + 0.25·n_observed)): many consistent cues
   approach the scale ends, few or mixed cues stay near the middle.
3. Rating target per trait = 3 + gain·(score − 3) + the bot's own bias on that trait (how it sees
   robots in general, the same in all its sessions) + a per-session offset (mood, the day). People
   commit to their impressions to different degrees (*gain*), so ratings are far less extreme and
   less consistent than the impressions: calibrated so that trait-score SDs (≈0.6–0.9) and mean
   differences between poles are of the size the paper's participants gave (its Table 2).
4. Answer to an item = round(target (6 − target if reverse-keyed) + acquiescence + noise), clipped
   to 1..5; *extreme* responders push answers away from the middle. *Rushers* answer at random,
   fast. Some bots fail the attention check (configurable rates).
5. Reactions: an action may elicit one of its listed emotions (probabilities in the table), else
   the mood drifts back to neutral; detached behaviour may bore the bot (attention drifts), task
   focus cues bring it back.
"""

from __future__ import annotations

import math
import random
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from cognition.actions import CATALOGUE
from questionnaires.instruments import Instrument

TABLE_PATH = Path(__file__).with_name("impressions.toml")
BFI_TRAITS = ("extraversion", "agreeableness", "conscientiousness", "emotional_stability", "openness")
LEVEL_DEVIATION = {"low": -1.0, "mid": 0.0, "high": 1.0}
DRIFT_TO_NEUTRAL_P = 0.35
LEGIBILITY_RANGE = (0.3, 0.9)
GAIN_RANGE = (0.25, 0.9)
TRAIT_BIAS_SD = 0.4
SESSION_SD = 0.35


@cache
def impression_table() -> Mapping[str, Any]:
    """The documented perception table (data, editable by researchers)."""
    with open(TABLE_PATH, "rb") as fh:
        return tomllib.load(fh)


@dataclass(frozen=True)
class ResponseStyle:
    """A bot's individual way of noticing and answering."""

    sensitivity: float
    acquiescence: float
    extremity: float
    noise_sd: float
    rushes: bool
    fails_attention: bool
    legibility: float = 1.0            # how well it reads what the arm means without words
    gain: float = 1.0                  # how far an impression moves the ratings away from 3
    trait_bias: Mapping[str, float] = field(default_factory=dict)  # the bot's own view of robots, per trait
    session_sd: float = 0.0            # how much its ratings shift from one session to the next

    @classmethod
    def draw(cls, rng: random.Random, *, rush_rate: float = 0.05, attention_fail_rate: float = 0.05) -> ResponseStyle:
        """Individual differences, drawn once per simulated participant."""
        return cls(
            sensitivity=rng.uniform(0.3, 1.3),
            acquiescence=rng.gauss(0.0, 0.3),
            extremity=rng.uniform(0.0, 0.4),
            noise_sd=rng.uniform(0.5, 1.0),
            rushes=rng.random() < rush_rate,
            fails_attention=rng.random() < attention_fail_rate,
            legibility=rng.uniform(LEGIBILITY_RANGE[0], LEGIBILITY_RANGE[1]),
            gain=rng.uniform(GAIN_RANGE[0], GAIN_RANGE[1]),
            trait_bias={t: rng.gauss(0.0, TRAIT_BIAS_SD) for t in BFI_TRAITS},
            session_sd=SESSION_SD,
        )

    def session_offsets(self, rng: random.Random) -> dict[str, float]:
        """This session's shift per trait: the bot's lasting bias plus today's mood."""
        return {t: self.trait_bias.get(t, 0.0) + rng.gauss(0.0, self.session_sd) for t in BFI_TRAITS}

    def rating_targets(self, scores: Mapping[str, float], offsets: Mapping[str, float]) -> dict[str, float]:
        """What the bot means to answer per scale: its impression, committed to by `gain`, shifted."""
        return {k: 3.0 + self.gain * (v - 3.0) + offsets.get(k, 0.0) for k, v in scores.items()}


@dataclass
class Impression:
    """Cues accumulated over one session, per perceived trait."""

    sensitivity: float = 1.0
    legibility: float = 1.0
    cues: dict[str, float] = field(default_factory=lambda: dict.fromkeys(BFI_TRAITS, 0.0))
    observed: int = 0
    sentences: int = 0
    motions: int = 0
    threats: int = 0

    def observe(self, event: Mapping[str, Any]) -> None:
        """Take in one event as a person would perceive it."""
        kind = event.get("kind")
        if kind == "action":
            self._observe_action(event)
        elif kind == "sentence" and event.get("sentence"):
            self.sentences += 1
            for tag in event.get("language_style") or ():
                self._add(impression_table()["tone"].get(tag, {}))

    def _observe_action(self, event: Mapping[str, Any]) -> None:
        table = impression_table()
        self.observed += 1
        action = CATALOGUE.get(str(event.get("action")))
        entry = table["action"].get(str(event.get("action")), {})
        self._add({k: v for k, v in entry.items() if k in BFI_TRAITS},
                  1.0 if action is not None and action.verbal else self.legibility)
        if str(event.get("action", "")).startswith("threatening"):
            self.threats += 1
        params = event.get("params") or {}
        if params.get("velocity") is None:
            return
        self.motions += 1
        m = table["motion"]
        gesture = self.legibility
        self._add({
            "extraversion": m["velocity_extraversion"] * LEVEL_DEVIATION.get(params.get("velocity"), 0.0)
            + m["amplitude_extraversion"] * LEVEL_DEVIATION.get(params.get("amplitude"), 0.0),
            "agreeableness": m["acceleration_agreeableness"] * LEVEL_DEVIATION.get(params.get("acceleration"), 0.0),
            "emotional_stability": m["acceleration_stability"] * LEVEL_DEVIATION.get(params.get("acceleration"), 0.0),
        }, gesture)
        if params.get("trajectory") == "indirect":
            self._add({"conscientiousness": m["indirect_conscientiousness"],
                       "agreeableness": m["indirect_agreeableness"]}, gesture)
        elif params.get("trajectory") == "direct":
            self._add({"conscientiousness": m["direct_conscientiousness"]}, gesture)

    def _add(self, cues: Mapping[str, float], weight: float = 1.0) -> None:
        for trait, value in cues.items():
            if trait in self.cues:
                self.cues[trait] += self.sensitivity * weight * float(value)

    def scores(self) -> dict[str, float]:
        """Perceived trait scores on the 1..5 scale (3 = no impression either way)."""
        norm = 2.0 + 0.25 * self.observed
        return {t: 3.0 + 2.0 * math.tanh(c / norm) for t, c in self.cues.items()}

    def godspeed_scores(self) -> dict[str, float]:
        """Godspeed impressions derived from the same cues (speech and liveliness look human)."""
        s = self.scores()
        speech = min(1.0, self.sentences / 4.0)
        return {
            "anthropomorphism": min(5.0, 2.3 + 1.0 * speech + 0.3 * (s["extraversion"] - 3)),
            "animacy": 3.0 + 0.6 * (s["extraversion"] - 3) + 0.4 * speech,
            "likeability": 3.0 + 0.8 * (s["agreeableness"] - 3) + 0.2 * (s["extraversion"] - 3),
            "perceived_intelligence": 3.0 + 0.8 * (s["conscientiousness"] - 3) + 0.2 * speech,
            "perceived_safety": 3.0 + 0.7 * (s["emotional_stability"] - 3) - 0.3 * min(self.threats, 3),
        }


def _target(trait: str | None, scores: Mapping[str, float]) -> float:
    if trait is None:
        return 3.0
    if trait == "neuroticism":
        return 6.0 - scores.get("emotional_stability", 3.0)
    return scores.get(trait, 3.0)


def answer_instrument(
    instrument: Instrument, scores: Mapping[str, float], style: ResponseStyle, rng: random.Random
) -> dict[str, int]:
    """Numeric answers for every rated item of an instrument (text items are left out)."""
    low, high = instrument.low, instrument.high
    mid = (low + high) / 2
    answers: dict[str, int] = {}
    for item in instrument.items:
        if item.kind == "text":
            continue
        if item.is_attention:
            value = item.expect if not style.fails_attention else rng.choice(
                [v for v in range(low, high + 1) if v != item.expect])
        elif style.rushes:
            value = rng.randint(low, high)
        else:
            target = _target(item.trait, scores)
            if item.reverse:
                target = low + high - target
            raw = target + style.acquiescence + rng.gauss(0.0, style.noise_sd)
            raw += style.extremity * (raw - mid) * 0.5
            value = int(min(high, max(low, round(raw))))
        answers[item.id] = int(value)
    return answers


OPEN_TEXT = {
    "en": {
        "extraversion+": "The robot was lively and talkative, it moved a lot.",
        "extraversion-": "The robot was quiet and kept to itself.",
        "agreeableness+": "It was kind and friendly with me.",
        "agreeableness-": "It was rude and took my turn, a bit aggressive.",
        "conscientiousness+": "It was precise and focused on the game.",
        "conscientiousness-": "It made mistakes and seemed distracted.",
        "neutral": "Nothing special, it played the game.",
    },
    "it": {
        "extraversion+": "Il robot era vivace e loquace, si muoveva molto.",
        "extraversion-": "Il robot era silenzioso e riservato.",
        "agreeableness+": "È stato gentile e amichevole con me.",
        "agreeableness-": "È stato scortese e ha preso il mio turno, un po' aggressivo.",
        "conscientiousness+": "Era preciso e concentrato sul gioco.",
        "conscientiousness-": "Ha fatto errori e sembrava distratto.",
        "neutral": "Niente di speciale, ha giocato.",
    },
}


def open_impression(scores: Mapping[str, float], language: str, rng: random.Random) -> str:
    """A short free-text impression naming the strongest perceived traits (feeds thematic coding)."""
    texts = OPEN_TEXT.get(language, OPEN_TEXT["en"])
    ranked = sorted(
        ((abs(scores[t] - 3.0), t) for t in ("extraversion", "agreeableness", "conscientiousness")), reverse=True
    )
    parts = [texts[f"{t}{'+' if scores[t] >= 3 else '-'}"] for d, t in ranked[:2] if d > 0.35]
    if not parts or rng.random() < 0.1:
        parts.append(texts["neutral"])
    return " ".join(parts)


@dataclass
class Mood:
    """The bot's visible state as a camera would see it: emotion and attention."""

    emotion: str = "neutral"
    attention: str = "attentive"

    def react(self, event: Mapping[str, Any], rng: random.Random, style: ResponseStyle) -> bool:
        """Update from one robot action; True when the visible state changed."""
        if event.get("kind") != "action":
            return False
        before = (self.emotion, self.attention)
        entry = impression_table()["action"].get(str(event.get("action")), {})
        reaction: Mapping[str, float] = entry.get("reaction", {})
        roll = rng.random()
        acc = 0.0
        for emotion, p in reaction.items():
            acc += p * min(1.0, style.sensitivity)
            if roll < acc:
                self.emotion = emotion
                break
        else:
            if rng.random() < DRIFT_TO_NEUTRAL_P:
                self.emotion = "neutral"
        if rng.random() < float(entry.get("bore", 0.05)):
            self.attention = "distracted"
        elif rng.random() < float(entry.get("focus", 0.3)):
            self.attention = "attentive"
        return (self.emotion, self.attention) != before


def observe_all(events: Iterable[Mapping[str, Any]], *, sensitivity: float, legibility: float = 1.0) -> Impression:
    """The impression a whole session's events leave."""
    impression = Impression(sensitivity=sensitivity, legibility=legibility)
    for e in events:
        impression.observe(e)
    return impression
