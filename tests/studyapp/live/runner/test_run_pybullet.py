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
    config = LiveConfig(embodiment="pybullet", viewer=True, realtime=False, heartbeat_s=3600, poll_s=0.02,
                        generator="rules")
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


@pytest.mark.django_db(transaction=True)
def test_a_whole_arm_session_stores_its_paths_and_its_behaviour_is_exported(redis, participant, sent, client,
                                                                            researcher, tmp_path, clicking_bot):
    """Manipulation check from the logs: 20 Hz paths stored, measured, exported and shown."""
    import pandas as pd
    from django.urls import reverse

    from studyapp.data.behaviour import LABELS, session_behaviour
    from studyapp.data.export.rows import ExportOptions
    from studyapp.data.export.writers import export_study
    from studyapp.journey.sessions import session_start

    session = session_start(session=participant.sessions.get())
    stop = threading.Event()
    clicking_bot(session.pk, stop, [])
    config = LiveConfig(embodiment="pybullet", viewer=False, realtime=False, physics_hz=30, memo_board=True,
                        heartbeat_s=3600, poll_s=0.02, generator="rules")
    try:
        assert run_live_session(session.pk, config=config, worker="w-pb").result == "completed"
    finally:
        stop.set()
    paths = [e.payload for e in SessionEvent.objects.filter(session=session, kind="path")]
    placements = [p for p in paths if p["action"].startswith("pick_place")]
    assert placements and all(p["hz"] == 20.0 and {"grasp", "release"} <= set(p["marks"]) for p in placements)
    measures = session_behaviour(session=Session.objects.get(pk=session.pk))
    assert measures["n_paths"] == len(paths) and measures["peak_speed"] > 0 and measures["straightness"] >= 1

    export_study(study=participant.study, out_dir=tmp_path, options=ExportOptions())
    row = pd.read_csv(tmp_path / "behaviour.csv").iloc[0]
    assert row.participant == participant.code and row.embodiment == "pybullet" and row.pole_rule == "weighted"
    assert row.n_paths == len(paths) and row.peak_speed == pytest.approx(measures["peak_speed"], abs=1e-4)
    assert "behaviour.csv" in set(pd.read_csv(tmp_path / "codebook.csv").file)

    client.force_login(researcher)
    page = client.get(reverse("dashboard:monitor_session", args=[session.pk])).content.decode()
    assert LABELS["peak_speed"] in page and LABELS["straightness"] in page
