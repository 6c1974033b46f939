"""A real session's robot waits for the trained Personality Generator and never falls back to the
rule mapping by itself: a failed or absent training makes the session ``interrupted`` with "the
robot is not available" (the page told so), the rule mapping only when asked for. In-process, on
a private var/ with no model; the model itself is exercised in tests/studyapp/infra/test_first_start.py."""

from __future__ import annotations

import threading

import pytest

from cognition.generator import RuleBasedGenerator, store
from studyapp.infra import model_training as mt
from studyapp.live.runner import model_wait
from studyapp.live.runner.config import LiveConfig
from studyapp.live.runner.run import run_live_session
from studyapp.models import Session, SessionEvent
from tests.studyapp.infra.test_model_training import holding_lock

pytestmark = pytest.mark.django_db(transaction=True)

CONFIG = LiveConfig(embodiment="text", viewer=False, heartbeat_s=3600, stale_after_s=5, poll_s=0.02)


@pytest.fixture
def no_model(tmp_path, monkeypatch):
    """This process's var/ has no model (and the training status file lives there)."""
    monkeypatch.setenv("PERSONALAB_VAR_DIR", str(tmp_path))
    monkeypatch.setattr(store, "DEFAULT_MODEL_DIR", tmp_path / "models" / "generator")
    return tmp_path


def _started(participant) -> Session:
    from studyapp.journey.sessions import session_start

    return session_start(session=participant.sessions.get())


def _notices(sent: list) -> list[str]:
    return [m["notice"]["kind"] for _, m in sent if m.get("type") == "session.notice"]


def test_a_failed_training_interrupts_the_session_and_tells_the_page(redis, participant, sent, no_model):
    mt.write_status(mt.TrainingStatus(state="failed", error="OSError: disk full"))
    session = _started(participant)
    outcome = run_live_session(session.pk, config=CONFIG, worker="w-test")
    session.refresh_from_db()
    assert outcome.result == "interrupted"
    assert session.status == Session.Status.INTERRUPTED
    assert session.status_reason.startswith("the robot is not available")
    assert "OSError: disk full" in session.status_reason
    assert not SessionEvent.objects.filter(session=session, kind="start").exists()  # the rules never played
    assert "robot_unavailable" in _notices(sent)


def test_no_model_and_no_training_is_not_silently_the_rule_mapping(redis, participant, sent, no_model):
    session = _started(participant)
    assert run_live_session(session.pk, config=CONFIG, worker="w-test").result == "interrupted"
    session.refresh_from_db()
    assert "not trained and no training is running" in session.status_reason


def test_while_training_the_page_hears_the_robot_is_getting_ready(redis, participant, sent, no_model):
    """A training holds the lock and reports 40 %; the wait gives up at its bound, in words."""
    session = _started(participant)
    with holding_lock(mt.status_path().with_name(mt.LOCK_FILE)):
        mt.write_status(mt.TrainingStatus(state="training", fraction=0.4, eta_s=50.0))
        with pytest.raises(model_wait.RobotUnavailable, match="still training after 1 s"):
            model_wait.robot_generator(session.pk, "w-test", pilot=False, lost=threading.Event(),
                                       config=LiveConfig(heartbeat_s=3600, model_wait_s=1.0, poll_s=0.05))
    ready = [m["notice"] for _, m in sent if m.get("notice", {}).get("kind") == "robot_getting_ready"]
    assert ready and ready[0]["fraction"] == 0.4 and ready[0]["eta_s"] == 50.0


def test_the_rule_mapping_when_asked_for_and_for_pilots(no_model):
    rules = LiveConfig(generator="rules")
    assert isinstance(model_wait.robot_generator(1, "w", config=rules, pilot=False, lost=threading.Event()),
                      RuleBasedGenerator)
    # a pilot keeps the old choice: the model if trained, else the rule mapping (its report names it)
    assert isinstance(model_wait.robot_generator(1, "w", config=CONFIG, pilot=True, lost=threading.Event()),
                      RuleBasedGenerator)
