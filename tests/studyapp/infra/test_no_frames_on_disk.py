"""Webcam frames never reach the disk: the embedded Redis keeps no snapshot and no append-only log."""

from __future__ import annotations

import os
import secrets

import redis as redis_py

from studyapp.infra.stack import Stack
from studyapp.live import state as live_state


def _files_containing(root, needle: bytes) -> list[str]:
    hits = []
    for dirpath, _, names in os.walk(root):
        for name in names:
            path = os.path.join(dirpath, name)
            try:
                with open(path, "rb") as f:
                    if needle in f.read():
                        hits.append(path)
            except OSError:
                continue
    return hits


def test_frames_pushed_through_the_embedded_redis_leave_nothing_in_var(tmp_path):
    var = tmp_path / "var"
    stack = Stack(env={**os.environ, "PERSONALAB_VAR_DIR": str(var)}, log_dir=var / "logs")
    sock = stack.start_redis()
    assert sock is not None
    frame = b"\xff\xd8JPEG-" + secrets.token_bytes(32) + b"-FRAME"
    try:
        r = redis_py.Redis(unix_socket_path=str(sock))
        assert r.config_get("save") == {"save": ""} and r.config_get("appendonly") == {"appendonly": "no"}
        for _ in range(5):
            live_state.push_frame(7, frame, r=r)
        assert live_state.pop_frame(7, 0.5, r=r) == frame
        live_state.push_frame(7, frame, r=r)  # one still waiting when the server stops
        r.close()
    finally:
        stack.stop()  # a clean shutdown is when a configured Redis would write its snapshot
    assert _files_containing(var, frame[8:40]) == []
    assert not list(var.rglob("*.rdb")) and not list(var.rglob("*.aof"))
