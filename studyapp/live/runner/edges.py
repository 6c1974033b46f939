"""The parts a game is built from, shared by live sessions and pilots.

The Personality Generator (one per worker process), the embodiment (PyBullet arm or text board),
the robot's sentences (offline grammar or the lab's LLM), the event sink that stores every event,
and the ``start`` event every game records first.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any

from django.conf import settings

from cognition.events import Event
from cognition.generator import default_generator, model_available
from cognition.generator.store import MANIFEST_FILE
from cognition.parameters import ParameterGenerator
from cognition.personality import Personality
from cognition.seeds import stream
from cognition.speech.offline import OfflineSentenceGenerator
from cognition.text_embodiment import TextEmbodiment
from studyapp.live import events as event_schema
from studyapp.live.record import event_record
from studyapp.live.runner.config import LiveConfig
from studyapp.models import Session

log = logging.getLogger(__name__)

_GENERATOR: ParameterGenerator | None = None


def shared_generator() -> ParameterGenerator:
    """One Personality Generator per worker process: loading the model is the slow part. A process
    that started before the first training finished picks the model up once it is written."""
    global _GENERATOR
    if _GENERATOR is None or (getattr(_GENERATOR, "model_dir", None) is None and model_available()):
        _GENERATOR = default_generator()
    return _GENERATOR


def generator_label(generator: ParameterGenerator) -> str:
    """Which Personality Generator shaped the behaviour, stored with every game: the fine-tuned model
    (with its mapping version) or the rule-based mapping it falls back to when no model is trained."""
    model_dir = getattr(generator, "model_dir", None)
    if model_dir is not None:
        try:
            version = json.loads((Path(model_dir) / MANIFEST_FILE).read_text()).get("mapping_version")
        except (OSError, ValueError):
            version = None
        return f"model:{version or 'unknown mapping'}"
    return f"rules:{type(generator).__name__}"


def start_payload(*, session: Session, personality: Personality, verbal: bool, prospection: Any, comfort: Any,
                  resumed: bool, embodiment: str, memory_from: int | None = None,
                  generator: ParameterGenerator | None = None) -> dict[str, Any]:
    """The ``start`` event every game records first (live or pilot): what the robot is and begins with,
    and the study's design choices that shape it (pole rule, memory carried over from which session, when the
    robot corrects its own mistakes, who starts)."""
    study = session.participant.study
    return {
        "generator": generator_label(generator or shared_generator()),
        "personality": personality.as_text(), "weights": personality.to_dict(),
        "condition": session.participant.condition.key, "verbal": verbal, "seed": int(session.seed),
        "attempt": session.attempt, "language": study.language,
        "threshold": float(prospection.model.threshold), "comfort": comfort.to_dict(), "resumed": resumed,
        "embodiment": embodiment, "pole_rule": study.pole_rule, "memory_persistence": study.memory_persistence,
        "memory_from": memory_from, "self_correction": study.self_correction, "dominance_rule": study.dominance_rule,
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
    return TextEmbodiment(), "text"


def build_sentences(verbal: bool, seed: int, on_failure: Callable[[Any], None]) -> Any:
    """Offline grammar, or the lab's LLM (settings.PERSONALAB_LLM) with the grammar as fallback;
    an LLM failure becomes an ``error`` event."""
    if not verbal:
        return None
    offline = OfflineSentenceGenerator(stream(seed, "speech"))
    llm = getattr(settings, "PERSONALAB_LLM", {}) or {}
    if not (llm.get("base_url") and llm.get("model")):
        return offline
    from cognition.speech.llm import LLMConfig, LLMSentenceGenerator

    config = LLMConfig(base_url=llm["base_url"], model=llm["model"], api_key=llm.get("api_key") or None,
                       timeout_s=float(llm.get("timeout_s", 8)))
    return LLMSentenceGenerator(config, fallback=offline, on_failure=on_failure)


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
        event_record(session_id=self.session_id, kind=kind, payload=payload,
                                   t=self.clock() if t is None else t, attempt=self.attempt)
        self.count += 1

    def session_event(self, kind: str, payload: dict[str, Any]) -> None:
        self.record(kind, payload)

    def llm_failure(self, failure: Any) -> None:
        """The lab's LLM failed and the offline grammar answered: say so in the session record."""
        self.record("error", {
            "message": f"LLM sentence failed ({failure.kind}): {failure.error}; the offline grammar answered",
            "fatal": False})
