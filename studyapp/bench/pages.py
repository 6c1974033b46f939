"""``bench`` part ``pages``: p95 page latency with 50 and with 200 participants answering at once.

Two paces. The stress pace (the ``_50_users`` and ``_200_users`` keys, as measured since the issue was
filed): every participant opens their link within 5 s and answers an item every 0.5–2 s, a BFI-10
in about 12 s. The human pace (``_200_users_human_pace``): 2–6 s an item (a BFI-10 in about 40 s;
its authors designed it to take under a minute), the 200 arriving at their questionnaire within 30
s, as participants whose games end at different times would, still far denser than a study's steady
state.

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

from studyapp.bench import load
from studyapp.infra.config import BASE_DIR, var_dir_env

USERS = 50
MANY_USERS = 200
#: (seconds an item takes to read and answer, seconds within which the participants arrive)
STRESS_PACE = (load.STRESS_THINK_S, load.STRESS_ARRIVE_S)
HUMAN_PACE = ((2.0, 6.0), 30.0)
#: the human pace four times faster: a quick run's smoke test of that run, not its figure
QUICK_HUMAN_PACE = ((0.5, 1.5), 7.5)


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


def measure(users: int, pace: tuple[tuple[float, float], float] = STRESS_PACE) -> dict[str, float]:
    """``users`` participants at once on a fresh private stack, at ``pace``: the p95s (ms), the
    errors, and the CPU seconds the load generator (this process) and the server used meanwhile, so
    a client starving the server on a small machine shows in the figures."""
    think_s, arrive_s = pace
    with private_stack("studyapp.bench.load", "prepare", str(users)) as (base, tokens, _):
        server0, client0, wall0 = _server_cpu_s(), time.process_time(), time.perf_counter()
        summary = asyncio.run(load.run_users(base, tokens, ping=True, think_s=think_s, arrive_s=arrive_s)).summary()
        return {**summary, "wall_s": round(time.perf_counter() - wall0, 1),
                "client_cpu_s": round(time.process_time() - client0, 1),
                "server_cpu_s": round(_server_cpu_s() - server0, 1)}


def figures(summary: dict[str, float], label: str) -> dict[str, float]:
    """One run's keys (``label``: which run, e.g. ``50_users``): p95s (ms), each over the trivial
    view's, and where the CPU went."""
    floor = max(summary["trivial_p95_ms"], 1e-3)
    keys = {f"page_p95_ms_{label}": summary["page_p95_ms"],
            f"submit_p95_ms_{label}": summary["submit_p95_ms"],
            f"autosave_p95_ms_{label}": summary["answer_p95_ms"],
            f"trivial_p95_ms_{label}": summary["trivial_p95_ms"],
            f"page_p95_ratio_{label}": round(summary["page_p95_ms"] / floor, 2),
            f"submit_p95_ratio_{label}": round(summary["submit_p95_ms"] / floor, 2),
            f"autosave_p95_ratio_{label}": round(summary["answer_p95_ms"] / floor, 2),
            f"page_errors_{label}": summary["errors"]}
    for name in ("combined_page_p95_ms", "entry_p95_ms", "requests", "wall_s", "client_cpu_s", "server_cpu_s"):
        keys[f"{name}_{label}"] = summary[name]
    return keys


def run_bench(quick: bool = False) -> dict[str, float]:
    """50 participants, then 200, at the stress pace; 200 at the human pace (10, 20 and 20 when
    quick, the human pace sped up; the keys keep their names)."""
    from studyapp.bench import write_lock

    few, many = (10, 20) if quick else (USERS, MANY_USERS)
    human = QUICK_HUMAN_PACE if quick else HUMAN_PACE
    return {**figures(measure(few), "50_users"), **figures(measure(many), "200_users"),
            **figures(measure(many, human), "200_users_human_pace"),
            **write_lock.measure(txns=5 if quick else 20)}
