"""``bench`` part ``first_start``: ``first_page_s_fresh``, from starting ``manage.py runstack`` on a
fresh ``var/`` (no database, no model) to the first 200 of the dashboard's login page.

What a researcher waits the first time they type ``make run``: migrate, seed, account, Redis, the
workers and daphne, with the Personality Generator's training queued in the background (it no
longer blocks the first page). The real training settings are used (``--quick`` does not change
them: the figure must not depend on training); the stack is stopped as soon as the page answers.
The first integration test of the first start (tests/studyapp/infra/test_first_start.py) runs the
same ``runstack_process``.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from studyapp.bench.pages import free_port
from studyapp.infra.config import BASE_DIR

FIRST_PAGE_TIMEOUT_S = 300.0
LOGIN_PATH = "/accounts/login/"
ERR_NO_PAGE = "runstack served no login page within {timeout:.0f} s; see {log}"


ADMIN_PASSWORD = "first-start-bench"


def runstack_env(var: Path, extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment of a private ``runstack``: its own var/, the embedded Redis and SQLite."""
    env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
    env.update(PERSONALAB_VAR_DIR=str(var), PYTHONPATH=str(BASE_DIR), DJANGO_SETTINGS_MODULE="studyapp.settings",
               PERSONALAB_ADMIN_USER="admin", PERSONALAB_ADMIN_PASSWORD=ADMIN_PASSWORD, **(extra or {}))
    return env


@contextmanager
def runstack_process(var: Path, port: int, extra: Mapping[str, str] | None = None) -> Iterator[subprocess.Popen[bytes]]:
    """``manage.py runstack`` on a private var/ and port, stopped (Ctrl-C, then its group) at exit;
    its output goes to ``<var>-runstack.log`` beside the var dir."""
    env = runstack_env(var, extra)
    log = open(var.parent / f"{var.name}-runstack.log", "wb")
    proc = subprocess.Popen([sys.executable, "manage.py", "runstack", "--port", str(port)], cwd=BASE_DIR, env=env,
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        yield proc
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        log.close()


def wait_first_page(port: int, proc: subprocess.Popen[bytes], timeout: float = FIRST_PAGE_TIMEOUT_S) -> float:
    """Poll the login page; the monotonic time of its first 200."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}{LOGIN_PATH}", timeout=5) as response:
                if response.status == 200:
                    return time.monotonic()
        except (OSError, urllib.error.URLError):
            pass
        time.sleep(0.1)
    raise RuntimeError(ERR_NO_PAGE.format(timeout=timeout, log="the runstack log beside the var dir"))


def run_bench(quick: bool = False) -> dict[str, float]:
    """One fresh first start, timed to its first page."""
    with tempfile.TemporaryDirectory(prefix="personalab-first-") as tmp:
        var, port = Path(tmp) / "var", free_port()
        started = time.monotonic()
        with runstack_process(var, port, {"PERSONALAB_EMBODIMENT": "text", "PERSONALAB_VIEWER": "0"}) as proc:
            first = wait_first_page(port, proc)
            model_absent = not (var / "models" / "generator" / "model.safetensors").exists()
    return {"first_page_s_fresh": round(first - started, 2), "first_page_model_absent": float(model_absent)}
