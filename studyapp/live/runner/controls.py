"""The experimenter's control channel, applied between the robot's steps and while it waits."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from studyapp.live import state as live_state
from studyapp.live.lifecycle import RUNNING_STATUSES
from studyapp.live.runner.config import ERR_ABORTED, ERR_LOST, SessionStopped
from studyapp.models import Session


@dataclass
class Controls:
    """Applies experimenter commands between steps and while waiting; blocks while paused."""

    session_id: int
    wizard: Any
    bot: Any
    emit: Callable[[str, dict[str, Any]], None]
    poll_s: float = 0.25
    lost: threading.Event = field(default_factory=threading.Event)
    _paused: bool = False

    def apply(self) -> None:
        """Handle waiting commands; raise SessionStopped on abort or loss of the session."""
        if self.lost.is_set():
            raise SessionStopped(ERR_LOST)
        for command in live_state.pop_controls(self.session_id):
            op = command.get("op")
            if op == "abort":
                raise SessionStopped(ERR_ABORTED.format(reason=command.get("reason", "")))
            if op == "pause":
                self._paused = True
            elif op == "resume":
                self._paused = False
            elif op == "wizard":
                emotion, attention = command.get("emotion"), command.get("attention")
                if emotion is None and attention is None:
                    self.wizard.release()
                else:
                    current = self.wizard.current()
                    self.wizard.set(emotion or current.emotion, attention or current.attention)
                self.emit("wizard", {"emotion": emotion, "attention": attention,
                                     "by": str(command.get("by", ""))})
            elif op == "bot_state" and self.bot is not None:
                self.bot.push(command.get("emotion", "neutral"), command.get("attention", "attentive"))

    def status(self) -> str | None:
        return Session.objects.filter(pk=self.session_id).values_list("status", flat=True).first()

    def gate(self, *, allow_timeout_pause: bool = False) -> None:
        """Between steps: apply commands, then wait here while an experimenter pause lasts."""
        self.apply()
        status = self.status()
        if status == Session.Status.ABORTED:
            raise SessionStopped(ERR_ABORTED.format(reason="aborted"))
        if status not in RUNNING_STATUSES:
            raise SessionStopped(f"session is {status}")
        while status == Session.Status.PAUSED and not allow_timeout_pause:
            time.sleep(self.poll_s)
            self.apply()
            status = self.status()
            if status == Session.Status.ABORTED or status not in RUNNING_STATUSES:
                raise SessionStopped(ERR_ABORTED.format(reason="aborted"))
