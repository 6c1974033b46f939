"""Run one live session in a worker: wire the cognition Dispatcher to the robot and the browser.

``run_live_session(session_id)`` is the service ``tasks.run_session`` calls. It claims the
session (so a redelivered task is a no-op), builds the Dispatcher with the session's
personality, condition and seed, the Personality Generator, Prospection, the memories stored
with the session, an embodiment (the PyBullet arm with its viser viewer, or the text board),
a human player that waits for the participant's clicks through Redis, and a perception that
reads the browser's webcam frames under the wizard's override. Every event is stored and sent
to the session's group after commit (``live_services.event_record``). After every step the
dispatcher's snapshot is stored, so an interrupted session resumes from the last consistent
board. A heartbeat thread proves the worker is alive; a killed worker stops beating and
``tasks.check_interrupted`` marks the session interrupted.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
import random
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cognition.actions import Action
from cognition.clock import WallClock
from cognition.embodiment import BoardObservation, Cell, Colour, MotionResult
from cognition.events import EndEvent, Event
from cognition.parameters import BehaviourParameters, ParameterGenerator
from cognition.personality import Personality
from studyapp import event_schema, live_services, live_state
from studyapp.models import Session

log = logging.getLogger(__name__)

ERR_LOST = "another worker took over this session"
ERR_ABORTED = "the experimenter aborted the session: {reason}"

_GENERATOR: ParameterGenerator | None = None


@dataclass(frozen=True)
class LiveConfig:
    """Deployment knobs of live sessions (environment, so tests and benches can change them)."""

    embodiment: str = "pybullet"      # pybullet | text
    viewer: bool = True
    planner: str = "kairos"
    heartbeat_s: float = 5.0
    stale_after_s: float = 30.0
    poll_s: float = 0.25
    text_pace: float = 0.0            # text embodiment: wall seconds per simulated second
    realtime: bool = True             # pybullet: pace the arm to the wall clock
    physics_hz: float = 240.0         # pybullet: physics rate (pilots: a coarse divisor of 240)
    memo_board: bool = False          # pybullet: re-render the board only if the scene changed

    @classmethod
    def from_env(cls) -> LiveConfig:
        """Read PERSONALAB_EMBODIMENT, _VIEWER, _PLANNER, _HEARTBEAT_S, _STALE_S, _TEXT_PACE, _REALTIME."""
        env = os.environ
        return cls(
            embodiment=env.get("PERSONALAB_EMBODIMENT", "pybullet"),
            viewer=env.get("PERSONALAB_VIEWER", "1") != "0",
            planner=env.get("PERSONALAB_PLANNER", "kairos"),
            heartbeat_s=float(env.get("PERSONALAB_HEARTBEAT_S", "5")),
            stale_after_s=float(env.get("PERSONALAB_STALE_S", "30")),
            text_pace=float(env.get("PERSONALAB_TEXT_PACE", "0")),
            realtime=env.get("PERSONALAB_REALTIME", "1") != "0",
        )


class SessionStopped(Exception):  # noqa: N818 - a control-flow signal, not an error
    """The session must stop now (aborted, taken over); the runner unwinds without failing."""


def stream(seed: int, name: str) -> random.Random:
    """The same per-component random streams as ``cognition.play``: same seed, same game."""
    return random.Random(f"{seed}:{name}")


def shared_generator() -> ParameterGenerator:
    """One Personality Generator per worker process: loading the model is the slow part."""
    global _GENERATOR
    if _GENERATOR is None:
        from cognition.generator import default_generator

        _GENERATOR = default_generator()
    return _GENERATOR


# --- the control channel -----------------------------------------------------------------------
@dataclass
class Controls:
    """Applies experimenter commands between steps and while waiting; blocks while paused."""

    session_id: int
    wizard: Any
    bot: Any
    emit: Callable[[str, dict[str, Any]], None]
    poll_s: float = 0.25
    lost: threading.Event = field(default_factory=threading.Event)
    _paused: bool = False

    def apply(self) -> None:
        """Handle waiting commands; raise SessionStopped on abort or loss of the session."""
        if self.lost.is_set():
            raise SessionStopped(ERR_LOST)
        for command in live_state.pop_controls(self.session_id):
            op = command.get("op")
            if op == "abort":
                raise SessionStopped(ERR_ABORTED.format(reason=command.get("reason", "")))
            if op == "pause":
                self._paused = True
            elif op == "resume":
                self._paused = False
            elif op == "wizard":
                emotion, attention = command.get("emotion"), command.get("attention")
                if emotion is None and attention is None:
                    self.wizard.release()
                else:
                    current = self.wizard.current()
                    self.wizard.set(emotion or current.emotion, attention or current.attention)
                self.emit("wizard", {"emotion": emotion, "attention": attention,
                                     "by": str(command.get("by", ""))})
            elif op == "bot_state" and self.bot is not None:
                self.bot.push(command.get("emotion", "neutral"), command.get("attention", "attentive"))

    def status(self) -> str | None:
        return Session.objects.filter(pk=self.session_id).values_list("status", flat=True).first()

    def gate(self, *, allow_timeout_pause: bool = False) -> None:
        """Between steps: apply commands, then wait here while an experimenter pause lasts."""
        self.apply()
        status = self.status()
        if status == Session.Status.ABORTED:
            raise SessionStopped(ERR_ABORTED.format(reason="aborted"))
        if status not in live_services.RUNNING_STATUSES:
            raise SessionStopped(f"session is {status}")
        while status == Session.Status.PAUSED and not allow_timeout_pause:
            time.sleep(self.poll_s)
            self.apply()
            status = self.status()
            if status == Session.Status.ABORTED or status not in live_services.RUNNING_STATUSES:
                raise SessionStopped(ERR_ABORTED.format(reason="aborted"))


# --- the participant as a HumanPlayer ----------------------------------------------------------
class RedisHumanPlayer:
    """Waits for the participant's click (BLPOP on the session's move list).

    After ``reminder_s`` a reminder event nudges the participant; after ``timeout_s`` the
    session pauses visibly (status paused, reason timeout) and keeps waiting: a later click
    resumes it. Clicks on occupied or non-existent cells are refused with a message and the
    wait goes on: the robot's perception of the board is the source of truth.
    """

    def __init__(self, session_id: int, *, emit: Callable[[str, dict[str, Any]], None],
                 controls: Controls, reminder_s: float, timeout_s: float, poll_s: float = 0.25,
                 notice: Callable[[dict[str, Any]], None] | None = None,
                 pop: Callable[[float], int | None] | None = None) -> None:
        self.session_id = session_id
        self.emit = emit
        self.controls = controls
        self.reminder_s = reminder_s
        self.timeout_s = timeout_s
        self.poll_s = poll_s
        self._notice = notice or (lambda n: live_services.events_bus.publish_notice(session_id, n))
        self._pop = pop or (lambda timeout: live_state.pop_move(session_id, timeout))

    def wait_move(self, board: BoardObservation) -> Cell:
        """Block until a possible click arrives; reminders and the timeout pause on the way."""
        text = board.as_text()
        live_state.clear_moves(self.session_id)
        live_state.release_turn(self.session_id)
        live_state.set_state(self.session_id, turn="human", board=text)
        self.emit("turn", {"turn": "human", "board": text})
        start = time.monotonic()
        reminded = paused = False
        try:
            while True:
                self.controls.gate(allow_timeout_pause=paused)
                cell = self._pop(self.poll_s)
                waited = time.monotonic() - start
                if cell is None:
                    if not reminded and waited >= self.reminder_s:
                        reminded = True
                        self.emit("reminder", {"waited_s": round(waited, 1)})
                    if not paused and waited >= self.timeout_s:
                        paused = True
                        live_services.session_pause(session_id=self.session_id,
                                                    reason=live_services.PAUSED_BY_TIMEOUT)
                    continue
                if not 0 <= cell <= 8:
                    live_state.release_turn(self.session_id)
                    self._notice({"kind": "move_refused", "cell": cell, "message": live_services.MOVE_BAD_CELL})
                    continue
                if board.cells[cell] is not None:
                    live_state.release_turn(self.session_id)
                    self._notice({"kind": "move_refused", "cell": cell,
                                  "message": live_services.MOVE_CELL_TAKEN})
                    continue
                if paused:
                    live_services.session_unpause(session_id=self.session_id, reason="participant moved",
                                                  by="participant")
                return cell
        finally:
            live_state.set_state(self.session_id, turn="robot")


# --- the embodiment as seen by the browser -----------------------------------------------------
class LiveEmbodiment:
    """Wraps the real embodiment: speech and sounds go to the browser as events; the board
    goes to the live state (click pre-checks) and the viewer."""

    def __init__(self, inner: Any, *, emit: Callable[[str, dict[str, Any]], None], language: str,
                 on_board: Callable[[BoardObservation], None] | None = None, pace: float = 0.0,
                 voice_time: bool = False) -> None:
        self.inner = inner
        self.emit = emit
        self.language = language
        self.on_board = on_board
        self.pace = pace
        self.voice_time = voice_time

    def setup(self) -> None:
        self.inner.setup()

    def reset(self, seed: int) -> None:
        self.inner.reset(seed)

    def close(self) -> None:
        self.inner.close()

    def _resync(self) -> None:
        """The participant's thinking time is not simulated: re-anchor a wall-paced simulation
        so the next motion plays at real speed instead of catching up at full speed."""
        resync = getattr(self.inner, "resync_realtime", None)
        if callable(resync):
            resync()
        elif getattr(self.inner, "realtime", False) and hasattr(self.inner, "_wall0"):
            self.inner._wall0 = time.perf_counter() - float(self.inner._t)

    def perform(self, action: Action, params: BehaviourParameters, *, cell: Cell | None = None,
                colour: Colour = "R", correct: Cell | None = None) -> MotionResult:
        self._resync()
        result = self.inner.perform(action, params, cell=cell, colour=colour, correct=correct)
        if self.pace > 0:
            time.sleep(min(10.0, result.duration_s * self.pace))
        self._board_changed()
        return result

    def say(self, sentence: str, params: BehaviourParameters) -> None:
        from cognition.speech.voice import utterance

        spoken = utterance(sentence, params, self.language)  # type: ignore[arg-type]
        self.emit("speech", {"text": str(spoken["text"]), "lang": str(spoken["lang"]),
                             "volume": float(spoken["volume"]),  # type: ignore[arg-type]
                             "rate": float(spoken["rate"]), "pitch": float(spoken["pitch"])})  # type: ignore[arg-type]
        self.inner.say(sentence, params)
        if self.voice_time:  # the browser speaks now: let the robot wait as a speaker would
            from cognition.text_embodiment import SPEECH_MIN_S, SPEECH_S_PER_WORD

            rate = float(spoken["rate"]) or 1.0  # type: ignore[arg-type]
            time.sleep(max(SPEECH_MIN_S, SPEECH_S_PER_WORD * len(sentence.split())) / rate)

    def play_sound(self, params: BehaviourParameters) -> None:
        from cognition.speech.voice import turn_notification

        self.emit("sound", dict(turn_notification(params)))
        self.inner.play_sound(params)
        if self.voice_time:
            from cognition.text_embodiment import SOUND_DURATION_S

            time.sleep(SOUND_DURATION_S)

    def place_human_block(self, cell: Cell) -> None:
        self._resync()
        self.inner.place_human_block(cell)
        self._board_changed()

    def observe_board(self) -> BoardObservation:
        return self.inner.observe_board()

    def _board_changed(self) -> None:
        board = self.inner.observe_board()
        if self.on_board is not None:
            self.on_board(board)


# --- the run -----------------------------------------------------------------------------------
@dataclass
class RunOutcome:
    """What happened, for the task's return value and the logs."""

    session_id: int
    result: str          # skipped | completed | aborted | interrupted | lost
    detail: str = ""
    events: int = 0


