"""Episodic Memory (paper §3.4): which motivational action worked with this user, per world state.

World state = the user's perceived emotion (7) x attention (2), a bit array in the paper.
For every state and Table 1 action the reward is a fixed appropriateness part w1 plus a learned
expected-outcome part w2. Prospection says *that* a pole needs a motivational action; this memory
says *which* one, by weighted random choice on rewards (exploration, never always the same
action). After execution the perceived emotion is compared with the action's expected outcome:
w2 rises on a match and falls otherwise, so actions that fail with this user fade.
One table per condition: Speaking (verbal + gestures) and Not-Speaking (gestures only).
"""

from __future__ import annotations

import json
import random
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

from cognition.actions import Action, get_action, motivational_actions
from cognition.perception.user_state import ATTENTIONS, EMOTIONS, UserState
from cognition.personality import POLES

ERR_NOT_MOTIVATIONAL = "action {action_id!r} is not a motivational action of this memory"
ERR_POLE = "unknown pole {pole!r}: poles are " + ", ".join(POLES)
ERR_NO_ACTION = "no motivational action for pole {pole} in the {condition} condition"
ERR_STATE = "unknown world state {state!r}"
ERR_DATA = "invalid episodic memory data: {why}"
ERR_CONDITION = "stored memory is for the {stored} condition, not {wanted}"

DATA_FILE = "episodic_initial.json"


class EpisodicMemoryError(ValueError):
    """Invalid memory data or a request the memory cannot serve."""


def state_key(user: UserState) -> str:
    """Compact world-state key, e.g. "happy|attentive"."""
    return f"{user.emotion}|{user.attention}"


def state_bits(user: UserState) -> tuple[int, ...]:
    """The paper's bit array: one-hot emotion (7 bits) then one-hot attention (2 bits)."""
    return tuple(int(user.emotion == e) for e in EMOTIONS) + tuple(
        int(user.attention == a) for a in ATTENTIONS)


ALL_STATES: tuple[str, ...] = tuple(f"{e}|{a}" for e in EMOTIONS for a in ATTENTIONS)


@dataclass
class Entry:
    """One (state, action) cell: fixed w1, learned w2, the emotion the action should elicit."""

    w1: float
    w2: float
    expected: str

    @property
    def reward(self) -> float:
        """Total reward used for the weighted choice."""
        return self.w1 + self.w2


@cache
def _packaged_data() -> Mapping[str, Any]:
    """The initial data file, read once per process (it never changes at run time)."""
    text = resources.files("cognition.memory").joinpath(DATA_FILE).read_text(encoding="utf-8")
    return json.loads(text)


def condition_name(verbal: bool) -> str:
    """"speaking" or "not_speaking", the study's condition names."""
    return "speaking" if verbal else "not_speaking"


