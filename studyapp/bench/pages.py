"""``bench`` part ``pages``: p95 page latency with 50 participants answering at once.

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
from collections.abc import Callable, Iterator
from pathlib import Path

from studyapp.infra.config import BASE_DIR, var_dir_env

USERS = 50


def _free_port() -> int:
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
                port = _free_port()
                stack.start_daphne(port=port)
                yield f"http://127.0.0.1:{port}", prepared, module
            finally:
                stack.stop()


def run_bench(quick: bool = False) -> dict[str, float]:
    """Start the stack, prepare participants, let them all answer, report the latencies."""
    from studyapp.bench.load import run_users

    users = 10 if quick else USERS
    with private_stack("studyapp.bench.load", "prepare", str(users)) as (base, tokens, _):
        result = asyncio.run(run_users(base, tokens))
    summary = result.summary()
    return {"page_p95_ms_50_users": summary["page_p95_ms"], "autosave_p95_ms_50_users": summary["answer_p95_ms"],
            "page_errors": summary["errors"]}
