"""The fault suite's stack and the faults it injects: real processes killed, restarted or locked.

Each test module gets its own private stack (bundled Redis, one worker per queue as ``make run``
starts them, daphne) with the text embodiment and short liveness bounds, so a fault is noticed in
seconds. Helpers here kill and restart the stack's own children by their process group only.
"""

from __future__ import annotations

import os
import signal
import subprocess
from collections.abc import Iterator

import pytest

from studyapp.infra.capacity import WorkerPlan
from tests.stacks import LiveStack, private_stack

FAULT_ENV = {"PERSONALAB_EMBODIMENT": "text", "PERSONALAB_HEARTBEAT_S": "1", "PERSONALAB_STALE_S": "4",
             "PERSONALAB_UNCLAIMED_S": "6", "PERSONALAB_VIEWER": "0"}
FAULT_PLAN = WorkerPlan(live=2, jobs=1, maintenance=1)


@pytest.fixture(scope="module")
def faulty(tmp_path_factory) -> Iterator[LiveStack]:
    """A private stack to break (module-scoped: the faults of one module share it)."""
    var = tmp_path_factory.mktemp("faultvar")
    with private_stack(var, beat=True, plan=FAULT_PLAN, env=FAULT_ENV) as stack:
        yield stack


def child(live: LiveStack, name: str) -> subprocess.Popen[bytes]:
    """The stack's newest child called ``name``."""
    return [p for n, p in live.stack.procs if n == name][-1]


def kill(live: LiveStack, name: str) -> None:
    """``kill -9`` one child's process group (the worker and its pool), and forget it."""
    proc = child(live, name)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    live.stack.procs[:] = [(n, p) for n, p in live.stack.procs if p is not proc]
