"""The comfortability model of paper §3.4 as numbers shared by the PDDL domain and Python.

Comfort is *signed*, one value per trait, like the paper's Fig. 3: a conscientious robot's C
comfort lives above +Th, a disagreeable robot's A comfort below -Th. Only the robot's expressed
poles (|w| >= 1/3, `Personality.poles()`) carry comfort; a neutral trait stays at 0 and never
constrains a plan. Every constant lives in `ComfortModel`, so the domain generator, the expected-
comfort simulation and `after_action` can never disagree about what an action does.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING

from cognition.personality import TRAITS, Personality, trait_of

if TYPE_CHECKING:
    from cognition.perception.user_state import UserState

ERR_UNKNOWN_TRAIT = "unknown trait {trait!r}: traits are C, E, A"


@dataclass(frozen=True)
class Comfort:
    """Signed comfortability of the three traits (0 for a neutral trait)."""

    c: float
    e: float
    a: float

    def get(self, trait: str) -> float:
        """The value of trait "C", "E" or "A"."""
        if trait not in TRAITS:
            raise KeyError(ERR_UNKNOWN_TRAIT.format(trait=trait))
        return {"C": self.c, "E": self.e, "A": self.a}[trait]

    def shifted(self, delta: Mapping[str, float]) -> Comfort:
        """A new comfort with `delta` (trait -> signed change) added."""
        return Comfort(
            c=self.c + delta.get("C", 0.0),
            e=self.e + delta.get("E", 0.0),
            a=self.a + delta.get("A", 0.0),
        )

    def to_dict(self) -> dict[str, float]:
        """JSON-safe values keyed by trait letter, rounded for event logs."""
        return {t: round(self.get(t), 4) for t in TRAITS}


def pole_sign(pole: str) -> float:
    """+1 for an H pole, -1 for an L pole: the side of zero its comfort lives on."""
    return 1.0 if pole.startswith("H") else -1.0


#: Pushes of each robot action on the signed comfort axes (+1 towards the H pole). Taken from
#: paper §3.4: precise -> conscientious, wrong -> unscrupulous, replacing the human ->
#: disagreeable, telling the turn aloud -> extrovert, the wave sound -> introvert; advising the
#: human that the robot took their turn is one more utterance (talkative, E+).
AFFINITY: Mapping[str, Mapping[str, float]] = MappingProxyType({
    "pick_place_precise": MappingProxyType({"C": 1.0}),
    "pick_place_wrong": MappingProxyType({"C": -1.0}),
    "replace_human": MappingProxyType({"A": -1.0}),
    "tell_human_turn": MappingProxyType({"E": 1.0}),
    "notify_turn_sound": MappingProxyType({"E": -1.0}),
    "advise_robot_took_turn": MappingProxyType({"E": 1.0}),
})

#: Nominal durations (s) the planner predicts with; the dispatcher reports the real ones.
NOMINAL_DURATION_S: Mapping[str, float] = MappingProxyType({
    "pick_place_precise": 8.0,
    "pick_place_wrong": 8.0,
    "correct_block": 8.0,
    "replace_human": 8.0,
    "tell_human_turn": 2.0,
    "notify_turn_sound": 1.5,
    "advise_robot_took_turn": 2.0,
    "human_turn": 8.0,
    "motivate": 4.0,
})

#: Perception sensitivity of each pole (paper §3.4, last paragraph): signed-magnitude changes
#: (positive = more comfortable) for a perceived emotion and attention, scaled by |w|.
EMOTION_SENSITIVITY: Mapping[str, Mapping[str, float]] = MappingProxyType({
    # An agreeable robot suffers with an unhappy user and enjoys a happy one.
    "HA": MappingProxyType({"happy": 1.0, "sad": -2.0, "anger": -2.0, "fear": -1.5,
                            "disgust": -1.5}),
    # A disagreeable robot enjoys provoking: anger/disgust please it, happiness bores it.
    "LA": MappingProxyType({"happy": -1.5, "anger": 1.0, "disgust": 1.0}),
    # An extrovert wants high-arousal reactions; a flat face is a let-down.
    "HE": MappingProxyType({"neutral": -1.5, "happy": 1.0, "surprise": 1.0, "sad": -0.5}),
    # An introvert is unsettled by high-arousal reactions.
    "LE": MappingProxyType({"surprise": -1.5, "anger": -1.0, "happy": -0.5}),
    "HC": MappingProxyType({}),
    "LC": MappingProxyType({}),
})
ATTENTION_SENSITIVITY: Mapping[str, Mapping[str, float]] = MappingProxyType({
    "HE": MappingProxyType({"distracted": -2.0}),     # ignored -> uncomfortable
    "LE": MappingProxyType({"distracted": 0.5}),      # relieved not to be watched
    "HC": MappingProxyType({"distracted": -2.0}),     # off-task user breaks the order
    "LC": MappingProxyType({"distracted": 0.5}),
    "HA": MappingProxyType({}),
    "LA": MappingProxyType({}),
})


@dataclass(frozen=True)
class ComfortModel:
    """Every number of the comfort dynamics (the authors' domain: levels 5, dur 5, reward 5).

    threshold: the |comfort| every expressed pole must keep (the planner's subgoal).
    initial_margin: how far beyond the threshold a session starts.
    decay_per_s: |comfort| lost per second of a standard action, times |w| (steeper slope for
        a stronger trait, paper Eq. 1 and §3.4).
    offset: the complementary actions' push, times |w|.
    reward: what one motivational action restores (net of its own duration) when the user
        reacts as Episodic Memory expects. The plan metric charges each motivation the part of
        it the memory does not expect: (1 - reward share) x reward (see model.py).
    max_replacements: the authors' `replace` counter bound (< 2).
    tier_step: resolution (comfort units) of the plan metric, the comfort deficit at the end
        of the game below each pole's comfortable level (threshold + initial_margin).
    """

    threshold: float = 5.0
    initial_margin: float = 3.0
    decay_per_s: float = 0.15
    offset: float = 1.0
    reward: float = 5.0
    max_replacements: int = 2
    tier_step: float = 0.5
    durations: Mapping[str, float] = field(default_factory=lambda: NOMINAL_DURATION_S)

    def duration(self, key: str) -> float:
        """Nominal duration of an operator key (a catalogue id, human_turn, motivate...)."""
        if key.startswith("motivate_"):
            key = "motivate"
        return self.durations.get(key, self.durations["motivate"])

    def initial(self, personality: Personality) -> Comfort:
        """Threshold plus margin on each expressed pole's side; neutral traits at 0."""
        values = {t: 0.0 for t in TRAITS}
        for pole in personality.poles():
            values[trait_of(pole)] = pole_sign(pole) * (self.threshold + self.initial_margin)
        return Comfort(c=values["C"], e=values["E"], a=values["A"])

    @property
    def comfortable(self) -> float:
        """The |comfort| a session starts at: no deficit is counted at or above it."""
        return self.threshold + self.initial_margin

    def tiers(self) -> int:
        """How many metric steps lie between the threshold and the comfortable level."""
        return max(1, round(self.initial_margin / self.tier_step))

    def delta(
        self, personality: Personality, action_id: str, duration_s: float,
    ) -> dict[str, float]:
        """Signed comfort change of doing `action_id` for `duration_s` seconds.

        Standard decay pulls every expressed pole towards zero at |w| * decay_per_s; a
        complementary action adds its offset along its affinity; a motivational action
        (`motivate_<POLE>`) adds the reward to its own trait.
        """
        out: dict[str, float] = {}
        motivated = _motivated_pole(action_id)
        affinity = AFFINITY.get(action_id, {})
        for pole in personality.poles():
            trait = trait_of(pole)
            w = personality.weight(trait)
            sign = pole_sign(pole)
            if motivated == pole:
                out[trait] = sign * self.reward
                continue
            change = -sign * abs(w) * self.decay_per_s * duration_s
            change += self.offset * abs(w) * affinity.get(trait, 0.0)
            out[trait] = change
        return out

    def perception_delta(self, personality: Personality, user: UserState) -> dict[str, float]:
        """Signed comfort change caused by perceiving `user` (applied once per change)."""
        out: dict[str, float] = {}
        for pole in personality.poles():
            trait = trait_of(pole)
            weight = abs(personality.weight(trait))
            magnitude = EMOTION_SENSITIVITY[pole].get(user.emotion, 0.0)
            magnitude += ATTENTION_SENSITIVITY[pole].get(user.attention, 0.0)
            if magnitude:
                out[trait] = pole_sign(pole) * magnitude * weight
        return out


def _motivated_pole(action_id: str) -> str | None:
    """The pole of `motivate_<POLE>`, else None (Table 1 ids are resolved by the caller)."""
    if action_id.startswith("motivate_"):
        return action_id.removeprefix("motivate_").upper()
    return None


def distance(a: Comfort, b: Comfort) -> float:
    """Largest per-trait gap between two comforts (the replanning test uses it)."""
    return max(math.fabs(a.get(t) - b.get(t)) for t in TRAITS)