class EventSink:
    """The Dispatcher's emit: each event becomes a stored, schema-checked SessionEvent."""

    def __init__(self, session_id: int, attempt: int, clock: Callable[[], float]) -> None:
        self.session_id = session_id
        self.attempt = attempt
        self.clock = clock
        self.count = 0
        self.last_board: str | None = None

    def __call__(self, event: Event) -> None:
        kind, t, payload = event_schema.split_event(event.to_dict())
        self.record(kind, payload, t)

    def record(self, kind: str, payload: dict[str, Any], t: float | None = None) -> None:
        live_services.event_record(session_id=self.session_id, kind=kind, payload=payload,
                                   t=self.clock() if t is None else t, attempt=self.attempt)
        self.count += 1

    def session_event(self, kind: str, payload: dict[str, Any]) -> None:
        self.record(kind, payload)

    def llm_failure(self, failure: Any) -> None:
        """The lab's LLM failed and the offline grammar answered: say so in the session record."""
        self.record("error", {
            "message": f"LLM sentence failed ({failure.kind}): {failure.error}; the offline grammar answered",
            "fatal": False})


def generator_label(generator: ParameterGenerator) -> str:
    """Which Personality Generator shaped the behaviour, stored with every game: the fine-tuned model
    (with its mapping version) or the rule-based mapping it falls back to when no model is trained."""
    model_dir = getattr(generator, "model_dir", None)
    if model_dir is not None:
        from cognition.generator.store import MANIFEST_FILE

        try:
            version = json.loads((Path(model_dir) / MANIFEST_FILE).read_text()).get("mapping_version")
        except (OSError, ValueError):
            version = None
        return f"model:{version or 'unknown mapping'}"
    return f"rules:{type(generator).__name__}"


