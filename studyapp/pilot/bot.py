"""A simulated participant: plays blue, reacts visibly to the robot, remembers what it saw.

It is the pilot's stand-in for a person and implements the same edges a person's browser feeds:
``HumanPlayer`` (a cell per turn, after a human-like delay, sometimes hesitating or erring) and
``UserPerception`` (emotion and attention as a camera would see them, source ``bot``). It learns
about the robot only from session events (``on_event``), never from the assigned personality.
"""

from __future__ import annotations

import random
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from cognition.embodiment import BoardObservation, Cell
from cognition.game import GamePlayer
from cognition.perception.user_state import UserState
from studyapp.pilot.participant_model import Impression, Mood, ResponseStyle

ERR_FULL_BOARD = "the simulated participant was asked to move on a full board"


@dataclass(frozen=True)
class BotProfile:
    """Rates that make a population of bots (configurable per pilot)."""

    error_rate: float = 0.08          # picks a cell that breaks the colour rule (the robot corrects it)
    hesitation_rate: float = 0.2      # thinks noticeably longer
    think_s: tuple[float, float] = (1.5, 5.0)
    rush_rate: float = 0.05           # answers the questionnaire at random, fast
    attention_fail_rate: float = 0.05


@dataclass
class SimulatedParticipant:
    """One bot, one session at a time; ``rng`` is its own seeded stream."""

    rng: random.Random
    profile: BotProfile = field(default_factory=BotProfile)
    style: ResponseStyle | None = None
    advance: Any = None  # a clock's ``advance`` when time is simulated, else None
    mood: Mood = field(default_factory=Mood)
    impression: Impression | None = None
    offsets: dict[str, float] = field(default_factory=dict)  # this session's rating shift per trait
    think_times: list[float] = field(default_factory=list)
    errors: int = 0

    def __post_init__(self) -> None:
        if self.style is None:
            self.style = ResponseStyle.draw(self.rng, rush_rate=self.profile.rush_rate,
                                            attention_fail_rate=self.profile.attention_fail_rate)
        self.new_session()

    def new_session(self) -> None:
        """Forget the last robot: each session is rated on its own."""
        assert self.style is not None
        self.mood = Mood()
        self.impression = Impression(sensitivity=self.style.sensitivity, legibility=self.style.legibility)
        self.offsets = self.style.session_offsets(self.rng)

    # HumanPlayer -------------------------------------------------------------------------------
    def think_time(self) -> float:
        """Seconds before the click: a plausible delay, sometimes a long hesitation."""
        low, high = self.profile.think_s
        t = self.rng.uniform(low, high)
        if self.rng.random() < self.profile.hesitation_rate:
            t += self.rng.uniform(3.0, 10.0)
        if self.mood.attention == "distracted":
            t *= 1.5
        return round(t, 3)

    def choose_cell(self, board: BoardObservation) -> Cell:
        """A legal cell, or (at the error rate) a free cell that breaks the rule."""
        free = [c for c, colour in enumerate(board.cells) if colour is None]
        if not free:
            raise ValueError(ERR_FULL_BOARD)
        try:
            legal = list(GamePlayer(board.cells).legal_cells("B"))
        except ValueError:
            legal = []
        wrong = [c for c in free if c not in legal]
        if wrong and self.rng.random() < self.profile.error_rate:
            self.errors += 1
            return self.rng.choice(wrong)
        return self.rng.choice(legal or free)

    def wait_move(self, board: BoardObservation) -> Cell:
        """Think (simulated time when a clock is given), then choose."""
        t = self.think_time()
        self.think_times.append(t)
        if self.advance is not None:
            self.advance(t)
        cell = self.choose_cell(board)
        self.mood.attention = "attentive"  # playing brings attention back
        return cell

    def rating_targets(self) -> dict[str, float]:
        """What it means to answer per scale after this session: impression, committed to, shifted."""
        assert self.impression is not None and self.style is not None
        perceived = {**self.impression.scores(), **self.impression.godspeed_scores()}
        return self.style.rating_targets(perceived, self.offsets)

    # UserPerception ----------------------------------------------------------------------------
    def current(self) -> UserState:
        """What a camera would see now."""
        return UserState(emotion=self.mood.emotion, attention=self.mood.attention, source="bot")  # type: ignore[arg-type]

    # What it observes ----------------------------------------------------------------------------
    def on_event(self, event: Mapping[str, Any]) -> bool:
        """Take in one session event (as stored or streamed); True if the visible state changed."""
        assert self.impression is not None and self.style is not None
        self.impression.observe(event)
        return self.mood.react(event, self.rng, self.style)
