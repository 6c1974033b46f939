"""One pilot game: the real Dispatcher, planner, generator and (headless) arm, with a bot as the human.

The same edges as a live session (``live.runner``), except that the human and the camera are a
``SimulatedParticipant`` and time is simulated, so a paper-sized pilot runs in minutes; events are
stored through the same ``EventSink`` as live sessions, so exports and reports cannot tell the
difference except by the participant's ``pilot`` flag.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from cognition.assembly import DispatcherEdges, build_dispatcher
from cognition.clock import SimClock
from cognition.events import Event
from cognition.personality import Personality
from cognition.play import reproducible_engine
from studyapp.live import lifecycle
from studyapp.live.runner.config import LiveConfig
from studyapp.live.runner.edges import EventSink, build_embodiment, build_sentences, shared_generator, start_payload
from studyapp.live.selectors import carried_memory
from studyapp.models import Session
from studyapp.pilot.bot import SimulatedParticipant

#: pilots step the arm's physics at 30 Hz (the same trajectories, coarser steps; blocks held by the
#: grasp still step at 120 Hz): ~6x fewer steps than a live session, same board outcomes
PILOT_PHYSICS_HZ = 30.0


@dataclass(frozen=True)
class GameResult:
    """What the pilot reports per game."""

    board: str
    valid: bool
    events: int
    sim_seconds: float
    timings: dict[str, float] = field(default_factory=dict)  # the arm's seconds by part (physics, planning, camera)


class _BotSink(EventSink):
    """Store every event, and let the bot see it as a participant would."""

    def __init__(self, session: Session, clock: SimClock, bot: SimulatedParticipant) -> None:
        super().__init__(session.pk, session.attempt, clock)
        self.bot = bot

    def __call__(self, event: Event) -> None:
        super().__call__(event)
        self.bot.on_event(event.to_dict())


def play_pilot_game(*, session: Session, bot: SimulatedParticipant, config: LiveConfig | None = None) -> GameResult:
    """Play a running session to its end with the bot; the session then waits for its questionnaire."""
    # Headless and as fast as the machine allows: nobody watches a pilot, time is simulated.
    config = config or dataclasses.replace(LiveConfig.from_env(), viewer=False, realtime=False,
                                           physics_hz=PILOT_PHYSICS_HZ, memo_board=True)
    session = Session.objects.select_related("participant__study", "participant__condition", "personality").get(
        pk=session.pk)
    study, condition = session.participant.study, session.participant.condition
    personality = Personality.parse(session.personality.as_text)
    verbal, seed = bool(condition.verbal), int(session.seed)
    clock = SimClock()
    bot.advance = clock.advance
    bot.new_session()
    sink = _BotSink(session, clock, bot)
    embodiment, name = build_embodiment(config, seed, None)
    if hasattr(embodiment, "clock"):
        embodiment.clock = clock
    edges = DispatcherEdges(embodiment=embodiment, human=bot, perception=bot, generator=shared_generator(),
                            sentences=build_sentences(verbal, seed, sink.llm_failure), clock=clock, emit=sink,
                            language=study.language)
    episodic, memory_from = carried_memory(session=session)
    dispatcher = build_dispatcher(personality, verbal=verbal, seed=seed, edges=edges,
                                  engine=reproducible_engine(config.planner), pole_rule=study.pole_rule,
                                  episodic=episodic, self_correction=study.self_correction,
                                  dominance_rule=study.dominance_rule)
    try:
        embodiment.setup()
        embodiment.reset(seed)
        dispatcher.start()
        assert dispatcher.comfort is not None
        sink.session_event("start", start_payload(session=session, personality=personality, verbal=verbal,
                                                  prospection=dispatcher.prospection, comfort=dispatcher.comfort,
                                                  resumed=False, embodiment=name, memory_from=memory_from))
        end = dispatcher.run()
    finally:
        embodiment.close()
    lifecycle.session_game_over(session_id=session.pk, t=clock(), episodic_end=dispatcher.episodic.to_dict())
    return GameResult(board=end.board, valid=end.valid, events=sink.count, sim_seconds=clock(),
                      timings=dict(getattr(embodiment, "timings", {})))
