"""The 3D viewer of a running session: an ASGI proxy to the session's viser server.

viser has no authentication and listens in the worker (on 127.0.0.1 unless the lab runs workers on
other machines: ``services_config.viewer_address``); browsers reach it only through this proxy,
after a check, by one of two routes:

- the participant: ``/p/<token>/viewer/…`` (HTTP for the client files, a websocket for the scene);
  an unknown token gets 403, a participant without a running session 404;
- experimenters: ``/dashboard/sessions/<id>/viewer/…``, for a logged-in user with an experimenter
  role (the request passes Channels' session and auth middleware first); anyone else gets 403,
  a session that is not running 404. So the monitor never needs the participant's token.

The websocket's ``viser-v<version>`` subprotocol is passed through, so the pinned viser client
and server still check each other's version.
"""

from __future__ import annotations

import asyncio
import re
from typing import TYPE_CHECKING, Any

import httpx
from asgiref.sync import sync_to_async

if TYPE_CHECKING:
    from websockets.asyncio.client import ClientConnection

PATH_RE = re.compile(r"^/p/(?P<token>[A-Za-z0-9_\-]{1,128})/viewer(?P<rest>/.*)?$")
EXPERIMENTER_PATH_RE = re.compile(r"^/dashboard/sessions/(?P<session>[0-9]{1,12})/viewer(?P<rest>/.*)?$")
FORBIDDEN = b"This viewer belongs to another participant link."
FORBIDDEN_EXPERIMENTER = b"Please log in with an experimenter role to watch this session."
NOT_RUNNING = b"The robot's 3D view is not running right now."
UPSTREAM_DOWN = b"The robot's 3D view is starting or has stopped; please reload in a moment."
HOP_HEADERS = frozenset({b"connection", b"keep-alive", b"transfer-encoding", b"upgrade", b"host",
                         b"proxy-connection", b"te", b"trailer"})
UPSTREAM_TIMEOUT_S = 15.0

Scope = dict[str, Any]
Receive = Any
Send = Any


Upstream = tuple[str, int]


def _running_viewer(sessions: Any) -> Upstream | None:
    """(host, port) of the viewer of the first running or paused session among ``sessions``."""
    from studyapp.live import state as live_state
    from studyapp.models import Session

    session = sessions.filter(status__in=(Session.Status.RUNNING, Session.Status.PAUSED)).order_by(
        "index").only("id").first()
    return None if session is None else live_state.viewer(session.pk)


def _lookup(token: str) -> tuple[bool, Upstream | None]:
    """(token known, (host, port) of its running session's viewer or None)."""
    from studyapp.models import Participant, Session

    participant = Participant.objects.filter(token=token).only("id").first()
    if participant is None:
        return False, None
    return True, _running_viewer(Session.objects.filter(participant=participant))


def _lookup_experimenter(user: Any, session_id: int) -> tuple[bool, Upstream | None]:
    """(user may watch sessions, (host, port) of that session's viewer if it runs, else None)."""
    from studyapp import roles
    from studyapp.models import Session

    if user is None or not roles.can_watch(user):
        return False, None
    return True, _running_viewer(Session.objects.filter(pk=session_id))


def _netloc(upstream: Upstream) -> str:
    host, port = upstream
    return f"[{host}]:{port}" if ":" in host else f"{host}:{port}"


async def resolve(token: str) -> tuple[bool, Upstream | None]:
    """Async wrapper: the lookup touches the database and Redis."""
    return await sync_to_async(_lookup, thread_sensitive=False)(token)


async def resolve_experimenter(user: Any, session_id: int) -> tuple[bool, Upstream | None]:
    """Async wrapper of the experimenter's check (roles and session in the database, port in Redis)."""
    return await sync_to_async(_lookup_experimenter, thread_sensitive=False)(user, session_id)


