"""The embodiment as the browser sees it: speech and sounds become events, the board goes live.

The wall-clock pacing of the simulated arm re-anchors itself at the start of every action
(``PyBulletEmbodiment``), so the participant's thinking time is never "caught up" at full speed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from cognition.actions import Action, get_action
from cognition.embodiment import BoardObservation, Cell, Colour, MotionResult
from cognition.parameters import BehaviourParameters
from cognition.speech.voice import turn_notification, utterance
from cognition.text_embodiment import SOUND_DURATION_S, SPEECH_MIN_S, SPEECH_S_PER_WORD


class LiveEmbodiment:
    """Wraps the real embodiment: speech and sounds go to the browser as events; the board
    goes to the live state (click pre-checks) and the viewer."""

    def __init__(self, inner: Any, *, emit: Callable[[str, dict[str, Any]], None], language: str,
                 on_board: Callable[[BoardObservation], None] | None = None, pace: float = 0.0,
                 voice_time: bool = False) -> None:
        self.inner = inner
        self.emit = emit
        self.language = language
        self.on_board = on_board
        self.pace = pace
        self.voice_time = voice_time

    def setup(self) -> None:
        self.inner.setup()

    def reset(self, seed: int) -> None:
        self.inner.reset(seed)

    def close(self) -> None:
        self.inner.close()

    def perform(self, action: Action, params: BehaviourParameters, *, cell: Cell | None = None,
                colour: Colour = "R", correct: Cell | None = None) -> MotionResult:
        result = self.inner.perform(action, params, cell=cell, colour=colour, correct=correct)
        if self.pace > 0:
            time.sleep(min(10.0, result.duration_s * self.pace))
        self._board_changed()
        return result

    def say(self, sentence: str, params: BehaviourParameters) -> None:
        spoken = utterance(sentence, params, self.language)  # type: ignore[arg-type]
        self.emit("speech", {"text": str(spoken["text"]), "lang": str(spoken["lang"]),
                             "volume": float(spoken["volume"]),  # type: ignore[arg-type]
                             "rate": float(spoken["rate"]), "pitch": float(spoken["pitch"])})  # type: ignore[arg-type]
        self.inner.say(sentence, params)
        if self.voice_time:  # the browser speaks now: let the robot wait as a speaker would
            rate = float(spoken["rate"]) or 1.0  # type: ignore[arg-type]
            time.sleep(max(SPEECH_MIN_S, SPEECH_S_PER_WORD * len(sentence.split())) / rate)

    def play_sound(self, params: BehaviourParameters) -> None:
        self.emit("sound", dict(turn_notification(params)))
        self.inner.play_sound(params)
        if self.voice_time:
            time.sleep(SOUND_DURATION_S)

    def place_human_block(self, cell: Cell) -> None:
        self.inner.place_human_block(cell)
        self._board_changed()

    def observe_board(self) -> BoardObservation:
        return self.inner.observe_board()

    def _board_changed(self) -> None:
        board = self.inner.observe_board()
        if self.on_board is not None:
            self.on_board(board)


def restore_board(inner: Any, snapshot: dict[str, Any]) -> None:
    """Put the stored board back into a simulated embodiment (a physical board already is it).

    The PyBullet arm rebuilds it by playing the placements at full speed before the game goes
    on; the text board is simply set.
    """
    cells = [c if c in ("R", "B") else None for c in (snapshot.get("board") or [])]
    restore = getattr(inner, "restore_board", None)
    if callable(restore):
        restore(cells)
        return
    realtime = getattr(inner, "realtime", False)
    inner.realtime = False
    try:
        fast = BehaviourParameters(velocity="high", acceleration="high", amplitude="low", trajectory="direct")
        for cell, colour in enumerate(cells):
            if colour == "B":
                inner.place_human_block(cell)
            elif colour == "R":
                inner.perform(get_action("pick_place_precise"), fast, cell=cell, colour="R")
    finally:
        inner.realtime = realtime
