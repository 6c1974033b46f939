"""``bench`` part ``pages``, the database's share: SQLite writers contending for the write lock.

Two processes of 25 threads each (as two daphne processes serving 50 participants) run short write
transactions like an autosave's (BEGIN IMMEDIATE, a read, an insert, a millisecond of work,
COMMIT), once waiting in SQLite's busy handler (it sleeps and retries) and once queueing in the
backend's turnstile, both at the same moment on two files, so a shared machine's load falls on both
alike. The p95 of a transaction, from asking for the lock to COMMIT, is what a page waits for it.
"""

from __future__ import annotations

import multiprocessing
import random
import sqlite3
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from cognition.percentile import percentile
from studyapp.infra.sqlite_backend.turnstile import Turnstile

PROCESSES, THREADS = 2, 25
WORK_S = 0.001  # the ORM's Python inside an autosave's transaction
THINK_S = (0.05, 0.5)


def _writer(db: str, queued: bool, out: list[float], seed: int, txns: int) -> None:
    rng = random.Random(seed)
    conn = sqlite3.connect(db, timeout=30, isolation_level=None)
    turn = Turnstile(db) if queued else None
    for _ in range(txns):
        time.sleep(rng.uniform(*THINK_S))
        t0 = time.perf_counter()
        if turn is not None:
            turn.enter()
        conn.execute("BEGIN IMMEDIATE")
        conn.execute("SELECT count(*) FROM answer WHERE k = ?", (seed,)).fetchone()
        conn.execute("INSERT INTO answer (k, v) VALUES (?, ?)", (seed, "x" * 200))
        end = time.perf_counter() + WORK_S
        while time.perf_counter() < end:
            pass
        conn.execute("COMMIT")
        if turn is not None:
            turn.leave()
        out.append((time.perf_counter() - t0) * 1000)
    conn.close()


def _process(db: str, queued: bool, txns: int, index: int, results: Any) -> None:
    out: list[float] = []
    threads = [threading.Thread(target=_writer, args=(db, queued, out, index * 100 + i, txns))
               for i in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    results.put((queued, out))


def _create(db: Path) -> None:
    conn = sqlite3.connect(db)
    conn.execute("PRAGMA journal_mode=WAL")
    conn.execute("CREATE TABLE answer (k INTEGER, v TEXT)")
    conn.commit()
    conn.close()


def measure(txns: int = 20) -> dict[str, float]:
    """Both ways at once; the p95 (ms) of a write transaction under each."""
    ctx = multiprocessing.get_context("spawn")
    results = ctx.Queue()
    with tempfile.TemporaryDirectory(prefix="personalab-writes-") as tmp:
        dbs = {False: Path(tmp) / "busy.sqlite3", True: Path(tmp) / "turnstile.sqlite3"}
        for db in dbs.values():
            _create(db)
        procs = [ctx.Process(target=_process, args=(str(db), queued, txns, i, results))
                 for queued, db in dbs.items() for i in range(PROCESSES)]
        for p in procs:
            p.start()
        latencies: dict[bool, list[float]] = {False: [], True: []}
        for _ in procs:
            queued, out = results.get()
            latencies[queued] += out
        for p in procs:
            p.join()
    return {"write_p95_ms_busy_handler": round(percentile(latencies[False], 0.95), 1),
            "write_p95_ms_turnstile": round(percentile(latencies[True], 0.95), 1),
            "write_max_ms_busy_handler": round(max(latencies[False]), 1),
            "write_max_ms_turnstile": round(max(latencies[True]), 1)}
