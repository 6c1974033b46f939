"""Channels consumers. They only relay: logic lives in services."""

from __future__ import annotations

from typing import Any

from channels.db import database_sync_to_async
from channels.generic.websocket import AsyncJsonWebsocketConsumer
from django.utils import translation
from django.utils.translation import gettext_noop

from studyapp import roles
from studyapp.errors import StudyError
from studyapp.journey.selectors import participant_by_token
from studyapp.live import abandonment, admission, projection
from studyapp.live import bus as events_bus
from studyapp.live import inputs as live_inputs
from studyapp.live import lifecycle as live_services
from studyapp.live import selectors as live_selectors
from studyapp.models import Session


class HealthConsumer(AsyncJsonWebsocketConsumer):
    """Lets the dashboard prove the whole chain works: browser ↔ ASGI ↔ Redis ↔ Celery worker."""

    async def connect(self) -> None:
        """Only experimenters may listen; the probe id names the group the worker answers to."""
        user = self.scope.get("user")
        if user is None or not await roles.async_can_watch(user):
            await self.close(code=4403)
            return
        self.group = events_bus.HEALTH_GROUP_PREFIX + self.scope["url_route"]["kwargs"]["probe"][:64]
        await self.channel_layer.group_add(self.group, self.channel_name)
        await self.accept()

    async def disconnect(self, code: int) -> None:
        """Leave the group so the layer does not keep a dead channel."""
        if hasattr(self, "group"):
            await self.channel_layer.group_discard(self.group, self.channel_name)

    async def health_reply(self, event: dict[str, object]) -> None:
        """Forward the worker's reply to the browser."""
        await self.send_json({"kind": "health", "worker": event.get("worker"), "at": event.get("at")})


# --- live sessions -------------------------------------------------------------------------------
MAX_FRAME_BYTES = 300_000
MIN_FRAME_INTERVAL_S = 0.15  # the page sends 2 frames/s; anything faster is dropped unread
ERR_BAD_MESSAGE = gettext_noop("This message is not understood.")
ERR_NOT_ALLOWED = "Your experimenter role does not allow this action."
ERR_NO_SESSION = gettext_noop("There is no game to play on this link right now.")


class _LiveBase(AsyncJsonWebsocketConsumer):
    """Shared plumbing: join the session group, replay stored events, relay group messages."""

    session_id: int | None = None
    last_sent_seq: int = 0  # the newest stored event this socket has passed on (live or replayed)

    def _event_view(self, envelope: dict[str, Any]) -> dict[str, Any] | None:
        """What this listener may see of a stored event (experimenters: all of it)."""
        return envelope

    def _notice_view(self, notice: dict[str, Any]) -> dict[str, Any] | None:
        """What this listener may see of a transient notice."""
        return {"type": "notice", **notice}

    async def _join(self, session_id: int) -> None:
        self.session_id = session_id
        self.group = events_bus.session_group(session_id)
        await self.channel_layer.group_add(self.group, self.channel_name)

    async def disconnect(self, code: int) -> None:
        """Leave the group so the layer does not keep a dead channel."""
        if getattr(self, "group", None):
            await self.channel_layer.group_discard(self.group, self.channel_name)

    async def _replay(self, content: dict[str, Any]) -> None:
        """Reconnect loses nothing: send every stored event after the browser's last seq."""
        after = content.get("last_seq", 0)
        after = after if isinstance(after, int) and not isinstance(after, bool) and after >= 0 else 0
        events = await database_sync_to_async(live_selectors.events_since)(session_id=self.session_id,
                                                                          after_seq=after)
        for event in events:
            await self._send_view(self._event_view(event))
        if events:
            self.last_sent_seq = max(self.last_sent_seq, int(events[-1]["seq"]))
        await self.send_json({"type": "synced", "last_seq": events[-1]["seq"] if events else after})

    async def _send_view(self, view: dict[str, Any] | None) -> None:
        if view is not None:
            await self.send_json(view)

    async def session_event(self, message: dict[str, Any]) -> None:
        """A stored event from the worker or a service; one the replay already sent is not sent twice
        (an event stored while the replay read the database arrives both ways)."""
        event = message["event"]
        seq = event.get("seq")
        if isinstance(seq, int):
            if seq <= self.last_sent_seq:
                return
            self.last_sent_seq = seq
        await self._send_view(self._event_view(event))

    async def session_notice(self, message: dict[str, Any]) -> None:
        """A transient notice (a refused click, …)."""
        await self._send_view(self._notice_view(message["notice"]))

    async def _error(self, message: str) -> None:
        await self.send_json({"type": "error", "message": message})


