"""The human-move queue: clicks through Redis, pre-checks, reminders, the visible timeout pause."""

from __future__ import annotations

import pytest

from cognition.embodiment import BoardObservation
from studyapp.live import inputs as live_inputs
from studyapp.live import lifecycle as live_services
from studyapp.live import record
from studyapp.live import state as live_state
from studyapp.live.runner.config import SessionStopped
from studyapp.live.runner.controls import Controls
from studyapp.live.runner.human import RedisHumanPlayer
from studyapp.models import Session, SessionEvent


class FakeWizard:
    def release(self): ...

    def set(self, emotion, attention): ...


def _controls(session_id: int, emitted: list) -> Controls:
    return Controls(session_id, wizard=FakeWizard(), bot=None, emit=lambda k, p: emitted.append((k, p)), poll_s=0.01)


def _running(participant) -> Session:
    session = participant.sessions.get()
    session.status = Session.Status.RUNNING
    session.save()
    return session


def test_moves_round_trip_through_redis(redis):
    live_state.push_move(7, 4)
    live_state.push_move(7, 2)
    assert live_state.pop_move(7, 0.1) == 4
    assert live_state.pop_move(7, 0.1) == 2
    assert live_state.pop_move(7, 0.05) is None


def test_frames_are_capped_and_controls_drained(redis):
    for i in range(10):
        live_state.push_frame(3, bytes([i]))
    assert redis.llen(live_state.key(3, "frames")) == live_state.FRAMES_KEPT
    assert live_state.pop_frame(3, 0.1) == bytes([9])  # the newest; the stale ones are dropped
    assert live_state.pop_frame(3, 0.05) is None
    live_state.push_control(3, {"op": "pause"})
    live_state.push_control(3, {"op": "resume"})
    assert [c["op"] for c in live_state.pop_controls(3)] == ["pause", "resume"]
    assert live_state.pop_controls(3) == []


@pytest.mark.django_db
def test_submit_refuses_what_cannot_be_a_move(redis, participant, sent):
    session = participant.sessions.get()
    assert live_inputs.human_move_submit(session=session, cell=3).message == live_inputs.MOVE_NOT_RUNNING
    session = _running(participant)
    assert live_inputs.human_move_submit(session=session, cell=9).message == live_inputs.MOVE_BAD_CELL
    assert live_inputs.human_move_submit(session=session, cell=True).message == live_inputs.MOVE_BAD_CELL
    assert live_inputs.human_move_submit(session=session, cell=3).message == live_inputs.MOVE_NOT_YOUR_TURN
    live_state.set_state(session.pk, turn="human", board="R../.../...")
    assert live_inputs.human_move_submit(session=session, cell=0).message == live_inputs.MOVE_CELL_TAKEN
    assert live_inputs.human_move_submit(session=session, cell=4).accepted
    # a double click (or a second tab) cannot queue a second move for the same turn
    assert live_inputs.human_move_submit(session=session, cell=5).message == live_inputs.MOVE_NOT_YOUR_TURN
    assert live_state.pop_move(session.pk, 0.1) == 4
    assert live_state.pop_move(session.pk, 0.05) is None


@pytest.mark.django_db
def test_player_refuses_taken_cells_and_returns_a_free_one(redis, participant, sent):
    session = _running(participant)
    emitted: list = []
    notices: list = []
    clicks = iter([None, 0, 11, 5])
    player = RedisHumanPlayer(session.pk, emit=lambda k, p: emitted.append((k, p)),
                              controls=_controls(session.pk, emitted),
                              reminder_s=60, timeout_s=600, poll_s=0.01, notice=notices.append,
                              pop=lambda timeout: next(clicks))
    board = BoardObservation(cells=("R",) + (None,) * 8)
    assert player.wait_move(board) == 5
    assert emitted[0] == ("turn", {"turn": "human", "board": "R../.../..."})
    assert [n["message"] for n in notices] == [live_inputs.MOVE_CELL_TAKEN, live_inputs.MOVE_BAD_CELL]
    assert live_state.get_state(session.pk)["turn"] == "robot"


