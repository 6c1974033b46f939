"""The SQLite file locked for several seconds mid-game (another process holds an exclusive
transaction): participant pages wait instead of failing (no 500), the worker's events wait and
are stored once, in order, and the game goes on to its end."""

from __future__ import annotations

import asyncio
import sqlite3
import threading
import time

import httpx
import pytest

from tests.faults.conftest import play_reconnecting, visible_seqs
from tests.integration.test_live_session import enroll, stored

pytestmark = pytest.mark.integration

LOCK_S = 6.0
#: Longer than the lock: a worker whose heartbeat waits for the lock is not taken for dead.
STACK_ENV = {"PERSONALAB_STALE_S": "30"}


def test_a_locked_database_gives_no_500s_and_loses_nothing(faulty):
    who = enroll(faulty, "faults-sqlite")
    token = who["token"]
    statuses: list[int] = []
    locked = threading.Event()
    held: list[float] = []

    def hold_lock() -> None:
        db = sqlite3.connect(faulty.var / "personalab.sqlite3", timeout=30, isolation_level=None)
        try:
            db.execute("BEGIN EXCLUSIVE")
            locked.set()
            t0 = time.monotonic()
            time.sleep(LOCK_S)
            held.append(time.monotonic() - t0)
            db.execute("ROLLBACK")
        finally:
            db.close()

    def browse_meanwhile() -> None:
        locked.wait(30)
        with httpx.Client(base_url=faulty.base_url, timeout=60) as client:
            for path in (f"/p/{token}/", f"/p/{token}/session/1/", f"/p/{token}/session/1/status/"):
                statuses.append(client.get(path).status_code)

    threads = [threading.Thread(target=hold_lock), threading.Thread(target=browse_meanwhile)]

    def lock_the_database() -> None:
        for t in threads:
            t.start()
        locked.wait(30)  # the move that follows is recorded while the file is locked

    seen = asyncio.run(play_reconnecting(faulty, token, fault_at_turn=2, fault=lock_the_database))
    for t in threads:
        t.join(60)
    assert held and held[0] >= LOCK_S
    assert len(statuses) == 3 and all(code < 500 for code in statuses), statuses
    assert seen["events"][-1]["payload"]["status"] == "questionnaire"
    data = stored(faulty, who["session"])
    assert data["status"] == "questionnaire" and data["attempt"] == 1
    seqs = [s for s, *_ in data["events"]]
    assert seqs == list(range(1, len(seqs) + 1))
    assert [e["seq"] for e in seen["events"]] == visible_seqs(data)  # the page holds its projection, whole
