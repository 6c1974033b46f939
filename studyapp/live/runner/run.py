"""Run one live session in a worker: build its parts, play the game, tear down.

``run_live_session(session_id)`` is the service ``tasks.run_session`` calls. It claims the
session (so a redelivered task is a no-op), builds the Dispatcher (``cognition.assembly``) with the
session's personality, condition and seed, the Personality Generator, the memories stored with
the session, an embodiment (the PyBullet arm with its viser viewer, or the text board), a human
player that waits for the participant's clicks through Redis, and a perception that reads the
browser's webcam frames under the wizard's override. Every event is stored and sent to the
session's group after commit (``live.record``). After every step the dispatcher's snapshot is
stored, so an interrupted session resumes from the last consistent board. A heartbeat thread
proves the worker is alive; a killed worker stops beating and ``tasks.check_interrupted`` marks
the session interrupted.
"""

from __future__ import annotations

import dataclasses
import logging
import threading
from dataclasses import dataclass
from typing import Any

from cognition.assembly import DispatcherEdges, build_dispatcher
from cognition.clock import WallClock
from cognition.dispatcher import Dispatcher, DispatcherError
from cognition.embodiment import BoardObservation
from cognition.parameters import ParameterGenerator
from cognition.perception.user import CameraPerception, StatePerception, WizardPerception
from cognition.personality import Personality
from studyapp.infra.config import viewer_address
from studyapp.live import bus as events_bus
from studyapp.live import lifecycle
from studyapp.live import selectors as live_selectors
from studyapp.live import state as live_state
from studyapp.live.runner.config import ERR_LOST, LiveConfig, SessionStopped
from studyapp.live.runner.controls import Controls
from studyapp.live.runner.edges import EventSink, build_embodiment, build_sentences, start_payload
from studyapp.live.runner.embodiment import LiveEmbodiment, restore_board
from studyapp.live.runner.human import RedisHumanPlayer
from studyapp.live.runner.model_wait import RobotUnavailable, robot_generator
from studyapp.live.runner.threads import FrameFeeder, Heartbeat
from studyapp.models import Session

log = logging.getLogger(__name__)


@dataclass
class RunOutcome:
    """What happened, for the task's return value and the logs."""

    session_id: int
    result: str          # skipped | completed | aborted | interrupted | lost
    detail: str = ""
    events: int = 0


@dataclass
class LiveRun:
    """Everything one session's run holds, built before the game and released after it."""

    session: Session
    config: LiveConfig
    worker: str
    personality: Personality
    sink: EventSink
    clock: WallClock
    viewer: Any
    inner: Any
    embodiment_name: str
    embodiment: LiveEmbodiment
    camera: CameraPerception | None
    edges: DispatcherEdges
    controls: Controls
    heartbeat: Heartbeat
    feeder: FrameFeeder | None

    @property
    def snapshot(self) -> dict[str, Any] | None:
        """The last consistent state stored with the session (a resume starts from it)."""
        return (self.session.memory or {}).get("snapshot")

    def show_board(self, board: BoardObservation) -> None:
        """The board as it now is: live state (click pre-checks), participant page, 3D view."""
        live_state.set_state(self.session.pk, board=board.as_text())
        events_bus.publish_notice(self.session.pk, {"kind": "board", "board": board.as_text()})
        if self.viewer is not None:
            self.viewer.show_board(board)


def run_live_session(session_id: int, *, config: LiveConfig | None = None,
                     worker: str | None = None) -> RunOutcome:
    """Play the session to its end (or until it is stopped); idempotent per delivery."""
    config = config or LiveConfig.from_env()
    worker = worker or lifecycle.worker_name()
    session = lifecycle.session_claim(session_id=session_id, worker=worker, stale_after_s=config.stale_after_s)
    if session is None:
        return RunOutcome(session_id, "skipped", "not running or held by a live worker")
    try:
        generator = robot_generator(session.pk, worker, config=config, pilot=session.participant.pilot,
                                    lost=threading.Event())
    except RobotUnavailable as exc:
        lifecycle.session_interrupt(session_id=session.pk, reason=str(exc), worker=worker)
        return RunOutcome(session_id, "interrupted", str(exc))
    if generator is None:
        return RunOutcome(session_id, "lost", "the session stopped while the robot was getting ready")
    run = _build(session, config, worker, generator)
    try:
        outcome = _play(run)
    finally:
        _tear_down(run)
    outcome.events = run.sink.count
    return outcome


def _start_viewer(session: Session, config: LiveConfig) -> Any:
    """The session's viser 3D view, advertised for the web server's proxy; None if it cannot start."""
    if not config.viewer:
        return None
    try:
        from robot.viewer import SessionViewer  # the worker needs robot/; the web server never imports it

        where = viewer_address()
        viewer = SessionViewer(host=where.bind)
        live_state.set_viewer(session.pk, where.advertise, viewer.start())
        return viewer
    except Exception:
        log.exception("viewer could not start; the session runs without 3D view")
        return None


