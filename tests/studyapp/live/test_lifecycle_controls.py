"""The status walk tells the worker only what was committed: a rolled-back abort stops nothing."""

from __future__ import annotations

import pytest
from django.db import transaction

from studyapp.journey.sessions import session_start
from studyapp.live import lifecycle
from studyapp.live import state as live_state
from studyapp.models import Session


class Rollback(Exception):
    """Raised inside the transaction to undo it."""


def _running(participant) -> Session:
    return session_start(session=participant.sessions.get())


@pytest.mark.django_db(transaction=True)
@pytest.mark.parametrize("step", ["pause", "abort"])
def test_a_rolled_back_control_never_reaches_the_worker(redis, participant, sent, step):
    session = _running(participant)
    with pytest.raises(Rollback), transaction.atomic():
        if step == "pause":
            lifecycle.session_pause(session_id=session.pk, reason="experimenter", by="tester")
        else:
            lifecycle.session_abort(session_id=session.pk, reason="left", actor="tester")
        assert live_state.pop_controls(session.pk) == []  # not before commit either
        raise Rollback
    session.refresh_from_db()
    assert session.status == Session.Status.RUNNING
    assert live_state.pop_controls(session.pk) == []
    assert live_state.get_state(session.pk).get("paused") in (None, "")


@pytest.mark.django_db(transaction=True)
def test_committed_pause_resume_and_abort_reach_the_worker_in_order(redis, participant, sent):
    session = _running(participant)
    lifecycle.session_pause(session_id=session.pk, reason="experimenter", by="tester")
    assert live_state.get_state(session.pk).get("paused") == "experimenter"
    lifecycle.session_unpause(session_id=session.pk, by="tester")
    lifecycle.session_abort(session_id=session.pk, reason="left", actor="tester")
    assert [c["op"] for c in live_state.pop_controls(session.pk)] == ["pause", "resume", "abort"]
