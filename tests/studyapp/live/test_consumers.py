"""Consumers relay only: participant link checks, clicks, replay on reconnect; monitor roles.

Unit level with an in-memory channel layer (the integration test uses the real Redis layer).
"""

from __future__ import annotations

import pytest
from asgiref.sync import sync_to_async
from channels.routing import URLRouter
from channels.testing import WebsocketCommunicator

from studyapp.live import consumers, projection, record
from studyapp.live import inputs as live_inputs
from studyapp.live import lifecycle as live_services
from studyapp.live import state as live_state
from studyapp.models import Session

pytestmark = [pytest.mark.django_db(transaction=True), pytest.mark.anyio]


@pytest.fixture
def anyio_backend():
    return "asyncio"


@pytest.fixture(autouse=True)
def memory_layer(settings):
    settings.CHANNEL_LAYERS = {"default": {"BACKEND": "channels.layers.InMemoryChannelLayer"}}


def app(user=None):
    from studyapp.routing import websocket_urlpatterns

    router = URLRouter(websocket_urlpatterns)

    async def with_user(scope, receive, send):
        return await router({**scope, "user": user}, receive, send)

    return with_user


def _user(name: str, role: str | None):
    from django.contrib.auth.models import Group, User

    user = User.objects.create_user(name)
    if role:
        user.groups.add(Group.objects.get_or_create(name=role)[0])
    return user


async def test_unknown_link_is_refused():
    comm = WebsocketCommunicator(app(), "/ws/p/not-a-token/session/")
    connected, code = await comm.connect()
    assert not connected and code == 4403


async def test_participant_hello_hides_the_personality_and_refuses_early_clicks(redis, participant, sent):
    comm = WebsocketCommunicator(app(), f"/ws/p/{participant.token}/session/")
    connected, _ = await comm.connect()
    assert connected
    hello = await comm.receive_json_from()
    assert hello["type"] == "hello" and hello["session"]["status"] == "scheduled"
    assert set(hello["session"]) == set(projection.SUMMARY_FIELDS)  # no personality, code, condition, reason
    await comm.send_json_to({"type": "move", "cell": 4})
    reply = await comm.receive_json_from()
    assert reply == {"type": "notice", "kind": "move_refused", "cell": 4, "message": live_inputs.MOVE_NOT_RUNNING}
    await comm.send_json_to({"type": "what"})
    assert (await comm.receive_json_from())["message"] == consumers.ERR_BAD_MESSAGE
    await comm.disconnect()


async def test_click_on_the_humans_turn_is_queued_and_acked(redis, participant, sent):
    session = await sync_to_async(participant.sessions.get)()
    await sync_to_async(Session.objects.filter(pk=session.pk).update)(status=Session.Status.RUNNING)
    live_state.set_state(session.pk, turn="human", board="R../.../...")
    comm = WebsocketCommunicator(app(), f"/ws/p/{participant.token}/session/")
    await comm.connect()
    await comm.receive_json_from()
    await comm.send_json_to({"type": "move", "cell": 8})
    assert await comm.receive_json_from() == {"type": "ack", "what": "move", "cell": 8}
    assert live_state.pop_move(session.pk, 0.1) == 8
    await comm.send_json_to({"type": "frame", "data": "aGVsbG8="})  # the study has no webcam: dropped
    assert await comm.receive_json_from() == {"type": "ack", "what": "frame", "accepted": False}
    await comm.disconnect()


async def test_reconnect_replays_everything_after_the_last_seq(redis, participant, sent):
    session = await sync_to_async(participant.sessions.get)()
    for i in range(3):
        await sync_to_async(record.event_record)(session_id=session.pk, kind="reminder",
                                                       payload={"waited_s": float(i)}, t=float(i))
    comm = WebsocketCommunicator(app(), f"/ws/p/{participant.token}/session/")
    await comm.connect()
    await comm.receive_json_from()
    await comm.send_json_to({"type": "sync", "last_seq": 1})
    got = [await comm.receive_json_from() for _ in range(3)]
    assert [g.get("seq") for g in got[:2]] == [2, 3] and got[2] == {"type": "synced", "last_seq": 3}
    await comm.disconnect()


async def test_monitor_roles_watch_and_act(redis, participant, sent):
    session = await sync_to_async(participant.sessions.get)()
    await sync_to_async(Session.objects.filter(pk=session.pk).update)(status=Session.Status.RUNNING)
    path = f"/ws/monitor/{session.pk}/"

    anonymous = WebsocketCommunicator(app(None), path)
    assert (await anonymous.connect()) == (False, 4403)
    nobody = await sync_to_async(_user)("nobody", None)
    assert (await WebsocketCommunicator(app(nobody), path).connect()) == (False, 4403)

    observer = await sync_to_async(_user)("olga", "observer")
    comm = WebsocketCommunicator(app(observer), path)
    assert (await comm.connect())[0]
    hello = await comm.receive_json_from()
    assert hello["can_act"] is False and hello["session"]["personality"]
    await comm.send_json_to({"type": "control", "op": "pause"})
    assert (await comm.receive_json_from())["message"] == consumers.ERR_NOT_ALLOWED
    await comm.disconnect()

    wizard = await sync_to_async(_user)("walter", "wizard")
    comm = WebsocketCommunicator(app(wizard), path)
    await comm.connect()
    assert (await comm.receive_json_from())["can_act"] is True
    await comm.send_json_to({"type": "control", "op": "abort", "reason": ""})
    assert (await comm.receive_json_from())["message"] == live_services.ABORT_NEEDS_REASON
    await comm.send_json_to({"type": "control", "op": "pause"})
    assert (await comm.receive_json_from()) == {"type": "ack", "what": "pause"}
    assert (await sync_to_async(Session.objects.get)(pk=session.pk)).status == Session.Status.PAUSED
    await comm.send_json_to({"type": "control", "op": "wizard", "emotion": "happy", "attention": "distracted"})
    assert (await comm.receive_json_from()) == {"type": "ack", "what": "wizard"}
    ops = [c["op"] for c in live_state.pop_controls(session.pk)]
    assert ops == ["pause", "wizard"]
    await comm.send_json_to({"type": "control", "op": "wizard", "emotion": "bored"})
    assert (await comm.receive_json_from())["message"] == live_inputs.BAD_WIZARD_STATE
    await comm.disconnect()