def _build(claimed: Session, config: LiveConfig, worker: str, generator: ParameterGenerator) -> LiveRun:
    """Every part of the run, from the session's row: nothing is started yet."""
    session = Session.objects.select_related("participant__study", "participant__condition",
                                             "personality").get(pk=claimed.pk)
    study, pilot = session.participant.study, session.participant.pilot
    verbal, seed = bool(session.participant.condition.verbal), int(session.seed)
    if pilot:  # simulated participants: headless and as fast as the CPU allows
        config = dataclasses.replace(config, viewer=False, realtime=False)
    clock = WallClock()
    sink = EventSink(session.pk, session.attempt, clock)
    viewer = _start_viewer(session, config)
    inner, name = build_embodiment(config, seed, viewer)
    embodiment = LiveEmbodiment(inner, emit=sink.session_event, language=study.language,
                                pace=config.text_pace if name == "text" else 0.0,
                                voice_time=name == "pybullet" and config.realtime)
    bot = StatePerception(source="bot") if pilot else None
    camera = CameraPerception() if study.webcam else None
    wizard = WizardPerception(base=camera or bot)
    lost = threading.Event()
    controls = Controls(session.pk, wizard=wizard, bot=bot, emit=sink.session_event, poll_s=config.poll_s, lost=lost)
    human = RedisHumanPlayer(session.pk, emit=sink.session_event, controls=controls,
                             reminder_s=float(study.human_turn_reminder_s),
                             timeout_s=float(study.human_turn_timeout_s), poll_s=config.poll_s)
    edges = DispatcherEdges(embodiment=embodiment, human=human, perception=wizard, generator=generator,
                            clock=clock, emit=sink, sentences=build_sentences(verbal, seed, sink.llm_failure),
                            language=study.language)
    run = LiveRun(session=session, config=config, worker=worker, personality=Personality.parse(
        session.personality.as_text), sink=sink, clock=clock, viewer=viewer, inner=inner, embodiment_name=name,
        embodiment=embodiment, camera=camera, edges=edges, controls=controls,
        heartbeat=Heartbeat(session.pk, worker, config.heartbeat_s, lost,
                            viewer=(viewer_address().advertise, viewer.port) if viewer and viewer.port else None),
        feeder=FrameFeeder(session.pk, camera) if camera is not None else None)
    embodiment.on_board = run.show_board
    return run


def _start(run: LiveRun) -> Dispatcher:
    """Set the scene (the stored board when resuming), start the threads and record ``start``."""
    session, snapshot = run.session, run.snapshot
    seed, verbal = int(session.seed), bool(session.participant.condition.verbal)
    run.embodiment.setup()
    run.embodiment.reset(seed)
    episodic, memory_from = (None, None) if snapshot else live_selectors.carried_memory(session=session)
    dispatcher = build_dispatcher(run.personality, verbal=verbal, seed=seed, engine=run.config.planner,
                                  edges=run.edges, snapshot=snapshot,
                                  pole_rule=session.participant.study.pole_rule, episodic=episodic,
                                  self_correction=session.participant.study.self_correction,
                                  dominance_rule=session.participant.study.dominance_rule)
    if snapshot:
        restore_board(run.inner, snapshot)
    run.heartbeat.start()
    if run.feeder is not None:
        run.feeder.start()
    dispatcher.start()
    assert dispatcher.comfort is not None
    run.show_board(run.embodiment.observe_board())
    live_state.set_state(session.pk, turn="robot", paused="")
    run.sink.session_event("start", start_payload(
        session=session, personality=run.personality, verbal=verbal, prospection=dispatcher.prospection,
        comfort=dispatcher.comfort, resumed=bool(snapshot), embodiment=run.embodiment_name,
        memory_from=memory_from, generator=run.edges.generator))
    return dispatcher


def _play(run: LiveRun) -> RunOutcome:
    """Step the game to its end; every way it can stop leaves the session in a definite state."""
    pk, worker = run.session.pk, run.worker
    try:
        dispatcher = _start(run)
        while True:
            run.controls.gate()
            more = dispatcher.step()
            if dispatcher.comfort is not None and not dispatcher.finished:
                lifecycle.session_store_snapshot(session_id=pk, worker=worker, snapshot=dispatcher.snapshot())
            if not more:
                break
        end = dispatcher.end_event
        lifecycle.session_game_over(session_id=pk, t=run.clock(), episodic_end=dispatcher.episodic.to_dict())
        return RunOutcome(pk, "completed", end.board if end else "")
    except SessionStopped as stop:
        return RunOutcome(pk, "lost" if str(stop) == ERR_LOST else "aborted", str(stop))
    except DispatcherError as exc:
        lifecycle.session_interrupt(session_id=pk, reason=f"the game failed: {exc}", worker=worker)
        return RunOutcome(pk, "interrupted", str(exc))
    except BaseException as exc:  # time limits, shutdown: leave it interrupted, never half-running
        lifecycle.session_interrupt(session_id=pk, reason=f"worker stopped: {type(exc).__name__}", worker=worker)
        if not isinstance(exc, Exception):
            raise
        return RunOutcome(pk, "interrupted", repr(exc))


def _tear_down(run: LiveRun) -> None:
    """Stop the threads and the viewer, close the arm, let the session go and clear its live state."""
    run.heartbeat.stopped.set()
    if run.feeder is not None:
        run.feeder.stopped.set()
    if run.viewer is not None:
        run.viewer.stop()
    try:
        run.embodiment.close()
    except Exception:
        log.exception("embodiment close failed")
    lifecycle.session_release(session_id=run.session.pk, worker=run.worker)
    live_state.clear(run.session.pk)