def start_payload(*, session: Session, personality: Personality, verbal: bool, prospection: Any, comfort: Any,
                  resumed: bool, embodiment: str) -> dict[str, Any]:
    """The ``start`` event every game records first (live or pilot): what the robot is and begins with."""
    return {
        "generator": generator_label(shared_generator()),
        "personality": personality.as_text(), "weights": personality.to_dict(),
        "condition": session.participant.condition.key, "verbal": verbal, "seed": int(session.seed),
        "attempt": session.attempt, "language": session.participant.study.language,
        "threshold": float(prospection.model.threshold), "comfort": comfort.to_dict(), "resumed": resumed,
        "embodiment": embodiment,
    }


def build_embodiment(config: LiveConfig, seed: int, viewer: Any) -> tuple[Any, str]:
    """The PyBullet arm when available (its frames feed the viewer), else the text board."""
    if config.embodiment == "pybullet":
        try:
            from robot.embodiment import PyBulletEmbodiment
        except ImportError:
            log.warning("robot.embodiment is not available; using the text embodiment")
        else:
            on_frame = viewer.on_embodiment_frame if viewer is not None else None
            return PyBulletEmbodiment(on_frame=on_frame, realtime=config.realtime, seed=seed,
                                      physics_hz=config.physics_hz, memo_board=config.memo_board), "pybullet"
    from cognition.text_embodiment import TextEmbodiment

    return TextEmbodiment(), "text"


