"""``bench`` part ``pages``: p95 page latency with 50 and with 200 participants answering at once.

Each participant also asks the trivial view (``/``: a Django redirect that reads nothing) while
answering, so ``page_p95_ratio_50_users`` compares the questionnaire page with the server's own
floor measured in the same run under the same load; ``write_lock`` measures the database's share.
A private stack (bundled Redis, daphne, SQLite file) in a temporary directory, so the researcher's
own database is never touched.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from studyapp.infra.config import BASE_DIR, var_dir_env

USERS = 50
MANY_USERS = 200


def free_port() -> int:
    """A loopback port nobody listens on right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def private_stack(*prepare: str) -> Iterator[tuple[str, object, Callable[..., object]]]:
    """A migrated temporary database, ``python -m <prepare…>`` run on it (its last stdout line is
    JSON), then Redis and daphne on it; yields the server's base URL, what prepare printed, and a
    function running ``python -m <args…>`` on that database (its JSON line) for checks afterwards."""
    from studyapp.infra.stack import Stack

    with tempfile.TemporaryDirectory(prefix="personalab-bench-") as tmp:
        env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
        env.update(PERSONALAB_VAR_DIR=tmp, PYTHONPATH=str(BASE_DIR), DJANGO_SETTINGS_MODULE="studyapp.settings")

        def manage(*args: str) -> str:
            out = subprocess.run([sys.executable, *args], cwd=BASE_DIR, env=env, capture_output=True, text=True,
                                 check=True)
            return out.stdout

        manage("manage.py", "migrate", "--verbosity", "0")
        def module(*args: str) -> object:
            return json.loads(manage("-m", *args).strip().splitlines()[-1])

        prepared = module(*prepare)
        stack = Stack(env=env, log_dir=Path(tmp) / "logs")
        with var_dir_env(tmp):
            try:
                stack.start_redis()
                port = free_port()
                stack.start_daphne(port=port)
                yield f"http://127.0.0.1:{port}", prepared, module
            finally:
                stack.stop()


def _server_cpu_s() -> float:
    """CPU seconds used so far by the web server processes this process started (the daphnes)."""
    import psutil

    total = 0.0
    for child in psutil.Process().children(recursive=True):
        with contextlib.suppress(psutil.Error):
            if "studyapp.infra.web" in " ".join(child.cmdline()):
                times = child.cpu_times()
                total += times.user + times.system
    return total


def measure(users: int) -> dict[str, float]:
    """``users`` participants at once on a fresh private stack: the p95s (ms), the errors, and the CPU
    seconds the load generator (this process) and the server used meanwhile, so a client starving
    the server on a small machine shows in the figures."""
    from studyapp.bench.load import run_users

    with private_stack("studyapp.bench.load", "prepare", str(users)) as (base, tokens, _):
        server0, client0, wall0 = _server_cpu_s(), time.process_time(), time.perf_counter()
        summary = asyncio.run(run_users(base, tokens, ping=True)).summary()
        return {**summary, "wall_s": round(time.perf_counter() - wall0, 1),
                "client_cpu_s": round(time.process_time() - client0, 1),
                "server_cpu_s": round(_server_cpu_s() - server0, 1)}


def figures(summary: dict[str, float], label: str) -> dict[str, float]:
    """One run's keys: p95s (ms), each over the trivial view's, and where the CPU went."""
    floor = max(summary["trivial_p95_ms"], 1e-3)
    keys = {f"page_p95_ms_{label}_users": summary["page_p95_ms"],
            f"submit_p95_ms_{label}_users": summary["submit_p95_ms"],
            f"autosave_p95_ms_{label}_users": summary["answer_p95_ms"],
            f"trivial_p95_ms_{label}_users": summary["trivial_p95_ms"],
            f"page_p95_ratio_{label}_users": round(summary["page_p95_ms"] / floor, 2),
            f"submit_p95_ratio_{label}_users": round(summary["submit_p95_ms"] / floor, 2),
            f"autosave_p95_ratio_{label}_users": round(summary["answer_p95_ms"] / floor, 2),
            f"page_errors_{label}_users": summary["errors"]}
    for name in ("combined_page_p95_ms", "entry_p95_ms", "requests", "wall_s", "client_cpu_s", "server_cpu_s"):
        keys[f"{name}_{label}_users"] = summary[name]
    return keys


def run_bench(quick: bool = False) -> dict[str, float]:
    """50 participants, then 200 (10 and 20 when quick; the keys keep their names)."""
    from studyapp.bench import write_lock

    few, many = (10, 20) if quick else (USERS, MANY_USERS)
    return {**figures(measure(few), "50"), **figures(measure(many), "200"),
            **write_lock.measure(txns=5 if quick else 20)}
