"""A simulated participant fills in the session's questionnaires through the real services."""

from __future__ import annotations

from questionnaires import selectors as q_selectors
from questionnaires import services as q_services
from questionnaires.instruments import get_instrument
from studyapp.models import Participant, Session
from studyapp.pilot.bot import SimulatedParticipant
from studyapp.pilot.participant_model import answer_instrument, open_impression


def item_ms(bot: SimulatedParticipant) -> int:
    """Time on one item: rushers click through, others read and think."""
    assert bot.style is not None
    if bot.style.rushes:
        return int(bot.rng.uniform(250, 700))
    return int(bot.rng.uniform(1800, 6500))


def answer_questionnaires(*, participant: Participant, session: Session, bot: SimulatedParticipant) -> int:
    """Submit every instrument of the study for this session, as the bot perceived it; returns how many."""
    assert bot.impression is not None and bot.style is not None
    study = participant.study
    scores = bot.rating_targets()
    submitted = 0
    for name in q_selectors.study_instruments(study=study):
        instrument = get_instrument(name)
        if instrument.kind == "text":
            inputs = [q_services.AnswerInput(item.id, open_impression(scores, study.language, bot.rng), item_ms(bot))
                      for item in instrument.items]
        else:
            values = answer_instrument(instrument, scores, bot.style, bot.rng)
            inputs = [q_services.AnswerInput(item_id, value, item_ms(bot)) for item_id, value in values.items()]
        q_services.response_submit(participant=participant, session=session, instrument=name, answers=inputs)
        submitted += 1
    return submitted
