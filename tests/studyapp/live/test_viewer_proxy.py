"""The 3D view's two routes: the participant's link, and the experimenters' own authenticated route.

A real viser server stands where the worker's would be (its port in the session's Redis key), and
requests go through the same ASGI routing daphne serves (``studyapp.routing.http_routes``: the
experimenters' route passes Channels' session and auth middleware, so the login cookie decides).
"""

from __future__ import annotations

import pytest
from asgiref.sync import sync_to_async
from channels.testing import HttpCommunicator

from studyapp.live import state as live_state
from studyapp.live import viewer_proxy
from studyapp.models import Session

pytestmark = [pytest.mark.django_db(transaction=True), pytest.mark.anyio]


@pytest.fixture
def anyio_backend():
    return "asyncio"


@pytest.fixture
def viser_port():
    import viser

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield int(server.get_port())
    server.stop()


@pytest.fixture
def running(participant, redis, viser_port) -> Session:
    session = participant.sessions.get()
    Session.objects.filter(pk=session.pk).update(status=Session.Status.RUNNING)
    live_state.set_viewer(session.pk, "127.0.0.1", viser_port)
    return session


def _http():
    from django.core.asgi import get_asgi_application

    from studyapp.routing import http_routes

    return http_routes(get_asgi_application())


def _cookie(client, user) -> list[tuple[bytes, bytes]]:
    if user is None:
        return []
    client.force_login(user)
    return [(b"cookie", f"sessionid={client.cookies['sessionid'].value}".encode())]


async def _get(path: str, headers: list[tuple[bytes, bytes]]) -> tuple[int, bytes]:
    headers = [*headers, (b"accept-encoding", b"identity")]  # plain HTML to look at (browsers take gzip)
    response = await HttpCommunicator(_http(), "GET", path, headers=headers).get_response(timeout=20)
    return response["status"], response["body"]


@pytest.mark.parametrize("role,status", [("researcher", 200), ("wizard", 200), ("observer", 200),
                                         (None, 403), ("anonymous", 403)])
async def test_experimenters_watch_through_their_own_route(client, make_user, running, role, status):
    user = None if role == "anonymous" else await sync_to_async(make_user)("someone", role)
    headers = await sync_to_async(_cookie)(client, user)
    code, body = await _get(f"/dashboard/sessions/{running.pk}/viewer/", headers)
    assert code == status
    if status == 200:
        assert b"<html" in body[:300].lower()  # viser's client, through the proxy
    else:
        assert body == viewer_proxy.FORBIDDEN_EXPERIMENTER


async def test_the_experimenters_route_needs_a_running_session(client, make_user, running):
    headers = await sync_to_async(_cookie)(client, await sync_to_async(make_user)("rita", "researcher"))
    await sync_to_async(Session.objects.filter(pk=running.pk).update)(status=Session.Status.QUESTIONNAIRE)
    code, body = await _get(f"/dashboard/sessions/{running.pk}/viewer/", headers)
    assert code == 404 and body == viewer_proxy.NOT_RUNNING
    code, _ = await _get("/dashboard/sessions/999999/viewer/", headers)
    assert code == 404


async def test_the_participants_route_is_unchanged(participant, running):
    code, body = await _get(f"/p/{participant.token}/viewer/", [])
    assert code == 200 and b"<html" in body[:300].lower()
    code, body = await _get("/p/not-a-token/viewer/", [])
    assert code == 403 and body == viewer_proxy.FORBIDDEN


async def test_the_monitor_page_points_at_the_experimenters_route(client, make_user, running, participant):
    from django.urls import reverse

    user = await sync_to_async(make_user)("olga", "observer")
    await sync_to_async(client.force_login)(user)
    html = (await sync_to_async(client.get)(reverse("dashboard:monitor_session", args=[running.pk]))).content.decode()
    assert f'data-viewer-path="/dashboard/sessions/{running.pk}/viewer/"' in html
    assert participant.token not in html


def _ws_app():
    from channels.auth import AuthMiddlewareStack
    from channels.routing import URLRouter

    from studyapp.routing import websocket_urlpatterns

    return AuthMiddlewareStack(URLRouter(websocket_urlpatterns))  # as studyapp.asgi serves websockets


@pytest.mark.parametrize("role,accepted", [("observer", True), (None, False), ("anonymous", False)])
async def test_the_experimenters_scene_websocket_checks_the_login(client, make_user, running, role, accepted):
    import viser
    from channels.testing import WebsocketCommunicator

    user = None if role == "anonymous" else await sync_to_async(make_user)("someone", role)
    headers = await sync_to_async(_cookie)(client, user)
    comm = WebsocketCommunicator(_ws_app(), f"/dashboard/sessions/{running.pk}/viewer", headers=headers,
                                 subprotocols=[f"viser-v{viser.__version__}"])
    connected, code = await comm.connect(timeout=20)
    assert connected is accepted
    if accepted:
        assert isinstance((await comm.receive_output(timeout=20)).get("bytes"), bytes)  # the scene arrives
        await comm.disconnect()
    else:
        assert code == 4403