def build_sentences(verbal: bool, seed: int, on_failure: Callable[[Any], None]) -> Any:
    """Offline grammar, or the lab's LLM (settings.PERSONALAB_LLM) with the grammar as fallback;
    an LLM failure becomes an ``error`` event."""
    if not verbal:
        return None
    from django.conf import settings

    from cognition.speech.offline import OfflineSentenceGenerator

    offline = OfflineSentenceGenerator(stream(seed, "speech"))
    llm = getattr(settings, "PERSONALAB_LLM", {}) or {}
    if not (llm.get("base_url") and llm.get("model")):
        return offline
    from cognition.speech.llm import LLMConfig, LLMSentenceGenerator

    config = LLMConfig(base_url=llm["base_url"], model=llm["model"], api_key=llm.get("api_key") or None,
                       timeout_s=float(llm.get("timeout_s", 8)))
    return LLMSentenceGenerator(config, fallback=offline, on_failure=on_failure)


class _Heartbeat(threading.Thread):
    """Beats every ``period`` seconds; sets ``lost`` when the session is no longer ours."""

    def __init__(self, session_id: int, worker: str, period: float, lost: threading.Event) -> None:
        super().__init__(name=f"heartbeat-{session_id}", daemon=True)
        self.session_id, self.worker, self.period, self.lost = session_id, worker, period, lost
        self.stopped = threading.Event()

    def run(self) -> None:
        from django.db import close_old_connections, connection

        try:
            while not self.stopped.wait(self.period):
                close_old_connections()
                if not live_services.session_heartbeat(session_id=self.session_id, worker=self.worker):
                    self.lost.set()
                    return
        finally:
            connection.close()


