"""The participant as the Dispatcher's HumanPlayer: their clicks arrive through Redis."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from cognition.embodiment import BoardObservation, Cell
from studyapp.live import bus as events_bus
from studyapp.live import state as live_state
from studyapp.live.inputs import MOVE_BAD_CELL, MOVE_CELL_TAKEN
from studyapp.live.lifecycle import PAUSED_BY_TIMEOUT, session_pause, session_unpause
from studyapp.live.runner.controls import Controls

REPUBLISH_CHECK_S = 1.0


class RedisHumanPlayer:
    """Waits for the participant's click (BLPOP on the session's move list).

    After ``reminder_s`` a reminder event nudges the participant; after ``timeout_s`` the
    session pauses visibly (status paused, reason timeout) and keeps waiting: a later click
    resumes it. Clicks on occupied or non-existent cells are refused with a message and the
    wait goes on: the robot's perception of the board is the source of truth.
    """

    def __init__(self, session_id: int, *, emit: Callable[[str, dict[str, Any]], None],
                 controls: Controls, reminder_s: float, timeout_s: float, poll_s: float = 0.25,
                 notice: Callable[[dict[str, Any]], None] | None = None,
                 pop: Callable[[float], int | None] | None = None) -> None:
        self.session_id = session_id
        self.emit = emit
        self.controls = controls
        self.reminder_s = reminder_s
        self.timeout_s = timeout_s
        self.poll_s = poll_s
        self._checked_at = 0.0
        self._notice = notice or (lambda n: events_bus.publish_notice(session_id, n))
        self._pop = pop or (lambda timeout: live_state.pop_move(session_id, timeout))

    def wait_move(self, board: BoardObservation) -> Cell:
        """Block until a possible click arrives; reminders and the timeout pause on the way."""
        text = board.as_text()
        live_state.clear_moves(self.session_id)
        live_state.release_turn(self.session_id)
        live_state.set_state(self.session_id, turn="human", board=text)
        self.emit("turn", {"turn": "human", "board": text})
        start = time.monotonic()
        reminded = paused = False
        try:
            while True:
                self.controls.gate(allow_timeout_pause=paused)
                cell = self._pop(self.poll_s)
                waited = time.monotonic() - start
                if cell is None:
                    self._still_published(text)
                    if not reminded and waited >= self.reminder_s:
                        reminded = True
                        self.emit("reminder", {"waited_s": round(waited, 1)})
                    if not paused and waited >= self.timeout_s:
                        paused = True
                        session_pause(session_id=self.session_id, reason=PAUSED_BY_TIMEOUT)
                    continue
                if not 0 <= cell <= 8:
                    live_state.release_turn(self.session_id)
                    self._notice({"kind": "move_refused", "cell": cell, "message": MOVE_BAD_CELL})
                    continue
                if board.cells[cell] is not None:
                    live_state.release_turn(self.session_id)
                    self._notice({"kind": "move_refused", "cell": cell,
                                  "message": MOVE_CELL_TAKEN})
                    continue
                if paused:
                    session_unpause(session_id=self.session_id, reason="participant moved", by="participant")
                return cell
        finally:
            live_state.set_state(self.session_id, turn="robot")

    def _still_published(self, text: str) -> None:
        """A Redis that restarted empty lost the open turn, and the web side would refuse every
        click as "the robot's turn": publish it again (checked about once a second)."""
        now = time.monotonic()
        if now - self._checked_at < REPUBLISH_CHECK_S:
            return
        self._checked_at = now
        if not live_state.get_state(self.session_id):
            live_state.set_state(self.session_id, turn="human", board=text)
