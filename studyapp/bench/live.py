"""Benchmarks of live sessions, measured for real on this machine (``manage.py bench`` calls it).

- ``event_latency_p95_ms``: a stored event's trip from the worker side (``event_record``: row
  written, committed, sent through the Redis channel layer) to a participant's websocket in
  daphne, p95 over a stream of events. A private stack (bundled Redis + daphne) is started.
- ``viewer_hz_20_clients``: frames per second each of 20 websocket viewers really receives
  from a session's viser server while the arm moves (median over clients), counted by decoding
  viser's wire windows and reading the viewer's tick node.
- ``sessions_per_worker``: how many wall-paced PyBullet sessions one worker process can carry,
  = simulated seconds per CPU second with the viewer attached and the board perceived (camera
  + OpenCV) around every step, arm moving non-stop (a pessimistic bound: real sessions also
  wait for the participant). Celery's prefork pool gives each running session its own process,
  so set the worker's concurrency up to this figure per core.
"""

from __future__ import annotations

import asyncio
import json
import math
import os
import statistics
import tempfile
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from cognition.percentile import percentile

if TYPE_CHECKING:
    from studyapp.infra.stack import Stack


# --- viewer -------------------------------------------------------------------------------------
def _ticks_in(window: bytes, node: str) -> list[float]:
    """The viewer tick values inside one viser websocket window."""
    import msgspec
    import zstandard

    size = int.from_bytes(window[:8], "little")
    compressed = int.from_bytes(window[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(window[16:16 + compressed], max_output_size=size)
    payload = msgspec.msgpack.decode(inner)
    ticks: list[float] = []
    for message in payload.get("messages", ()):
        if isinstance(message, dict) and message.get("name") == node:
            value = message.get("value") if "value" in message else message.get("position")
            if isinstance(value, list | tuple) and value:
                ticks.append(float(value[0]))
            elif isinstance(message.get("updates"), dict) and "position" in message["updates"]:
                ticks.append(float(message["updates"]["position"][0]))
    return ticks


def bench_viewer(*, clients: int = 20, seconds: float = 5.0, frame_hz: float = 60.0) -> float:
    """Median frames/s received per client while frames arrive at ``frame_hz``."""
    from robot.embodiment import JOINT_ORDER
    from robot.viewer import SessionViewer

    viewer = SessionViewer()
    port = viewer.start()
    stop = threading.Event()

    def drive() -> None:
        n = 0
        while not stop.is_set():
            q = tuple(0.3 * math.sin(0.05 * n + i) for i in range(len(JOINT_ORDER)))
            viewer.on_embodiment_frame(q, {"R0": ((0.27 + 0.001 * (n % 100), -0.3, 0.02), (0, 0, 0, 1)),
                                           "hand": ((0.0, -1.0, 0.15), (0, 0, 0, 1))})
            n += 1
            stop.wait(1.0 / frame_hz)

    import subprocess
    import sys

    from studyapp.infra.config import BASE_DIR

    driver = threading.Thread(target=drive, daemon=True)
    driver.start()
    try:
        # The browsers' side runs in its own process, as real browsers would: decoding 20 streams
        # in the viewer's process would steal its interpreter and understate the rate.
        out = subprocess.run([sys.executable, "-m", "studyapp.bench.live", "--viewer-clients", str(port),
                              str(clients), str(seconds)], cwd=BASE_DIR, capture_output=True, text=True,
                             timeout=seconds + 60, check=True)
        rates = json.loads(out.stdout.strip().splitlines()[-1])
    finally:
        stop.set()
        driver.join(timeout=2)
        viewer.stop()
    return round(statistics.median(rates), 1) if rates else 0.0


def _viewer_clients(port: int, clients: int, seconds: float) -> list[float]:
    """Connect ``clients`` viewers and count the distinct frames each receives per second."""
    import viser
    import websockets

    from robot.viewer import TICK_NODE

    async def client(results: list[float]) -> None:
        url = f"ws://127.0.0.1:{port}/"
        async with websockets.connect(url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None,
                                      compression=None) as ws:
            seen: set[float] = set()
            start = time.monotonic() + 1.0  # skip the initial scene
            end = start + seconds
            while time.monotonic() < end:
                try:
                    data = await asyncio.wait_for(ws.recv(), timeout=max(0.1, end - time.monotonic()))
                except TimeoutError:
                    break
                if isinstance(data, bytes) and time.monotonic() >= start:
                    seen.update(_ticks_in(data, TICK_NODE))
            results.append(len(seen) / seconds)

    async def main() -> list[float]:
        results: list[float] = []
        await asyncio.gather(*(client(results) for _ in range(clients)))
        return results

    return asyncio.run(main())
# --- physics capacity ---------------------------------------------------------------------------
OBSERVATIONS_PER_STEP = 4


def bench_sessions_per_worker(*, sim_seconds: float = 20.0) -> float:
    """Simulated seconds per CPU second of one PyBullet session with its viewer attached."""
    from cognition.actions import get_action
    from cognition.parameters import BehaviourParameters
    from robot.embodiment import PyBulletEmbodiment
    from robot.viewer import SessionViewer

    viewer = SessionViewer()
    viewer.start()
    body = PyBulletEmbodiment(on_frame=viewer.on_embodiment_frame, realtime=False, seed=1)
    try:
        body.setup()
        params = BehaviourParameters(volume=None, amplitude="mid", velocity="mid", acceleration="mid",
                                     trajectory="direct")
        actions = ["pick_place_precise", "visible_move_horizontal", "pick_place_precise", "random_move"]
        cpu0, sim0 = time.process_time(), body.time_s
        cell, i = 0, 0
        while body.time_s - sim0 < sim_seconds and cell < 9:
            action = get_action(actions[i % len(actions)])
            if action.id == "pick_place_precise":
                body.perform(action, params, cell=cell, colour="R")
                cell += 2
            else:
                body.perform(action, params)
            for _ in range(OBSERVATIONS_PER_STEP):  # the Dispatcher looks at the board around each step
                body.observe_board()
            i += 1
        sim = body.time_s - sim0
        cpu = max(1e-6, time.process_time() - cpu0)
    finally:
        body.close()
        viewer.stop()
    return round(sim / cpu, 2)


# --- event latency ------------------------------------------------------------------------------
_SETUP = """
from django.utils import timezone
from studyapp.design import services
from studyapp.models import Study
study = services.study_create(name="bench", slug="bench-live", seed=1, status=Study.Status.OPEN,
                              sessions_per_participant=1, participants_per_condition=2)
p = services.participant_enroll(study=study)
p.consent_at = timezone.now(); p.demographics_at = timezone.now(); p.save()
print(json.dumps({"token": p.token, "session": p.sessions.get().pk}))
"""

_EMIT = """
import time
from studyapp.live.record import event_record
for i in range({n}):
    event_record(session_id={sid}, kind="reminder", payload={{"waited_s": float(i)}}, t=float(i))
    time.sleep({gap})
"""


def _bench_env(var: Path) -> dict[str, str]:
    """One environment for the migrate step, daphne and every Django child process, so they all
    share the throwaway var dir and none of them reaches the lab's database or Redis."""
    from studyapp.infra.config import BASE_DIR

    env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
    env.update(PERSONALAB_VAR_DIR=str(var), DJANGO_SETTINGS_MODULE="studyapp.settings",
               PYTHONPATH=str(BASE_DIR), WEB_CONCURRENCY="1")
    return env


def _run_django(code: str, env: dict[str, str], *, background: bool = False) -> Any:
    """Run ``code`` in a fresh Django process: the worker side lives in its own process, as in a
    real deployment. Returns the last stdout line as JSON, or the Popen when ``background``."""
    import subprocess
    import sys

    from studyapp.infra.config import BASE_DIR

    script = "import django, json; django.setup()\n" + code
    args = [sys.executable, "-c", script]
    if background:
        return subprocess.Popen(args, cwd=BASE_DIR, env=env, stdout=subprocess.DEVNULL)
    out = subprocess.run(args, cwd=BASE_DIR, env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _start_stack(stack: Stack, env: dict[str, str]) -> int:
    """Migrate the private database and start Redis and daphne; kept apart from the measurement so
    set-up time never counts. Returns daphne's port."""
    import socket
    import subprocess
    import sys

    from studyapp.infra.config import BASE_DIR

    subprocess.run([sys.executable, "manage.py", "migrate", "--verbosity", "0"], cwd=BASE_DIR, env=env,
                   check=True)
    stack.start_redis()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    stack.start_daphne(port=port)
    return port


async def _listen_latencies(port: int, who: dict[str, Any], env: dict[str, str], *, events: int,
                            gap_s: float) -> list[float]:
    """Connect as the participant, start the emitter and collect each event's trip in ms; the
    emitter starts only once the socket is open so no event is sent before anyone listens."""
    import websockets

    url = f"ws://127.0.0.1:{port}/ws/p/{who['token']}/session/"
    latencies: list[float] = []
    async with websockets.connect(url, additional_headers={"Origin": f"http://127.0.0.1:{port}"}) as ws:
        json.loads(await ws.recv())  # hello
        emitter = _run_django(_EMIT.format(n=events, sid=who["session"], gap=gap_s), env, background=True)
        deadline = time.monotonic() + 60 + events * gap_s * 3
        while len(latencies) < events and time.monotonic() < deadline:
            msg = json.loads(await asyncio.wait_for(ws.recv(), timeout=30))
            if msg.get("type") == "event" and "sent" in msg:
                latencies.append((time.time() - msg["sent"]) * 1000.0)
        emitter.wait(timeout=60)
    return latencies


def bench_event_latency(*, events: int = 200, gap_s: float = 0.02) -> float:
    """p95 ms from ``event_record`` (worker side, its own process) to the participant websocket."""
    from studyapp.infra.config import var_dir_env
    from studyapp.infra.stack import Stack

    var = Path(tempfile.mkdtemp(prefix="personalab-bench-"))
    env = _bench_env(var)
    stack = Stack(env=env, log_dir=var / "logs")
    with var_dir_env(var):
        try:
            port = _start_stack(stack, env)
            who = _run_django(_SETUP, env)
            latencies = asyncio.run(_listen_latencies(port, who, env, events=events, gap_s=gap_s))
            warm = latencies[5:] or latencies  # the first few include connection set-up
            return round(percentile(warm, 0.95), 1)
        finally:
            stack.stop()


def run_bench(quick: bool = False) -> dict[str, float]:
    """The three live-session figures (``quick`` shortens every measurement)."""
    out: dict[str, float] = {}
    out["event_latency_p95_ms"] = bench_event_latency(events=60 if quick else 200)
    out["viewer_hz_20_clients"] = bench_viewer(clients=20, seconds=2.0 if quick else 5.0)
    out["sessions_per_worker"] = math.floor(bench_sessions_per_worker(sim_seconds=6.0 if quick else 20.0))
    return out


if __name__ == "__main__":
    import sys

    if sys.argv[1:2] == ["--viewer-clients"]:
        print(json.dumps(_viewer_clients(int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]))))
    else:
        print(json.dumps(run_bench(quick="--quick" in sys.argv)))