class ViewerProxy:
    """ASGI app for both protocols; mount it before Django (HTTP) and in the websocket routes."""

    def __init__(self) -> None:
        self._client: httpx.AsyncClient | None = None
        self._client_loop: asyncio.AbstractEventLoop | None = None

    def _http_client(self) -> httpx.AsyncClient:
        """One pooled client per event loop (its connections belong to the loop that opened them)."""
        loop = asyncio.get_running_loop()
        if self._client is None or self._client_loop is not loop:
            self._client, self._client_loop = httpx.AsyncClient(timeout=UPSTREAM_TIMEOUT_S), loop
        return self._client

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        path = scope.get("path", "")
        participant, experimenter = PATH_RE.match(path), EXPERIMENTER_PATH_RE.match(path)
        if participant is not None:
            rest, refusal = participant.group("rest"), FORBIDDEN
            known, where = await resolve(participant.group("token"))
        elif experimenter is not None:
            rest, refusal = experimenter.group("rest"), FORBIDDEN_EXPERIMENTER
            known, where = await resolve_experimenter(scope.get("user"), int(experimenter.group("session")))
        else:
            await self._http_reply(send, 404, b"Not found") if scope["type"] == "http" else \
                await send({"type": "websocket.close", "code": 4404})
            return
        if scope["type"] == "http":
            await self._http(scope, receive, send, known=known, where=where, rest=rest, refusal=refusal)
        elif scope["type"] == "websocket":
            await self._websocket(scope, receive, send, known=known, where=where)

    # --- HTTP --------------------------------------------------------------------------------
    @staticmethod
    async def _http_reply(send: Send, status: int, body: bytes,
                          headers: list[tuple[bytes, bytes]] | None = None) -> None:
        await send({"type": "http.response.start", "status": status,
                    "headers": (headers or []) + [(b"content-type", b"text/plain; charset=utf-8"),
                                                  (b"content-length", str(len(body)).encode())]})
        await send({"type": "http.response.body", "body": body})

    async def _http(self, scope: Scope, receive: Receive, send: Send, *, known: bool, where: Upstream | None,
                    rest: str | None, refusal: bytes = FORBIDDEN) -> None:
        while True:  # drain the request body (viser is GET-only)
            message = await receive()
            if message["type"] != "http.request" or not message.get("more_body"):
                break
        if not known:
            await self._http_reply(send, 403, refusal)
            return
        if rest is None:  # the client loads its files relative to the directory
            location = (scope["path"] + "/").encode()
            await send({"type": "http.response.start", "status": 301, "headers": [(b"location", location)]})
            await send({"type": "http.response.body", "body": b""})
            return
        if where is None:
            await self._http_reply(send, 404, NOT_RUNNING)
            return
        if scope.get("method", "GET") not in ("GET", "HEAD"):
            await self._http_reply(send, 405, b"Method not allowed")
            return
        query = scope.get("query_string", b"").decode("latin-1")
        url = f"http://{_netloc(where)}{rest}" + (f"?{query}" if query else "")
        headers = {k.decode("latin-1"): v.decode("latin-1") for k, v in scope.get("headers", [])
                   if k.lower() in (b"accept", b"accept-encoding", b"if-none-match", b"if-modified-since")}
        client = self._http_client()
        try:
            request = client.build_request("GET", url, headers=headers)
            upstream = await client.send(request, stream=True)
            try:
                raw_body = b"".join([chunk async for chunk in upstream.aiter_raw()])  # still gzip: pass through
            finally:
                await upstream.aclose()
        except httpx.HTTPError:
            await self._http_reply(send, 502, UPSTREAM_DOWN)
            return
        body = raw_body if scope.get("method") != "HEAD" else b""
        out = [(k.lower(), v) for k, v in upstream.headers.raw
               if k.lower() not in HOP_HEADERS and k.lower() != b"content-length"]
        out.append((b"content-length", str(len(raw_body)).encode()))
        out.append((b"cache-control", b"no-store"))
        await send({"type": "http.response.start", "status": upstream.status_code, "headers": out})
        await send({"type": "http.response.body", "body": body})

    # --- websocket ---------------------------------------------------------------------------
    async def _websocket(self, scope: Scope, receive: Receive, send: Send, *, known: bool,
                         where: Upstream | None) -> None:
        first = await receive()
        if first["type"] != "websocket.connect":
            return
        if not known:
            await send({"type": "websocket.close", "code": 4403})
            return
        if where is None:
            await send({"type": "websocket.close", "code": 4404})
            return
        upstream = await _connect_upstream(scope, where)
        if upstream is None:
            await send({"type": "websocket.close", "code": 1011})
            return
        accept: dict[str, Any] = {"type": "websocket.accept"}
        if upstream.subprotocol:
            accept["subprotocol"] = upstream.subprotocol
        await send(accept)
        try:
            await _relay(upstream, receive, send)
        finally:
            await upstream.close()
            try:
                await send({"type": "websocket.close", "code": 1000})
            except Exception:  # the browser is already gone
                pass


async def _connect_upstream(scope: Scope, where: Upstream) -> ClientConnection | None:
    """Open the websocket to the session's viser server, passing only ``viser-v*`` subprotocols on
    so client and server still check each other's version; None when viser cannot be reached."""
    import websockets
    from websockets.typing import Subprotocol

    protocols = [Subprotocol(p) for p in scope.get("subprotocols", []) if p.startswith("viser-")]
    try:
        return await websockets.connect(f"ws://{_netloc(where)}/", subprotocols=protocols or None,
                                        max_size=64 * 1024 * 1024, compression=None,
                                        open_timeout=UPSTREAM_TIMEOUT_S)
    except (TimeoutError, OSError, websockets.WebSocketException):
        return None


async def _browser_to_viser(upstream: ClientConnection, receive: Receive) -> None:
    """Forward the browser's messages (camera moves, clicks) to viser until the browser leaves."""
    while True:
        message = await receive()
        if message["type"] == "websocket.disconnect":
            return
        if message.get("bytes") is not None:
            await upstream.send(message["bytes"])
        elif message.get("text") is not None:
            await upstream.send(message["text"])


async def _viser_to_browser(upstream: ClientConnection, send: Send) -> None:
    """Forward viser's scene updates to the browser until viser closes the connection."""
    async for data in upstream:
        if isinstance(data, bytes):
            await send({"type": "websocket.send", "bytes": data})
        else:
            await send({"type": "websocket.send", "text": data})


async def _relay(upstream: ClientConnection, receive: Receive, send: Send) -> None:
    """Pump both directions at once and stop both as soon as either side ends, so a closed tab
    never leaves a viser connection open (and a stopped viser never leaves the tab waiting)."""
    tasks = [asyncio.ensure_future(_browser_to_viser(upstream, receive)),
             asyncio.ensure_future(_viser_to_browser(upstream, send))]
    done, pending = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    for task in pending:
        task.cancel()


viewer_proxy = ViewerProxy()
