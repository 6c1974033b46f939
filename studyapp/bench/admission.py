"""``bench`` part ``admission``: ``admission_wait_p95_s``, the wait from pressing Start to the game
starting when twice as many participants arrive as there are session slots.

A private stack (bundled Redis, one worker per queue, daphne, SQLite file) with
``PERSONALAB_LIVE_CAPACITY`` slots; twice as many pilot participants (short games: headless, not
wall-paced, the text board) press Start at the same moment through the participant websocket, as
``static/js/session.js`` does: the ones in the waiting room keep their page open (asking again
every 5 s) and their game starts by itself when a slot frees. The wait of each is from its Start
to its ``running`` status event; the figure is the p95 over all arrivals (with 2 slots and 4
arrivals, the slowest: about two game lengths plus the hand-over). The measuring side runs in a
child process against the private stack (``python -m studyapp.bench.admission PORT N``).
"""

from __future__ import annotations

import asyncio
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from studyapp.infra.config import BASE_DIR

SLOTS = 2
ASK_AGAIN_S = 5.0          # session.js asks again this long after each "waiting"
GAME_TIMEOUT_S = 600.0
END_STATUSES = ("questionnaire", "completed", "aborted", "interrupted")
ERR_ENDED = "arrival {who}: the game ended {status!r} instead of reaching the questionnaire"


def run_bench(quick: bool = False) -> dict[str, float]:
    """Start the private stack with SLOTS live slots, let 2 × SLOTS participants arrive, stop it."""
    from studyapp.bench.pages import free_port
    from studyapp.infra.capacity import WorkerPlan
    from studyapp.infra.stack import Stack

    arrivals = 2 * SLOTS
    with tempfile.TemporaryDirectory(prefix="personalab-admission-") as tmp:
        env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
        env.update(PERSONALAB_VAR_DIR=tmp, PYTHONPATH=str(BASE_DIR), DJANGO_SETTINGS_MODULE="studyapp.settings",
                   PERSONALAB_EMBODIMENT="text", PERSONALAB_VIEWER="0", PERSONALAB_LIVE_CAPACITY=str(SLOTS),
                   PERSONALAB_GENERATOR="rules")
        subprocess.run([sys.executable, "manage.py", "migrate", "--verbosity", "0"], cwd=BASE_DIR, env=env,
                       check=True)
        stack, port = Stack(env=env, log_dir=Path(tmp) / "logs"), free_port()
        try:
            stack.start_redis()
            stack.start_workers(WorkerPlan(live=SLOTS, jobs=1, maintenance=1), beat=True)
            stack.start_daphne(port=port, workers=1)
            out = subprocess.run([sys.executable, "-m", "studyapp.bench.admission", str(port), str(arrivals)],
                                 cwd=BASE_DIR, env=env, capture_output=True, text=True, check=True,
                                 timeout=GAME_TIMEOUT_S * arrivals)
        finally:
            stack.stop()
    waits = json.loads(out.stdout.strip().splitlines()[-1])
    return {"admission_wait_p95_s": round(statistics.quantiles(waits, n=20, method="inclusive")[18], 2),
            "admission_wait_median_s": round(statistics.median(waits), 2),
            "admission_slots": float(SLOTS), "admission_arrivals": float(len(waits))}


def _legal_cell(board: str) -> int:
    from cognition.game import GamePlayer, parse_board

    cells = parse_board(board)
    legal = GamePlayer(cells).legal_cells("B")
    return legal[0] if legal else [i for i, c in enumerate(cells) if c is None][0]


async def _arrive(port: int, token: str) -> float:
    """One participant's page: Start, wait (asking again as the page does), play; the wait in s."""
    import websockets

    origin = f"http://127.0.0.1:{port}"
    async with websockets.connect(f"ws://127.0.0.1:{port}/ws/p/{token}/session/",
                                  additional_headers={"Origin": origin}) as ws:
        assert json.loads(await ws.recv())["type"] == "hello"
        await ws.send(json.dumps({"type": "sync", "last_seq": 0}))
        pressed, started = time.monotonic(), None
        await ws.send(json.dumps({"type": "start"}))
        asking: set[asyncio.Task[None]] = set()

        async def ask_again() -> None:  # in the background: the running event is timed as it arrives
            await asyncio.sleep(ASK_AGAIN_S)
            if started is None:
                await ws.send(json.dumps({"type": "start"}))

        while True:
            msg = json.loads(await asyncio.wait_for(ws.recv(), timeout=GAME_TIMEOUT_S))
            if msg["type"] == "waiting":
                task = asyncio.create_task(ask_again())
                asking.add(task)
                task.add_done_callback(asking.discard)
            if msg["type"] != "event":
                continue
            kind, payload = msg["kind"], msg["payload"]
            if kind == "status" and payload["status"] == "running" and started is None:
                started = time.monotonic()
            elif kind == "status" and payload["status"] in END_STATUSES:
                if payload["status"] not in ("questionnaire", "completed") or started is None:
                    raise RuntimeError(ERR_ENDED.format(who=token[:6], status=payload["status"]))
                return started - pressed
            elif kind == "turn" and payload["turn"] == "human":
                await ws.send(json.dumps({"type": "move", "cell": _legal_cell(payload["board"])}))


def _measure(port: int, arrivals: int) -> list[float]:
    """In the child: enroll the arrivals, let them all press Start at once, return their waits."""
    from studyapp.bench.live_load import prepare

    people = prepare(arrivals)

    async def everyone() -> list[Any]:
        return await asyncio.gather(*(_arrive(port, p["token"]) for p in people))

    return [round(w, 3) for w in asyncio.run(everyone())]


if __name__ == "__main__":
    print(json.dumps(_measure(int(sys.argv[1]), int(sys.argv[2]))))