class _FrameFeeder(threading.Thread):
    """Moves webcam frames from Redis into the camera perception; pixels never touch disk."""

    def __init__(self, session_id: int, camera: Any) -> None:
        super().__init__(name=f"frames-{session_id}", daemon=True)
        self.session_id, self.camera = session_id, camera
        self.stopped = threading.Event()
        self.frames = 0

    def run(self) -> None:
        ready = False
        while not self.stopped.is_set():
            data = live_state.pop_frame(self.session_id, 1.0)
            if data is None:
                continue
            try:
                if not ready:
                    self.camera.setup()
                    ready = True
                self.camera.feed_bytes(data)
                self.frames += 1
            except Exception:  # a bad frame must not stop the robot
                log.debug("frame rejected", exc_info=True)
            finally:
                del data


def run_live_session(session_id: int, *, config: LiveConfig | None = None,
                     worker: str | None = None) -> RunOutcome:
    """Play the session to its end (or until it is stopped); idempotent per delivery."""
    from cognition.dispatcher import Dispatcher, DispatcherConfig, DispatcherError
    from cognition.perception.user import CameraPerception, StatePerception, WizardPerception
    from cognition.prospection import Prospection

    config = config or LiveConfig.from_env()
    worker = worker or live_services.worker_name()
    session = live_services.session_claim(session_id=session_id, worker=worker,
                                          stale_after_s=config.stale_after_s)
    if session is None:
        return RunOutcome(session_id, "skipped", "not running or held by a live worker")
    session = Session.objects.select_related("participant__study", "participant__condition",
                                             "personality").get(pk=session.pk)
    study, condition = session.participant.study, session.participant.condition
    personality = Personality.parse(session.personality.as_text)
    verbal = bool(condition.verbal)
    seed = int(session.seed)
    snapshot = (session.memory or {}).get("snapshot")
    clock = WallClock()
    sink = EventSink(session.pk, session.attempt, clock)
    lost = threading.Event()

    if session.participant.pilot:  # simulated participants: headless and as fast as the CPU allows
        config = dataclasses.replace(config, viewer=False, realtime=False)
    viewer = None
    if config.viewer:
        try:
            from robot.viewer import SessionViewer
            from studyapp.services_config import viewer_address

            where = viewer_address()
            viewer = SessionViewer(host=where.bind)
            live_state.set_viewer(session.pk, where.advertise, viewer.start())
        except Exception:
            log.exception("viewer could not start; the session runs without 3D view")
            viewer = None

    def on_board(board: BoardObservation) -> None:
        live_state.set_state(session.pk, board=board.as_text())
        live_services.events_bus.publish_notice(session.pk, {"kind": "board", "board": board.as_text()})
        if viewer is not None:
            viewer.show_board(board)

    inner, embodiment_name = build_embodiment(config, seed, viewer)
    embodiment = LiveEmbodiment(inner, emit=sink.session_event, language=study.language, on_board=on_board,
                                pace=config.text_pace if embodiment_name == "text" else 0.0,
                                voice_time=embodiment_name == "pybullet" and config.realtime)
    bot = StatePerception(source="bot") if session.participant.pilot else None
    camera = CameraPerception() if study.webcam else None
    wizard = WizardPerception(base=camera or bot)
    controls = Controls(session.pk, wizard=wizard, bot=bot, emit=sink.session_event, poll_s=config.poll_s,
                        lost=lost)
    human = RedisHumanPlayer(session.pk, emit=sink.session_event, controls=controls,
                             reminder_s=float(study.human_turn_reminder_s),
                             timeout_s=float(study.human_turn_timeout_s), poll_s=config.poll_s)
    prospection = Prospection(personality, verbal=verbal, engine=config.planner,
                              rng=stream(seed, "prospection"))
    edges: dict[str, Any] = dict(
        verbal=verbal, embodiment=embodiment, human=human, perception=wizard, prospection=prospection,
        generator=shared_generator(), clock=clock, emit=sink,
        sentences=build_sentences(verbal, seed, sink.llm_failure),
        config=DispatcherConfig(language=study.language),
    )
    heartbeat = _Heartbeat(session.pk, worker, config.heartbeat_s, lost)
    feeder = _FrameFeeder(session.pk, camera) if camera is not None else None
    outcome = RunOutcome(session.pk, "interrupted")
    try:
        embodiment.setup()
        embodiment.reset(seed)
        if snapshot:
            edges.pop("verbal")
            dispatcher = Dispatcher.resume(snapshot, **edges)
            _restore_board(inner, snapshot)
        else:
            dispatcher = Dispatcher(personality=personality, rng=stream(seed, "dispatcher"), **edges)
        heartbeat.start()
        if feeder is not None:
            feeder.start()
        dispatcher.start()
        assert dispatcher.comfort is not None
        on_board(embodiment.observe_board())
        live_state.set_state(session.pk, turn="robot", paused="")
        sink.session_event("start", start_payload(session=session, personality=personality, verbal=verbal,
                                                  prospection=prospection, comfort=dispatcher.comfort,
                                                  resumed=bool(snapshot), embodiment=embodiment_name))
        while True:
            controls.gate()
            more = dispatcher.step()
            if dispatcher.comfort is not None and not dispatcher.finished:
                live_services.session_store_snapshot(session_id=session.pk, worker=worker,
                                                     snapshot=dispatcher.snapshot())
            if not more:
                break
        end: EndEvent | None = dispatcher.end_event
        live_services.session_game_over(session_id=session.pk, t=clock())
        outcome = RunOutcome(session.pk, "completed", end.board if end else "")
    except SessionStopped as stop:
        outcome = RunOutcome(session.pk, "lost" if str(stop) == ERR_LOST else "aborted", str(stop))
    except DispatcherError as exc:
        live_services.session_interrupt(session_id=session.pk, reason=f"the game failed: {exc}", worker=worker)
        outcome = RunOutcome(session.pk, "interrupted", str(exc))
    except BaseException as exc:  # time limits, shutdown: leave it interrupted, never half-running
        live_services.session_interrupt(session_id=session.pk, reason=f"worker stopped: {type(exc).__name__}",
                                        worker=worker)
        outcome = RunOutcome(session.pk, "interrupted", repr(exc))
        if not isinstance(exc, Exception):
            raise
    finally:
        heartbeat.stopped.set()
        if feeder is not None:
            feeder.stopped.set()
        if viewer is not None:
            viewer.stop()
        try:
            embodiment.close()
        except Exception:
            log.exception("embodiment close failed")
        live_services.session_release(session_id=session.pk, worker=worker)
        live_state.clear(session.pk)
        outcome.events = sink.count
    return outcome


def _restore_board(inner: Any, snapshot: dict[str, Any]) -> None:
    """Put the stored board back into a simulated embodiment (a physical board already is it).

    The PyBullet arm rebuilds it by playing the placements at full speed before the game goes
    on; the text board is simply set.
    """
    cells = [c if c in ("R", "B") else None for c in (snapshot.get("board") or [])]
    restore = getattr(inner, "restore_board", None)
    if callable(restore):
        restore(cells)
        return
    if hasattr(inner, "_cells"):  # the text embodiment keeps its board in memory
        inner._cells = cells
        return
    from cognition.actions import get_action
    from cognition.parameters import BehaviourParameters

    realtime = getattr(inner, "realtime", False)
    inner.realtime = False
    try:
        fast = BehaviourParameters(velocity="high", acceleration="high", amplitude="low", trajectory="direct")
        for cell, colour in enumerate(cells):
            if colour == "B":
                inner.place_human_block(cell)
            elif colour == "R":
                inner.perform(get_action("pick_place_precise"), fast, cell=cell, colour="R")
    finally:
        inner.realtime = realtime
