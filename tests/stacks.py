"""A private PersonaLab stack for integration tests: its own var/ (SQLite file, Redis socket, models),
the bundled Redis, a Celery worker and daphne as subprocesses — what ``make run`` starts, via the
same ``studyapp.infra.stack.Stack``. The researcher's database and the machine's Redis are never used.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def free_port() -> int:
    """A loopback port nobody listens on right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class LiveStack:
    """Handles the tests need: where things are, and how to run code against the stack's database."""

    var: Path
    env: dict[str, str]
    port: int
    stack: Any

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def socket_path(self) -> Path:
        return self.var / "redis.sock"

    def run(self, args: list[str], timeout: float = 300) -> subprocess.CompletedProcess[str]:
        """Run this interpreter with `args` in the stack's environment; fail with its stderr."""
        proc = subprocess.run([sys.executable, *args], cwd=ROOT, env=self.env, capture_output=True, text=True,
                              timeout=timeout)
        assert proc.returncode == 0, proc.stderr[-3000:]
        return proc

    def manage(self, *args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
        return self.run(["manage.py", *args], timeout=timeout)

    def py(self, code: str, timeout: float = 120) -> Any:
        """Run Django code in the stack's environment; the code sets ``out`` (JSON-printed)."""
        script = "import django, json; django.setup()\n" + code + "\nprint('@@' + json.dumps(out))"
        line = [x for x in self.run(["-c", script], timeout).stdout.splitlines() if x.startswith("@@")][-1]
        return json.loads(line[2:])

    def worker(self) -> subprocess.Popen[bytes]:
        """The newest worker process (a test may kill it)."""
        return [p for name, p in self.stack.procs if name.startswith("worker")][-1]


@contextmanager
def private_stack(var: Path, *, env: Mapping[str, str] | None = None, concurrency: int = 2, beat: bool = False,
                  train_generator: bool = False, worker_timeout: float = 60.0,
                  plan: Any = None) -> Iterator[LiveStack]:
    """Migrate, optionally train a quick Personality Generator (so sessions use the model; without
    it they use the rule mapping, asked for by ``PERSONALAB_GENERATOR=rules``), start Redis, the
    workers and daphne; stop all. Workers: one serving every queue (`concurrency` processes), or
    with a ``plan`` (``infra.capacity.WorkerPlan``) one per queue as ``make run`` starts them."""
    from studyapp.infra.stack import Stack  # it reads the var dir from ``env``: os.environ stays untouched

    full = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
    full.update(PERSONALAB_VAR_DIR=str(var), PYTHONPATH=str(ROOT), DJANGO_SETTINGS_MODULE="studyapp.settings",
                CELERY_CONCURRENCY=str(concurrency), **(env or {}))
    if not train_generator:  # no model: the robot plays with the rule mapping, asked for explicitly
        full.setdefault("PERSONALAB_GENERATOR", "rules")
    stack = Stack(env=full, log_dir=var / "logs")
    live = LiveStack(var=var, env=full, port=free_port(), stack=stack)
    live.manage("migrate", "--verbosity", "0")
    if train_generator:
        live.manage("train_generator", "--quick", timeout=900)
    try:
        stack.start_redis()
        if plan is None:
            stack.start_worker(concurrency=concurrency, beat=beat, timeout=worker_timeout)
        else:
            stack.start_workers(plan, beat=beat, timeout=worker_timeout)
        stack.start_daphne(port=live.port)
        yield live
    finally:
        stack.stop()


def wait_for(predicate: Callable[[], Any], timeout: float, step: float = 0.25) -> Any:
    """Poll until ``predicate`` is truthy (returned) or the time is up (its last value)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    return predicate()


@contextmanager
def module_stack(var: Path, **kwargs: Any) -> Iterator[LiveStack]:
    """``private_stack`` with this process's ``PERSONALAB_VAR_DIR`` pointing at its var/ meanwhile
    (tests that import the app's helpers read it), restored afterwards."""
    from studyapp.infra.config import var_dir_env

    with var_dir_env(var), private_stack(var, **kwargs) as stack:
        yield stack