@pytest.mark.django_db(transaction=True)
def test_reminder_then_timeout_pauses_visibly_and_a_click_resumes(redis, participant, sent):
    session = _running(participant)
    emitted: list = []
    state = {"n": 0}

    def pop(timeout):
        state["n"] += 1
        if state["n"] == 30:
            assert Session.objects.get(pk=session.pk).status == Session.Status.PAUSED
            return 2
        return None

    player = RedisHumanPlayer(session.pk, emit=lambda k, p: emitted.append((k, p)),
                              controls=_controls(session.pk, emitted),
                              reminder_s=0.0, timeout_s=0.0, poll_s=0.01, notice=lambda n: None, pop=pop)
    assert player.wait_move(BoardObservation.empty()) == 2
    assert [k for k, _ in emitted] == ["turn", "reminder"]
    statuses = list(SessionEvent.objects.filter(session=session, kind="status").values_list("payload", flat=True))
    assert [s["status"] for s in statuses] == ["paused", "running"]
    assert statuses[0]["reason"] == live_services.PAUSED_BY_TIMEOUT
    assert Session.objects.get(pk=session.pk).status == Session.Status.RUNNING


@pytest.mark.django_db(transaction=True)
def test_abort_while_waiting_stops_the_player(redis, participant, sent):
    from django.contrib.auth.models import User

    researcher = User.objects.create_user("rita")
    session = _running(participant)
    live_services.session_abort(session_id=session.pk, reason="participant left", actor=researcher)
    player = RedisHumanPlayer(session.pk, emit=lambda k, p: None, controls=_controls(session.pk, []),
                              reminder_s=60, timeout_s=600, poll_s=0.01, notice=lambda n: None,
                              pop=lambda timeout: None)
    with pytest.raises(SessionStopped):
        player.wait_move(BoardObservation.empty())


@pytest.mark.django_db(transaction=True)
def test_events_are_numbered_and_sent_only_after_commit(redis, participant, sent):
    from django.db import transaction

    session = participant.sessions.get()
    with transaction.atomic():
        record.event_record(session_id=session.pk, kind="reminder", payload={"waited_s": 1.0}, t=1.0)
        record.event_record(session_id=session.pk, kind="reminder", payload={"waited_s": 2.0}, t=2.0)
        assert sent == []  # nothing leaves before the rows are committed
    assert [m["event"]["seq"] for _, m in sent] == [1, 2]
    assert sent[0][0] == ("session." + str(session.pk),)


@pytest.mark.django_db(transaction=True)
def test_stale_heartbeat_marks_interrupted_then_restart_and_resume(redis, participant, sent, monkeypatch):
    from datetime import timedelta

    from django.contrib.auth.models import User
    from django.utils import timezone

    from studyapp import tasks

    wizard = User.objects.create_user("walter")
    queued: list[int] = []
    monkeypatch.setattr(tasks.run_session, "apply_async", lambda args, **kw: queued.append(args[0]))
    session = _running(participant)
    claimed = live_services.session_claim(session_id=session.pk, worker="w1", stale_after_s=30)
    assert claimed is not None
    assert live_services.session_claim(session_id=session.pk, worker="w2", stale_after_s=30) is None  # held
    assert live_services.sessions_check_interrupted(stale_after_s=30) == []
    Session.objects.filter(pk=session.pk).update(heartbeat_at=timezone.now() - timedelta(seconds=60))
    assert live_services.sessions_check_interrupted(stale_after_s=30) == [session.pk]
    session.refresh_from_db()
    assert session.status == Session.Status.INTERRUPTED and session.worker == ""
    with pytest.raises(Exception) as err:
        live_services.session_resume(session_id=session.pk, actor=wizard)
    assert "no stored board" in str(err.value)
    old_seed = session.seed
    live_services.session_restart(session_id=session.pk, actor=wizard)
    session.refresh_from_db()
    assert (session.status, session.attempt) == (Session.Status.RUNNING, 2) and session.seed != old_seed
    assert queued == [session.pk]


def test_viewer_address_round_trips_through_redis(redis):
    """The worker records host:port of the session's viser server; the proxy reads it back."""
    live_state.set_viewer(7, "worker-2.lab", 40123)
    assert live_state.viewer(7) == ("worker-2.lab", 40123)
    live_state.clear(7)
    assert live_state.viewer(7) is None
