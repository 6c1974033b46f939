"""Benchmarks of the simulated arm (keys from DESIGN.md, used by `manage.py bench`).

sim_realtime_factor_<level>: simulated seconds of one full pick-and-place (planning included)
per wall-clock second, at the 100/75/50 % velocity-and-acceleration levels.
board_perception_ms: median OpenCV pipeline time per frame of the board window (208×208 of the
320×240 camera since perception renders only its search window) on randomised scenes (rendering
excluded: a real camera delivers frames for free).
"""

from __future__ import annotations

import statistics
import time

from cognition.actions import get_action
from cognition.parameters import BehaviourParameters
from robot.board_check import run_trials
from robot.embodiment import PyBulletEmbodiment

LEVELS = {"100": "high", "75": "mid", "50": "low"}


def _pick_place_rtf(body: PyBulletEmbodiment, level: str, runs: int) -> float:
    params = BehaviourParameters(velocity=level, acceleration=level, amplitude="mid",  # type: ignore[arg-type]
                                 trajectory="direct")
    factors = []
    for seed in range(runs):
        body.reset(seed)
        t0 = time.perf_counter()
        result = body.perform(get_action("pick_place_precise"), params, cell=4)
        wall = time.perf_counter() - t0
        factors.append(result.duration_s / wall)
    return statistics.median(factors)


def run_bench(quick: bool = False) -> dict[str, float]:
    """Real-time factors per speed level and board perception latency."""
    body = PyBulletEmbodiment(seed=0)
    body.setup()
    try:
        runs = 1 if quick else 3
        out = {f"sim_realtime_factor_{pct}": round(_pick_place_rtf(body, level, runs), 2)
               for pct, level in LEVELS.items()}
        trials = run_trials(body, n=5 if quick else 30, seed=1)
        out["board_perception_ms"] = round(statistics.median(t.perception_ms for t in trials), 2)
    finally:
        body.close()
    return out


if __name__ == "__main__":
    import json

    print(json.dumps(run_bench()))
