"""Typed events: everything the Dispatcher decides or perceives, as JSON-safe records.

Events are the only output of the mind besides the embodiment's actions; studyapp stores them
as SessionEvent rows and streams them to the monitor, `cognition.play --json` prints them.
`t` is the session clock (seconds, injected), so a simulated game is reproducible.
Comfort values are dicts {"C": .., "E": .., "A": ..} so events do not depend on prospection types.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

ComfortDict = dict[str, float]


def _json_safe(value: Any) -> Any:
    """Tuples become lists, nested dataclasses dicts; everything else stays as is."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {k: _json_safe(v) for k, v in dataclasses.asdict(value).items()}
    if isinstance(value, Mapping):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    return value


@dataclass(frozen=True)
class Event:
    """Base class; subclasses set `kind`. `to_dict` always includes "kind" and "t"."""

    kind: ClassVar[str] = "event"
    t: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-safe dict with "kind" first."""
        body = {f.name: _json_safe(getattr(self, f.name)) for f in dataclasses.fields(self)}
        return {"kind": self.kind, **body}


@dataclass(frozen=True)
class ActionEvent(Event):
    """One executed robot action: what, why (pole, role) and how (params), with its comfort."""

    kind: ClassVar[str] = "action"
    action: str
    pole: str | None
    verbal: bool
    role: str                      # the action's kind: task | complementary | motivational
    params: dict[str, Any]
    comfort: ComfortDict           # comfort after the action (model update)
    expected_comfort: ComfortDict | None = None   # what the plan predicted
    cell: int | None = None
    placed_cell: int | None = None
    ok: bool = True
    duration_s: float = 0.0
    detail: str = ""


@dataclass(frozen=True)
class PathEvent(Event):
    """The end effector's path of the action just reported (sampled at `hz`, metres)."""

    kind: ClassVar[str] = "path"
    action: str
    hz: float
    points: tuple[tuple[float, float, float], ...]
    marks: dict[str, tuple[int, float, float, float]] = field(default_factory=dict)


@dataclass(frozen=True)
class HumanMoveEvent(Event):
    """The human's move as chosen, and whether the game accepted it."""

    kind: ClassVar[str] = "human_move"
    cell: int
    valid: bool
    board: str
    reason: str = ""


@dataclass(frozen=True)
class PerceptionEvent(Event):
    """A perception of the user and the board, with the comfort after its asynchronous effect."""

    kind: ClassVar[str] = "perception"
    emotion: str
    attention: str
    source: str
    board: str
    comfort: ComfortDict
    misaligned: tuple[int, ...] = ()


@dataclass(frozen=True)
class PlanEvent(Event):
    """A (re)plan: its steps, engine, why it was made, and how long solving took (ms, wall)."""

    kind: ClassVar[str] = "plan"
    steps: tuple[str, ...]
    engine: str
    reason: str
    solve_ms: float
    comfort: ComfortDict


@dataclass(frozen=True)
class SentenceEvent(Event):
    """The sentence request for a verbal action; `sentence` is None when no generator exists."""

    kind: ClassVar[str] = "sentence"
    action: str
    sentence: str | None
    language: str
    emotion: str
    attention: str
    language_style: tuple[str, ...] | None = None


@dataclass(frozen=True)
class MemoryEvent(Event):
    """Episodic Memory learned from an outcome: the reward moved up or down."""

    kind: ClassVar[str] = "memory"
    action: str
    state: str
    expected: str
    observed: str
    reward: float
    comfort: ComfortDict | None = None   # comfort once the outcome is known


@dataclass(frozen=True)
class CorrectionEvent(Event):
    """The board differs from what the game expects and the robot fixes it."""

    kind: ClassVar[str] = "correction"
    source_cell: int
    target_cell: int
    colour: str
    reason: str


@dataclass(frozen=True)
class ErrorEvent(Event):
    """Something failed (an action, a planner); the session continues or stops."""

    kind: ClassVar[str] = "error"
    message: str
    fatal: bool = False


@dataclass(frozen=True)
class EndEvent(Event):
    """The game is over: final board, validity, who started and a few totals."""

    kind: ClassVar[str] = "end"
    board: str
    valid: bool
    robot_started: bool
    n_actions: int = 0
    n_plans: int = 0
    stats: dict[str, int] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Same shape as every event, keys ordered as the play CLI documents."""
        body = super().to_dict()
        head = {k: body.pop(k) for k in ("kind", "board", "valid", "robot_started")}
        return {**head, **body}


EVENT_TYPES: Mapping[str, type[Event]] = {
    cls.kind: cls
    for cls in (ActionEvent, PathEvent, HumanMoveEvent, PerceptionEvent, PlanEvent, SentenceEvent,
                MemoryEvent, CorrectionEvent, ErrorEvent, EndEvent)
}

Emit = Callable[[Event], None]
