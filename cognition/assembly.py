"""The one way a Dispatcher is assembled: headless play, live sessions and pilots all call it.

Callers pass their edges (embodiment, human, perception, generator, clock, emit, sentences);
the personality, condition and seed decide everything else, so the same seed gives the same game
whichever caller plays it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from cognition.clock import Clock
from cognition.dispatcher import Dispatcher, DispatcherConfig, PoleRule, SelfCorrection
from cognition.embodiment import Embodiment, HumanPlayer
from cognition.events import Emit
from cognition.memory.episodic import EpisodicMemory
from cognition.parameters import ParameterGenerator
from cognition.perception.user_state import UserPerception
from cognition.personality import Personality
from cognition.prospection import Plan, PlannerEngine, Prospection
from cognition.seeds import stream
from cognition.speech.request import SentenceGenerator


@dataclass(frozen=True)
class DispatcherEdges:
    """What the caller plugs into the architecture: how it acts, who plays, what it perceives."""

    embodiment: Embodiment
    human: HumanPlayer
    perception: UserPerception
    generator: ParameterGenerator
    clock: Clock
    emit: Emit
    sentences: SentenceGenerator | None = None
    language: str = "en"
    on_plan: Callable[[Plan], None] | None = None


def build_dispatcher(personality: Personality, *, verbal: bool, seed: int, engine: str | PlannerEngine,
                     edges: DispatcherEdges, snapshot: Mapping[str, Any] | None = None,
                     pole_rule: PoleRule = "weighted", episodic: Mapping[str, Any] | None = None,
                     self_correction: SelfCorrection = "at_end", dominance_rule: str = "sum") -> Dispatcher:
    """A new Dispatcher seeded from ``seed``, or the one ``snapshot`` stored (it carries its own rng).

    ``pole_rule`` is the study's choice of which pole drives each action (`DispatcherConfig`);
    ``episodic`` a stored Episodic Memory (`EpisodicMemory.to_dict`) a new game starts from, e.g.
    the one the participant's previous session ended with (None: the packaged initial table);
    ``self_correction`` and ``dominance_rule`` the study's settings (`DispatcherConfig`,
    `cognition.prospection.dominance`).
    """
    prospection = Prospection(personality, verbal=verbal, engine=engine, rng=stream(seed, "prospection"),
                              dominance_rule=dominance_rule)
    parts: dict[str, Any] = dict(
        embodiment=edges.embodiment, human=edges.human, perception=edges.perception, prospection=prospection,
        generator=edges.generator, sentences=edges.sentences, clock=edges.clock, emit=edges.emit,
        config=DispatcherConfig(language=edges.language, pole_rule=pole_rule, self_correction=self_correction),
        on_plan=edges.on_plan,
    )
    if snapshot:
        return Dispatcher.resume(snapshot, **parts)
    memory = EpisodicMemory.from_dict(episodic, verbal=verbal) if episodic is not None else None
    return Dispatcher(personality=personality, verbal=verbal, rng=stream(seed, "dispatcher"), episodic=memory,
                      **parts)
