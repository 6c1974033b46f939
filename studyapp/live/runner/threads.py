"""The two threads beside a running game: the heartbeat that proves the worker lives, the frame feeder."""

from __future__ import annotations

import logging
import threading
from typing import Any

from django.db import close_old_connections, connection

from studyapp.live import state as live_state
from studyapp.live.lifecycle import session_heartbeat

log = logging.getLogger(__name__)


class Heartbeat(threading.Thread):
    """Beats every ``period`` seconds; sets ``lost`` when the session is no longer ours. Each beat
    also re-advertises the session's 3D view if Redis lost it (a restarted Redis starts empty, and
    the web server's proxy would answer 404 to the participant's reconnecting view)."""

    def __init__(self, session_id: int, worker: str, period: float, lost: threading.Event,
                 viewer: tuple[str, int] | None = None) -> None:
        super().__init__(name=f"heartbeat-{session_id}", daemon=True)
        self.session_id, self.worker, self.period, self.lost = session_id, worker, period, lost
        self.viewer = viewer
        self.stopped = threading.Event()

    def run(self) -> None:
        try:
            while not self.stopped.wait(self.period):
                close_old_connections()
                if not session_heartbeat(session_id=self.session_id, worker=self.worker):
                    self.lost.set()
                    return
                self._advertise()
        finally:
            connection.close()

    def _advertise(self) -> None:
        if self.viewer is None:
            return
        try:
            if live_state.viewer(self.session_id) is None:
                live_state.set_viewer(self.session_id, *self.viewer)
        except Exception:  # Redis is away for a moment: the next beat tries again
            log.warning("could not re-advertise the 3D view of session %s", self.session_id, exc_info=True)


class FrameFeeder(threading.Thread):
    """Moves webcam frames from Redis into the camera perception; pixels never touch disk."""

    def __init__(self, session_id: int, camera: Any) -> None:
        super().__init__(name=f"frames-{session_id}", daemon=True)
        self.session_id, self.camera = session_id, camera
        self.stopped = threading.Event()
        self.frames = 0

    def run(self) -> None:
        ready = False
        while not self.stopped.is_set():
            data = live_state.pop_frame(self.session_id, 1.0)
            if data is None:
                continue
            try:
                if not ready:
                    self.camera.setup()
                    ready = True
                self.camera.feed_bytes(data)
                self.frames += 1
            except Exception:  # a bad frame must not stop the robot
                log.debug("frame rejected", exc_info=True)
            finally:
                del data