CONTROL_OPS = [{"op": "pause"}, {"op": "resume"}, {"op": "abort", "reason": "because"},
               {"op": "wizard", "emotion": "happy", "attention": "attentive"}, {"op": "wizard_release"},
               {"op": "restart"}, {"op": "resume_interrupted"}]


def _written(session_id: int) -> tuple:
    from studyapp.models import AuditEntry, SessionEvent

    s = Session.objects.get(pk=session_id)
    return (s.status, s.attempt, s.seed, s.status_reason, SessionEvent.objects.filter(session_id=session_id).count(),
            AuditEntry.objects.count())


@pytest.mark.parametrize("control", CONTROL_OPS, ids=lambda c: c["op"])
async def test_an_observer_posting_any_control_is_refused_and_nothing_is_written(redis, participant, sent,
                                                                                 control):
    session = await sync_to_async(participant.sessions.get)()
    await sync_to_async(Session.objects.filter(pk=session.pk).update)(status=Session.Status.RUNNING)
    observer = await sync_to_async(_user)("olga", "observer")
    before = await sync_to_async(_written)(session.pk)
    comm = WebsocketCommunicator(app(observer), f"/ws/monitor/{session.pk}/")
    assert (await comm.connect())[0]
    await comm.receive_json_from()
    await comm.send_json_to({"type": "control", **control})
    assert (await comm.receive_json_from()) == {"type": "error", "message": consumers.ERR_NOT_ALLOWED}
    await comm.disconnect()
    assert await sync_to_async(_written)(session.pk) == before
    assert live_state.pop_controls(session.pk) == [] and sent == []


def test_an_event_the_replay_already_sent_is_not_sent_twice():
    """An event stored while the replay read the database reaches the socket both ways: once is enough."""
    import asyncio

    from studyapp.live.consumers import MonitorSessionConsumer

    consumer = MonitorSessionConsumer()
    sent: list[dict] = []

    async def send_json(message: dict) -> None:
        sent.append(message)

    consumer.send_json = send_json  # type: ignore[method-assign]
    consumer.last_sent_seq = 3  # what the replay passed on
    for seq in (2, 3, 4, 4, 5):
        asyncio.run(consumer.session_event({"event": {"type": "event", "seq": seq, "kind": "turn", "payload": {}}}))
    assert [m["seq"] for m in sent] == [4, 5]


@pytest.fixture
def italian(participant):
    from studyapp.models import Study

    Study.objects.filter(pk=participant.study_id).update(language="it")
    return participant


async def test_an_italian_participant_reads_refusals_in_italian(redis, italian, sent):
    """Websockets pass no locale middleware: the consumer translates into the study's language."""
    from django.utils import translation

    comm = WebsocketCommunicator(app(), f"/ws/p/{italian.token}/session/")
    connected, _ = await comm.connect()
    assert connected
    assert (await comm.receive_json_from())["type"] == "hello"
    await comm.send_json_to({"type": "move", "cell": 4})
    refused = (await comm.receive_json_from())["message"]
    await comm.send_json_to({"type": "what"})
    error = (await comm.receive_json_from())["message"]
    await comm.disconnect()
    with translation.override("it"):
        assert refused == translation.gettext(live_inputs.MOVE_NOT_RUNNING) != live_inputs.MOVE_NOT_RUNNING
        assert error == translation.gettext(consumers.ERR_BAD_MESSAGE) != consumers.ERR_BAD_MESSAGE


async def test_the_monitor_is_told_while_a_session_waits_for_the_robots_model(redis, participant, researcher):
    """The worker's "robot getting ready" notice (``bus.publish_notice``'s message) reaches the
    session's monitor with its progress, which the monitor page shows next to the status
    (static/js/monitor.js)."""
    from channels.layers import get_channel_layer

    from studyapp.live import bus

    session = await sync_to_async(participant.sessions.get)()
    await sync_to_async(Session.objects.filter(pk=session.pk).update)(status=Session.Status.RUNNING)
    comm = WebsocketCommunicator(app(researcher), f"/ws/monitor/{session.pk}/")
    assert (await comm.connect())[0]
    await comm.receive_json_from()  # hello
    await get_channel_layer().group_send(bus.session_group(session.pk), {"type": "session.notice", "notice": {
        "kind": "robot_getting_ready", "fraction": 0.4, "eta_s": 65.0}})
    notice = await comm.receive_json_from()
    assert notice == {"type": "notice", "kind": "robot_getting_ready", "fraction": 0.4, "eta_s": 65.0}
    await comm.disconnect()
