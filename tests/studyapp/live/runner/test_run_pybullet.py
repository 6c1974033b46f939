"""The runner with the real PyBullet arm and its viewer (unpaced): wiring, frames, board rebuild."""

from __future__ import annotations

import threading
import time

import pytest

from studyapp.live import state as live_state
from studyapp.live.runner.config import LiveConfig
from studyapp.live.runner.embodiment import restore_board
from studyapp.live.runner.run import run_live_session
from studyapp.models import Session, SessionEvent

pytestmark = pytest.mark.slow


@pytest.mark.django_db(transaction=True)
def test_pybullet_session_streams_frames_and_stops_on_abort(redis, participant, sent, monkeypatch):
    from robot import viewer as viewer_module
    from studyapp.journey.sessions import session_start

    made: list = []
    real = viewer_module.SessionViewer

    class Spy(real):  # keep a handle on the viewer the runner creates
        def __init__(self, *a, **kw):
            super().__init__(*a, **kw)
            made.append(self)

    monkeypatch.setattr(viewer_module, "SessionViewer", Spy)
    session = session_start(session=participant.sessions.get())
    stop = threading.Event()

    def bot() -> None:
        while not stop.is_set():
            state = live_state.get_state(session.pk)
            if state.get("turn") == "human":
                board = state["board"].replace("/", "")
                live_state.push_move(session.pk, board.index("."))
                time.sleep(1.0)
                live_state.push_control(session.pk, {"op": "abort", "reason": "enough"})
                return
            time.sleep(0.02)

    threading.Thread(target=bot, daemon=True).start()
    config = LiveConfig(embodiment="pybullet", viewer=True, realtime=False, heartbeat_s=3600, poll_s=0.02)
    try:
        outcome = run_live_session(session.pk, config=config, worker="w-pb")
    finally:
        stop.set()
    assert outcome.result == "aborted", outcome
    kinds = list(SessionEvent.objects.filter(session=session).values_list("kind", flat=True))
    assert kinds[0] == "start" and "human_move" in kinds
    start = SessionEvent.objects.get(session=session, kind="start")
    assert start.payload["embodiment"] == "pybullet"
    assert made and made[0].published > 0 and made[0]._frames_seen
    assert Session.objects.get(pk=session.pk).worker == ""
    assert live_state.viewer(session.pk) is None  # the viewer is gone with the session


def test_resume_rebuilds_the_stored_board_in_the_simulation():
    from robot.embodiment import PyBulletEmbodiment

    body = PyBulletEmbodiment(realtime=False)
    body.setup()
    try:
        restore_board(body, {"board": ["R", "B", None, None, "R", None, None, None, None]})
        seen = body.observe_board().cells
        assert seen[0] == "R" and seen[1] == "B" and seen[4] == "R"
        assert sum(c is not None for c in seen) == 3
    finally:
        body.close()