class EpisodicMemory:
    """A table state -> action id -> Entry for one condition; learning is in place."""

    def __init__(
        self,
        table: dict[str, dict[str, Entry]],
        *,
        verbal: bool,
        learning_rate: float = 0.1,
        w2_min: float = 0.0,
        w2_max: float = 1.0,
        min_reward: float = 0.05,
    ) -> None:
        self._table = table
        self.verbal = verbal
        self.learning_rate = learning_rate
        self.w2_min = w2_min
        self.w2_max = w2_max
        self.min_reward = min_reward

    @property
    def condition(self) -> str:
        """The condition this table belongs to."""
        return condition_name(self.verbal)

    # --- construction ------------------------------------------------------------------------
    @classmethod
    def initial(cls, *, verbal: bool, data: Mapping[str, Any] | None = None) -> EpisodicMemory:
        """A fresh table for a condition, from `data` or the packaged initial data file."""
        data = _packaged_data() if data is None else data
        try:
            specs: Mapping[str, Mapping[str, Any]] = data["actions"]
            w2_initial = float(data.get("w2_initial", 0.5))
            options = {p: motivational_actions(p, verbal_condition=verbal) for p in POLES}
            table: dict[str, dict[str, Entry]] = {}
            for state in ALL_STATES:
                emotion, attention = state.split("|")
                row: dict[str, Entry] = {}
                for actions in options.values():
                    for action in actions:
                        spec = specs[action.id]
                        w1 = float(spec.get("emotion", {}).get(emotion, spec["default"]))
                        if attention == "distracted" and "distracted" in spec:
                            w1 = max(w1, float(spec["distracted"]))
                        expected = str(spec["expected"])
                        if expected not in EMOTIONS:
                            raise EpisodicMemoryError(ERR_DATA.format(
                                why=f"{action.id}: unknown expected emotion {expected!r}"))
                        row[action.id] = Entry(w1=w1, w2=w2_initial, expected=expected)
                table[state] = row
            return cls(
                table,
                verbal=verbal,
                learning_rate=float(data.get("learning_rate", 0.1)),
                w2_min=float(data.get("w2_min", 0.0)),
                w2_max=float(data.get("w2_max", 1.0)),
                min_reward=float(data.get("min_reward", 0.05)),
            )
        except KeyError as missing:
            raise EpisodicMemoryError(ERR_DATA.format(why=f"missing {missing}")) from None

    # --- queries -----------------------------------------------------------------------------
    def entry(self, user: UserState | str, action_id: str) -> Entry:
        """The cell for a world state and action (raises for non-motivational ids)."""
        key = user if isinstance(user, str) else state_key(user)
        row = self._table.get(key)
        if row is None:
            raise EpisodicMemoryError(ERR_STATE.format(state=key))
        if action_id not in row:
            get_action(action_id)  # unknown ids raise UnknownActionError
            raise EpisodicMemoryError(ERR_NOT_MOTIVATIONAL.format(action_id=action_id))
        return row[action_id]

    def reward(self, user: UserState | str, action_id: str) -> float:
        """w1 + w2 for a state and action."""
        return self.entry(user, action_id).reward

    def expected_outcome(self, user: UserState, action_id: str) -> str:
        """The emotion this action is expected to elicit in this state."""
        return self.entry(user, action_id).expected

    def options(self, pole: str) -> tuple[Action, ...]:
        """The pole's motivational actions in this memory's condition."""
        if pole not in POLES:
            raise EpisodicMemoryError(ERR_POLE.format(pole=pole))
        return motivational_actions(pole, verbal_condition=self.verbal)

    def reward_share(self, pole: str, user: UserState | str) -> float:
        """What motivating `pole` in this state is expected to be worth, as a share in [0, 1].

        The expected reward of `choose` (each action weighted by its own reward, as the choice
        is) over the largest reward a cell can hold (w1 <= 1 plus w2_max). Prospection turns it
        into the comfort a planned motivation is expected to restore, so what this memory
        learned changes what the robot plans. 0 when the pole has no action in the condition.
        """
        actions = self.options(pole)
        weights = [max(self.min_reward, self.reward(user, a.id)) for a in actions]
        if not weights:
            return 0.0
        expected = sum(w * w for w in weights) / sum(weights)
        return round(min(1.0, expected / (1.0 + self.w2_max)), 4)

    def choose(self, pole: str, user: UserState, rng: random.Random) -> Action:
        """Weighted random choice among the pole's actions, weights = rewards in this state."""
        actions = self.options(pole)
        if not actions:
            raise EpisodicMemoryError(ERR_NO_ACTION.format(pole=pole, condition=self.condition))
        weights = [max(self.min_reward, self.reward(user, a.id)) for a in actions]
        return rng.choices(actions, weights=weights, k=1)[0]

    # --- learning ----------------------------------------------------------------------------
    def update(self, user_before: UserState, action_id: str, observed_emotion: str) -> float:
        """Learn from an outcome: w2 up if the observed emotion is the expected one, else down.

        Returns the new reward. The fixed part w1 never changes (appropriateness is a prior).
        """
        entry = self.entry(user_before, action_id)
        step = self.learning_rate if observed_emotion == entry.expected else -self.learning_rate
        entry.w2 = min(self.w2_max, max(self.w2_min, entry.w2 + step))
        return entry.reward

    # --- persistence -------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """JSON-safe snapshot, stored with the session so the next one can resume it."""
        return {
            "condition": self.condition,
            "learning_rate": self.learning_rate,
            "w2_min": self.w2_min,
            "w2_max": self.w2_max,
            "min_reward": self.min_reward,
            "table": {
                state: {aid: [e.w1, e.w2, e.expected] for aid, e in row.items()}
                for state, row in self._table.items()
            },
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, verbal: bool | None = None) -> EpisodicMemory:
        """Inverse of to_dict; `verbal` (if given) must match the stored condition."""
        try:
            stored_verbal = data["condition"] == "speaking"
            if verbal is not None and verbal != stored_verbal:
                raise EpisodicMemoryError(ERR_CONDITION.format(
                    stored=data["condition"], wanted=condition_name(verbal)))
            table = {
                state: {aid: Entry(float(v[0]), float(v[1]), str(v[2])) for aid, v in row.items()}
                for state, row in data["table"].items()
            }
            return cls(
                table,
                verbal=stored_verbal,
                learning_rate=float(data["learning_rate"]),
                w2_min=float(data["w2_min"]),
                w2_max=float(data["w2_max"]),
                min_reward=float(data["min_reward"]),
            )
        except (KeyError, TypeError, IndexError, ValueError) as exc:
            if isinstance(exc, EpisodicMemoryError):
                raise
            raise EpisodicMemoryError(ERR_DATA.format(why=repr(exc))) from None
