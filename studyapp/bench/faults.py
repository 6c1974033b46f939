"""``bench`` part ``faults``: ``interrupt_detect_s``, from a live worker ``kill -9`` mid-game to the
session's ``interrupted`` status reaching the monitor's overview group.

A private stack (bundled Redis, one worker per queue, SQLite file) in a temporary directory, with
the deployment's own liveness knobs (``PERSONALAB_HEARTBEAT_S``, ``PERSONALAB_STALE_S``; ``--quick``
shortens them): the figure is what an experimenter watching the monitor would wait. The measuring
side runs in a child process against the private stack (``python -m studyapp.bench.faults PGID``):
it launches a session, waits until the worker holds it, kills the worker's process group and
listens on the Channels group the monitor overview listens on.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from studyapp.infra.config import BASE_DIR

QUICK_ENV = {"PERSONALAB_HEARTBEAT_S": "1", "PERSONALAB_STALE_S": "4"}
CLAIM_TIMEOUT_S = 120.0
DETECT_TIMEOUT_S = 300.0


def run_bench(quick: bool = False) -> dict[str, float]:
    """Start the private stack, measure one kill → interrupted on the monitor, stop the stack."""
    from studyapp.infra.capacity import WorkerPlan
    from studyapp.infra.stack import Stack

    with tempfile.TemporaryDirectory(prefix="personalab-bench-") as tmp:
        env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
        env.update(PERSONALAB_VAR_DIR=tmp, PYTHONPATH=str(BASE_DIR), DJANGO_SETTINGS_MODULE="studyapp.settings",
                   PERSONALAB_EMBODIMENT="text", PERSONALAB_VIEWER="0", **(QUICK_ENV if quick else {}))
        subprocess.run([sys.executable, "manage.py", "migrate", "--verbosity", "0"], cwd=BASE_DIR, env=env,
                       check=True)
        stack = Stack(env=env, log_dir=Path(tmp) / "logs")
        try:
            stack.start_redis()
            stack.start_workers(WorkerPlan(live=1, jobs=1, maintenance=1), beat=True)
            live = [p for name, p in stack.procs if name == "worker-live"][-1]
            out = subprocess.run([sys.executable, "-m", "studyapp.bench.faults", str(live.pid)], cwd=BASE_DIR,
                                 env=env, capture_output=True, text=True, check=True,
                                 timeout=CLAIM_TIMEOUT_S + DETECT_TIMEOUT_S + 60)
        finally:
            stack.stop()
    return json.loads(out.stdout.strip().splitlines()[-1])


def _measure(worker_pgid: int) -> dict[str, float]:
    """In the child: launch, wait for the claim, kill the worker, time the monitor's interrupted."""
    import asyncio
    import signal

    from channels.layers import get_channel_layer
    from django.utils import timezone

    from studyapp.design import services
    from studyapp.live import bus, lifecycle
    from studyapp.models import Session, Study

    study = services.study_create(name="Fault bench", slug="fault-bench", seed=3, status=Study.Status.OPEN,
                                  sessions_per_participant=1, participants_per_condition=1)
    p = services.participant_enroll(study=study)
    p.consent_at = p.demographics_at = timezone.now()
    p.status = "active"
    p.save()
    session = lifecycle.session_launch(session=p.sessions.get())
    deadline = time.monotonic() + CLAIM_TIMEOUT_S
    while not Session.objects.filter(pk=session.pk).exclude(worker="").exists():
        if time.monotonic() > deadline:
            raise RuntimeError("no worker claimed the bench session")
        time.sleep(0.1)

    async def kill_and_watch() -> float:
        layer = get_channel_layer()
        channel = await layer.new_channel()
        await layer.group_add(bus.MONITOR_GROUP, channel)
        os.killpg(worker_pgid, signal.SIGKILL)
        t0 = time.monotonic()
        while True:
            left = DETECT_TIMEOUT_S - (time.monotonic() - t0)
            message = await asyncio.wait_for(layer.receive(channel), timeout=max(0.1, left))
            event = message.get("event", {})
            if message.get("session_id") == session.pk and event.get("kind") == "status" \
                    and event.get("payload", {}).get("status") == Session.Status.INTERRUPTED:
                return time.monotonic() - t0

    return {"interrupt_detect_s": round(asyncio.run(kill_and_watch()), 2)}


if __name__ == "__main__":
    import django

    django.setup()
    print(json.dumps(_measure(int(sys.argv[1]))))
