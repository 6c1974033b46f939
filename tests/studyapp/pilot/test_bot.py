"""The simulated participant plays legal moves (mostly), reacts, and answers through the services."""

from __future__ import annotations

import random

import pytest

from cognition.embodiment import BoardObservation
from questionnaires import services as q
from questionnaires.errors import QuestionnaireError
from questionnaires.models import Response
from studyapp.design import services
from studyapp.journey import consent as participant_services
from studyapp.journey.sessions import session_start
from studyapp.live import lifecycle as live_services
from studyapp.models import Session
from studyapp.pilot.answers import answer_questionnaires
from studyapp.pilot.bot import BotProfile, SimulatedParticipant


def test_moves_are_legal_except_at_the_error_rate_and_time_advances():
    now = [0.0]
    bot = SimulatedParticipant(random.Random(1), profile=BotProfile(error_rate=0.25),
                               advance=lambda dt: now.__setitem__(0, now[0] + dt))
    board = BoardObservation(cells=("R",) + (None,) * 8)
    cells = [bot.wait_move(board) for _ in range(400)]
    wrong = sum(c in (2, 4, 6, 8) for c in cells)  # with red in a corner, blue belongs on the edges
    assert all(c != 0 for c in cells)
    assert 0.1 < wrong / 400 < 0.4 and bot.errors == wrong
    assert now[0] == pytest.approx(sum(bot.think_times)) and min(bot.think_times) >= 1.5


def test_reacts_to_what_it_sees_and_reports_as_bot():
    bot = SimulatedParticipant(random.Random(2))
    changed = [bot.on_event({"kind": "action", "action": "provocative_question", "params": {}}) for _ in range(50)]
    assert any(changed) and bot.current().source == "bot"
    assert bot.impression.scores()["agreeableness"] < 3


@pytest.mark.django_db
def test_answers_every_instrument_and_completes_the_session(paper_study):
    p = services.participant_enroll(study=paper_study, pilot=True)
    participant_services.participant_consent(participant=p)
    session = p.sessions.get(index=1)
    session_start(session=session)
    live_services.session_finish_game(session=session)
    bot = SimulatedParticipant(random.Random(3))
    for _ in range(5):
        bot.on_event({"kind": "action", "action": "tell_joke", "params": {}})
    assert answer_questionnaires(participant=p, session=session, bot=bot) == 2
    session.refresh_from_db()
    assert session.status == Session.Status.COMPLETED
    bfi = Response.objects.get(session=session, instrument="bfi10")
    assert bfi.scores["extraversion"] >= 1 and bfi.answers.count() == 11


@pytest.mark.django_db
def test_an_invalid_bot_submission_fails(paper_study):
    p = services.participant_enroll(study=paper_study, pilot=True)
    participant_services.participant_consent(participant=p)
    session = p.sessions.get(index=1)
    session_start(session=session)
    live_services.session_finish_game(session=session)
    with pytest.raises(QuestionnaireError):
        q.response_submit(participant=p, session=session, instrument="bfi10",
                          answers=[q.AnswerInput("bfi10_1", 9)])
    assert not Response.objects.filter(status="submitted").exists()