class ParticipantSessionConsumer(_LiveBase):
    """The participant's game: events in; start, clicks, webcam frames and acks out.

    The secret link is the credential (as for every participant page). Frames are passed on in
    memory to the worker and never stored. Blinding: live events, their replay, notices and the
    greeting all pass through ``live.projection`` (only what a person at the table perceives).
    """

    def _event_view(self, envelope: dict[str, Any]) -> dict[str, Any] | None:
        return projection.participant_event(envelope)

    language = "en"

    def _notice_view(self, notice: dict[str, Any]) -> dict[str, Any] | None:
        view = projection.participant_notice(notice)
        if view is not None and isinstance(view.get("message"), str):
            view["message"] = self._translated(view["message"])
        return view

    def _translated(self, message: str) -> str:
        """A message for the participant in the study's language (websockets pass no locale middleware)."""
        with translation.override(self.language):
            return translation.gettext(message)

    async def _error(self, message: str) -> None:
        await super()._error(self._translated(message))

    async def connect(self) -> None:
        """Accept only a known link with a game to play."""
        token = self.scope["url_route"]["kwargs"]["token"]
        found = await database_sync_to_async(_participant_and_session)(token)
        if found is None:
            await self.close(code=4403)
            return
        self.participant, session, self.language = found
        if session is None:
            await self.accept()
            await self._error(ERR_NO_SESSION)
            await self.close(code=4404)
            return
        await self._join(session.pk)
        await self.accept()
        await database_sync_to_async(_participant_here)(session.pk, self.channel_name)
        summary = await database_sync_to_async(live_selectors.session_summary)(session=session)
        await self.send_json({"type": "hello", "session": projection.participant_summary(summary.to_dict())})

    async def disconnect(self, code: int) -> None:
        """The participant's page closed: note it (abandonment), then leave the group."""
        if self.session_id is not None:
            await database_sync_to_async(_participant_gone)(self.session_id, self.channel_name)
        await super().disconnect(code)

    async def _sync_then_return(self, content: dict[str, Any]) -> None:
        """Replay first, then resume a game the participant had left: new events follow in order."""
        await self._replay(content)
        await database_sync_to_async(_participant_back)(self.session_id)

    async def receive_json(self, content: Any, **kwargs: Any) -> None:
        """Dispatch one browser message to the service that handles it."""
        kind = content.get("type") if isinstance(content, dict) else None
        handler = {"sync": self._sync_then_return, "start": self._start, "move": self._move, "frame": self._frame,
                   "bot_state": self._bot_state, "ping": self._ping}.get(kind)  # type: ignore[arg-type]
        if handler is None:
            await self._error(ERR_BAD_MESSAGE)
            return
        await handler(content)

    async def _ping(self, content: dict[str, Any]) -> None:
        await self.send_json({"type": "pong", "t": content.get("t")})

    async def _start(self, content: dict[str, Any]) -> None:
        try:
            admission = await database_sync_to_async(_launch)(self.session_id)
        except StudyError as exc:
            await self._error(exc.message)
            return
        if admission is not None and not admission.admitted:
            await self.send_json(admission.to_message())  # the waiting room: place and expected wait
            return
        await self.send_json({"type": "ack", "what": "start"})

    async def _move(self, content: dict[str, Any]) -> None:
        cell = content.get("cell")
        verdict = await database_sync_to_async(_submit_move)(self.session_id, cell)
        if verdict.accepted:
            await self.send_json({"type": "ack", "what": "move", "cell": cell})
        else:
            await self.send_json({"type": "notice", "kind": "move_refused", "cell": cell,
                                  "message": self._translated(verdict.message)})

    async def _frame(self, content: dict[str, Any]) -> None:
        import base64
        import binascii
        import time

        now = time.monotonic()
        if now - getattr(self, "_last_frame", 0.0) < MIN_FRAME_INTERVAL_S:
            await self.send_json({"type": "ack", "what": "frame", "accepted": False})
            return
        self._last_frame = now
        data = content.get("data")
        if not isinstance(data, str) or len(data) > MAX_FRAME_BYTES * 4 // 3 + 64:
            await self._error(ERR_BAD_MESSAGE)
            return
        if data.startswith("data:"):
            data = data.partition(",")[2]
        try:
            raw = base64.b64decode(data, validate=True)
        except (binascii.Error, ValueError):
            await self._error(ERR_BAD_MESSAGE)
            return
        accepted = await database_sync_to_async(_submit_frame)(self.session_id, raw)
        await self.send_json({"type": "ack", "what": "frame", "accepted": accepted})

    async def _bot_state(self, content: dict[str, Any]) -> None:
        if not self.participant.pilot:
            await self._error(ERR_BAD_MESSAGE)
            return
        try:
            await database_sync_to_async(_bot_state)(self.session_id, content.get("emotion"),
                                                     content.get("attention", "attentive"))
        except StudyError as exc:
            await self._error(exc.message)


