"""A small study collected through the real services, shared by the report, coding and data tests."""

from __future__ import annotations

import random

from questionnaires import services as q
from questionnaires.instruments import get_instrument
from studyapp.design import services
from studyapp.journey import consent as participant_services
from studyapp.journey.sessions import session_start
from studyapp.live import lifecycle as live_services
from studyapp.models import Participant, Study

OPEN_TEXTS = ("The robot was slow and precise.", "It was fast, friendly and chatty.",
              "A bit distracted but kind.", "<script>alert('x')</script> weird robot")


def complete_session(participant: Participant, session, rng: random.Random, *, attention: int = 5,
                     text: str | None = None) -> None:
    """Play (start, finish) and answer one session through the services a participant uses."""
    session_start(session=session)
    live_services.session_finish_game(session=session)
    bfi = get_instrument("bfi10")
    answers = [q.AnswerInput(item.id, attention if item.is_attention else rng.randint(1, 5), 1500 + rng.randint(0, 500))
               for item in bfi.items]
    q.response_submit(participant=participant, session=session, instrument="bfi10", answers=answers)
    q.response_submit(participant=participant, session=session, instrument="open_impression",
                      answers=[q.AnswerInput("open_impression", text or rng.choice(OPEN_TEXTS), 900)])


def collect(study: Study, *, participants: int = 6, pilots: int = 1, seed: int = 3,
            fail_attention: tuple[tuple[str, int], ...] = (("P002", 2),)) -> Study:
    """Enroll, consent and complete every session; the listed (code, index) fail the attention check."""
    rng = random.Random(seed)
    people = [services.participant_enroll(study=study) for _ in range(participants)]
    people += [services.participant_enroll(study=study, pilot=True) for _ in range(pilots)]
    n = 0
    for p in people:
        p = participant_services.participant_consent(participant=p)
        for s in p.sessions.order_by("index"):
            attention = 3 if (p.code, s.index) in fail_attention else 5
            complete_session(p, s, rng, attention=attention, text=OPEN_TEXTS[n % len(OPEN_TEXTS)])
            n += 1
    return study
