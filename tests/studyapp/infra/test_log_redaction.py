"""No participant token and no IP address in the access log or in any Django log line."""

from __future__ import annotations

import io
import logging
import os
import socket
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from studyapp.infra.log_redaction import ADDRESS_MARK, TOKEN_MARK, redact
from studyapp.infra.stack import Stack
from studyapp.infra.web import RedactedAccessLog

ROOT = Path(__file__).resolve().parents[3]
TOKEN = "Zq3-_kP9sV0aLmN2xYt8RwE4uIo6pA1sDfGhJkL7cVb"


@pytest.mark.parametrize(("line", "expected"), [
    (f"GET /p/{TOKEN}/session/1/", f"GET /p/{TOKEN_MARK}/session/1/"),
    (f"WSCONNECT /ws/p/{TOKEN}/session/", f"WSCONNECT /ws/p/{TOKEN_MARK}/session/"),
    (f"GET /x/?token={TOKEN}&a=1", f"GET /x/?token={TOKEN_MARK}&a=1"),
    (f"GET /login/?next=%2Fp%2F{TOKEN}%2F&x=%3Ftoken%3D{TOKEN}",
     f"GET /login/?next=%2Fp%2F{TOKEN_MARK}%2F&x=%3Ftoken%3D{TOKEN_MARK}"),
    ("from 192.168.1.20:5123", f"from {ADDRESS_MARK}:5123"),
    ("client ::1 and 2001:db8::8a2e:370:7334", f"client {ADDRESS_MARK} and {ADDRESS_MARK}"),
    ("at 05:30:12 on 18/Dec/2026:05:30:12", "at 05:30:12 on 18/Dec/2026:05:30:12"),
    ("GET /dashboard/studies/paper/", "GET /dashboard/studies/paper/"),
])
def test_redact(line, expected):
    assert redact(line) == expected


def test_access_log_lines_name_no_one():
    stream = io.StringIO()
    log = RedactedAccessLog(stream)
    log("http", "complete", {"client": "203.0.113.9:40222", "method": "GET", "path": f"/p/{TOKEN}/consent/",
                             "status": 200, "size": 512})
    log("websocket", "connected", {"client": "::1", "path": f"/ws/p/{TOKEN}/session/"})
    text = stream.getvalue()
    assert TOKEN not in text and "203.0.113.9" not in text and "::1" not in text
    assert f'"GET /p/{TOKEN_MARK}/consent/" 200 512' in text and text.count(ADDRESS_MARK) == 2


def test_the_stacks_daphne_logs_no_token_and_no_address(tmp_path):
    """The real web server as the stack starts it, for two requests, then stopped: its log names no one."""
    env = {**os.environ, "PERSONALAB_VAR_DIR": str(tmp_path / "var"), "PYTHONPATH": str(ROOT)}
    subprocess.run([sys.executable, str(ROOT / "manage.py"), "migrate", "-v0"], cwd=ROOT, env=env, check=True,
                   timeout=300)
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    stack = Stack(env=env)
    try:
        stack.start_daphne(port=port, workers=1)
        for path in (f"/p/{TOKEN}/consent/", f"/dashboard/?token={TOKEN}"):
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}{path}", timeout=30)
            except urllib.error.HTTPError:
                pass
    finally:
        stack.stop()
    text = (stack.log_dir / "daphne.log").read_text()
    assert f"/p/{TOKEN_MARK}/consent/" in text and f"token={TOKEN_MARK}" in text
    assert TOKEN not in text and "127.0.0.1" not in text


@pytest.mark.django_db
def test_django_request_warnings_are_redacted(client):
    """A mistyped link logs "Not Found: /p/…" through the settings' console handler, token blanked."""
    handler = next(h for h in logging.getLogger().handlers if type(h) is logging.StreamHandler)
    stream = io.StringIO()
    previous = handler.setStream(stream)
    try:
        assert client.get(f"/p/{TOKEN}/consent/").status_code == 404
    finally:
        handler.setStream(previous)
    assert f"/p/{TOKEN_MARK}/consent/" in stream.getvalue() and TOKEN not in stream.getvalue()
