"""Where the broker, the database and the viewers live: derived from the environment only."""

from __future__ import annotations

import asyncio
import socket
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest

from studyapp.infra.config import redis_endpoint, var_dir, viewer_address
from studyapp.live import viewer_proxy


def test_embedded_default_needs_no_servers(tmp_path: Path):
    env = {"PERSONALAB_VAR_DIR": str(tmp_path)}
    assert var_dir(env) == tmp_path.resolve()
    endpoint = redis_endpoint(env)
    assert endpoint.embedded and endpoint.socket_path is not None
    assert endpoint.celery_url.startswith("redis+socket://") and endpoint.channels_host.startswith("unix://")


def test_redis_url_switches_to_scale_out(tmp_path: Path):
    endpoint = redis_endpoint({"PERSONALAB_VAR_DIR": str(tmp_path), "REDIS_URL": "redis://127.0.0.1:6379/3"})
    assert not endpoint.embedded and endpoint.celery_url == "redis://127.0.0.1:6379/3"


def test_viewers_stay_on_loopback_unless_the_lab_opens_them():
    assert viewer_address({}) == viewer_address({"PERSONALAB_VIEWER_BIND": "127.0.0.1"})
    assert viewer_address({}).bind == "127.0.0.1" and viewer_address({}).advertise == "127.0.0.1"
    assert viewer_address({"PERSONALAB_VIEWER_BIND": "::1"}).advertise == "::1"
    assert viewer_address({"PERSONALAB_VIEWER_BIND": "[::1]"}) == viewer_address({"PERSONALAB_VIEWER_BIND": "::1"})
    opened = viewer_address({"PERSONALAB_VIEWER_BIND": "0.0.0.0"})
    assert opened.bind == "0.0.0.0" and opened.advertise == socket.getfqdn()
    named = viewer_address({"PERSONALAB_VIEWER_BIND": "0.0.0.0", "PERSONALAB_VIEWER_HOST": "worker-2.lab"})
    assert named.advertise == "worker-2.lab"


class _Viser(BaseHTTPRequestHandler):
    def do_GET(self) -> None:  # noqa: N802 - http.server's spelling
        body = f"viser at {self.headers['Host']}{self.path}".encode()
        self.send_response(200)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args: object) -> None:
        pass


@pytest.fixture
def upstream():
    server = ThreadingHTTPServer(("127.0.0.1", 0), _Viser)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield server.server_address[1]
    server.shutdown()


def test_proxy_reaches_the_viewer_at_the_host_the_worker_advertised(upstream: int, monkeypatch):
    """A worker on another machine advertises its host name; the proxy goes there, not to loopback."""
    async def resolve(token: str):
        return True, ("localhost", upstream)

    monkeypatch.setattr(viewer_proxy, "resolve", resolve)
    sent: list[dict] = []

    async def receive():
        return {"type": "http.request", "body": b"", "more_body": False}

    async def send(message: dict) -> None:
        sent.append(message)

    scope = {"type": "http", "method": "GET", "path": "/p/tok/viewer/index.html", "headers": [], "query_string": b""}
    asyncio.run(viewer_proxy.ViewerProxy()(scope, receive, send))
    assert sent[0]["status"] == 200
    assert sent[1]["body"] == f"viser at localhost:{upstream}/index.html".encode()


def test_var_dir_env_points_at_a_private_var_and_restores(monkeypatch, tmp_path):
    import os

    from studyapp.infra.config import var_dir_env

    monkeypatch.delenv("PERSONALAB_VAR_DIR", raising=False)
    with var_dir_env(tmp_path):
        assert os.environ["PERSONALAB_VAR_DIR"] == str(tmp_path)
    assert "PERSONALAB_VAR_DIR" not in os.environ
    monkeypatch.setenv("PERSONALAB_VAR_DIR", "/elsewhere")
    try:
        with var_dir_env(tmp_path):
            raise RuntimeError
    except RuntimeError:
        pass
    assert os.environ["PERSONALAB_VAR_DIR"] == "/elsewhere"