class MonitorSessionConsumer(_LiveBase):
    """One session for experimenters: wizards, observers and researchers watch; only
    researchers and wizards act (pause, resume, abort with reason, wizard overrides, restart)."""

    async def connect(self) -> None:
        """Experimenters only; the session must exist."""
        user = self.scope.get("user")
        if user is None or not await roles.async_can_watch(user):
            await self.close(code=4403)
            return
        session_id = int(self.scope["url_route"]["kwargs"]["session_id"])
        session = await database_sync_to_async(live_selectors.session_for_monitor)(session_id=session_id)
        if session is None:
            await self.close(code=4404)
            return
        self.can_act = await roles.async_can_run(user)
        await self._join(session.pk)
        await self.accept()
        summary = await database_sync_to_async(live_selectors.session_summary)(session=session)
        await self.send_json({"type": "hello", "session": summary.to_dict(), "can_act": self.can_act})

    async def receive_json(self, content: Any, **kwargs: Any) -> None:
        """``sync`` for anyone watching; ``control`` only for those who may act."""
        kind = content.get("type") if isinstance(content, dict) else None
        if kind == "sync":
            await self._replay(content)
            return
        if kind != "control" or not isinstance(content.get("op"), str):
            await self._error(ERR_BAD_MESSAGE)
            return
        if not self.can_act:
            await self._error(ERR_NOT_ALLOWED)
            return
        try:
            await database_sync_to_async(_control)(self.session_id, content, self.scope["user"])
        except StudyError as exc:
            await self._error(exc.message)
            return
        except (KeyError, TypeError, ValueError):
            await self._error(ERR_BAD_MESSAGE)
            return
        await self.send_json({"type": "ack", "what": content["op"]})


class MonitorOverviewConsumer(AsyncJsonWebsocketConsumer):
    """Running sessions at a glance: status, turn and end events of every session."""

    async def connect(self) -> None:
        """Experimenters only."""
        user = self.scope.get("user")
        if user is None or not await roles.async_can_watch(user):
            await self.close(code=4403)
            return
        self.group = events_bus.MONITOR_GROUP
        await self.channel_layer.group_add(self.group, self.channel_name)
        await self.accept()

    async def disconnect(self, code: int) -> None:
        """Leave the group."""
        if getattr(self, "group", None):
            await self.channel_layer.group_discard(self.group, self.channel_name)

    async def session_event(self, message: dict[str, Any]) -> None:
        """Forward with the session id, so the overview knows which row to update."""
        await self.send_json({**message["event"], "session_id": message.get("session_id")})


# --- sync helpers the consumers call (each one service or selector call) ------------------------
def _participant_and_session(token: str) -> tuple[Any, Any, str] | None:
    participant = participant_by_token(token=token)
    if participant is None:
        return None
    return participant, live_selectors.participant_live_session(participant=participant), participant.study.language


def _participant_here(session_id: int, channel: str) -> None:
    abandonment.participant_connected(session_id=session_id, channel=channel)


def _participant_back(session_id: int) -> None:
    abandonment.session_return(session_id=session_id)


def _participant_gone(session_id: int, channel: str) -> None:
    abandonment.participant_disconnected(session_id=session_id, channel=channel)


def _launch(session_id: int) -> admission.Admission | None:
    session = Session.objects.get(pk=session_id)
    if session.status in (Session.Status.RUNNING, Session.Status.PAUSED):
        return None  # a second tab or a reload: the game already runs
    return admission.session_request_start(session=session)


def _submit_move(session_id: int, cell: Any) -> Any:
    return live_inputs.human_move_submit(session=Session.objects.get(pk=session_id), cell=cell)


def _submit_frame(session_id: int, data: bytes) -> bool:
    session = Session.objects.select_related("participant__study").get(pk=session_id)
    return live_inputs.frame_submit(session=session, study_webcam=session.participant.study.webcam, data=data)


def _bot_state(session_id: int, emotion: Any, attention: Any) -> None:

    live_inputs.bot_state(session_id=session_id, emotion=emotion, attention=attention)


def _control(session_id: int, content: dict[str, Any], user: Any) -> None:
    op = content["op"]
    if op == "pause":
        live_services.session_pause(session_id=session_id, reason=live_services.PAUSED_BY_EXPERIMENTER, by=user)
    elif op == "resume":
        live_services.session_unpause(session_id=session_id, reason="resumed by the experimenter", by=user)
    elif op == "abort":
        live_services.session_abort(session_id=session_id, reason=str(content.get("reason", "")), actor=user)
    elif op == "wizard":
        live_inputs.wizard_override(session_id=session_id, emotion=content.get("emotion"),
                                      attention=content.get("attention"), actor=user)
    elif op == "wizard_release":
        live_inputs.wizard_override(session_id=session_id, emotion=None, attention=None, actor=user)
    elif op == "restart":
        live_services.session_restart(session_id=session_id, actor=user)
    elif op == "resume_interrupted":
        live_services.session_resume(session_id=session_id, actor=user)
    else:
        raise ValueError(op)
