"""The web server as the stack starts it serves requests side by side: while several autosaves are
stuck waiting for the database (another process holds SQLite's write lock), fresh requests are
still answered, and the stuck ones all complete once the lock is gone. A server that ran one request
at a time per process would leave the fresh requests queued behind the stuck ones."""

from __future__ import annotations

import asyncio
import fcntl
import os
import socket
import sqlite3
from pathlib import Path

import httpx
import pytest

from studyapp.bench.load import CSRF_RE, INSTRUMENT_RE, ITEM_RE, SESSION_RE, TRIVIAL_URL
from studyapp.bench.pages import private_stack
from tests.stacks import wait_for

pytestmark = pytest.mark.integration

STUCK = 5  # more than the stack's daphne processes (2): some process must run two at once
FRESH = 8


def _turn_taken(database: Path) -> bool:
    """Whether a server process holds the writers' turn (``sqlite_backend.turnstile``) right now."""
    fd = os.open(f"{database}-turnstile", os.O_RDWR | os.O_CREAT, 0o600)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)
    return False


async def _open_page(base: str, token: str) -> tuple[httpx.AsyncClient, dict]:
    client = httpx.AsyncClient(base_url=base, follow_redirects=True, timeout=120)
    page = (await client.get(f"/p/{token}/")).text
    assert CSRF_RE.search(page), page[:500]
    body = {"session": int(SESSION_RE.search(page).group(1)), "instrument": INSTRUMENT_RE.search(page).group(1),
            "answers": [{"item": ITEM_RE.findall(page)[0], "value": 3, "ms": 900}]}
    return client, body


async def _overlap(base: str, tokens: list[str], database: Path) -> tuple[list[int], list[int], bool]:
    opened = [await _open_page(base, t) for t in tokens]
    lock = sqlite3.connect(database, isolation_level=None)
    lock.execute("BEGIN IMMEDIATE")  # SQLite's write lock, held by a process outside the stack
    stuck = [asyncio.create_task(c.post(f"/p/{t}/answer/", json=body,
                                        headers={"X-CSRFToken": c.cookies.get("csrftoken", "")}))
             for t, (c, body) in zip(tokens, opened, strict=True)]
    try:
        assert await asyncio.to_thread(wait_for, lambda: _turn_taken(database), 30)  # an autosave is in a view
        await asyncio.sleep(1.0)  # let the others reach the server too
        async with httpx.AsyncClient(base_url=base, timeout=60) as fresh:
            answered = await asyncio.gather(*(fresh.get(TRIVIAL_URL, headers={"Connection": "close"})
                                              for _ in range(FRESH)))
        still_stuck = not any(t.done() for t in stuck)
    finally:
        lock.execute("ROLLBACK")
        lock.close()
    saved = await asyncio.gather(*stuck)
    for client, _ in opened:
        await client.aclose()
    return [r.status_code for r in answered], [r.status_code for r in saved], still_stuck


def test_fresh_requests_are_served_while_others_wait_for_the_database():
    with private_stack("studyapp.bench.load", "prepare", str(STUCK)) as (base, tokens, _):
        database = Path(os.environ["PERSONALAB_VAR_DIR"]) / "personalab.sqlite3"
        answered, saved, still_stuck = asyncio.run(_overlap(base, tokens, database))
    assert answered == [302] * FRESH
    assert still_stuck  # the fresh requests were answered while every autosave was still waiting
    assert saved == [200] * STUCK


def test_the_stack_starts_several_web_processes_on_one_socket(tmp_path: Path):
    from studyapp.infra.stack import Stack

    stack = Stack(env={**os.environ, "PERSONALAB_VAR_DIR": str(tmp_path), "WEB_CONCURRENCY": "3"},
                  log_dir=tmp_path / "logs")
    try:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        stack.start_daphne(port=port)
        daphnes = [p for name, p in stack.procs if name.startswith("daphne")]
        assert len(daphnes) == 3 and all(p.poll() is None for p in daphnes)
        assert httpx.get(f"http://127.0.0.1:{port}{TRIVIAL_URL}").status_code == 302
    finally:
        stack.stop()
