"""Benchmarks of the cognitive architecture (DESIGN.md bench keys).

game_decision_s: wall-clock seconds the mind spends deciding one whole game (planning, memory,
parameter and sentence generation, game logic), measured on headless games with the text
embodiment and simulated user, whose actions take simulated, not real, time. Games use the
live planner configuration (kairos with its latency budget), as sessions do.
Planner latency figures come from cognition.prospection.bench when it is present.

    python -m cognition.bench [--quick] [--no-planner]
"""

from __future__ import annotations

import json
import statistics
import sys
import time

from cognition.percentile import percentile
from cognition.personality import STUDY_PERSONALITIES
from cognition.play import build_game


def game_decisions(quick: bool = False) -> dict[str, float]:
    """Mean/p95 decision time per game and per step over study personalities x conditions."""
    personalities = STUDY_PERSONALITIES[::3] if quick else STUDY_PERSONALITIES
    seeds = range(1) if quick else range(2)
    per_game: list[float] = []
    per_step: list[float] = []
    per_game_cpu: list[float] = []  # robust to other processes sharing the cores
    for personality in personalities:
        for verbal in (True, False):
            for seed in seeds:
                game = build_game(personality, verbal=verbal, seed=seed, reproducible=False)
                start = time.perf_counter()
                cpu_start = time.process_time()
                steps = 0
                while game.dispatcher.step():
                    steps += 1
                elapsed = time.perf_counter() - start
                per_game_cpu.append(time.process_time() - cpu_start)
                per_game.append(elapsed)
                per_step.append(elapsed / max(steps, 1))
    return {
        "game_decision_s": round(statistics.mean(per_game), 4),
        "game_decision_p95_s": round(percentile(per_game, 0.95), 4),
        "game_decision_cpu_s": round(statistics.mean(per_game_cpu), 4),
        "game_decision_ms_per_step": round(1000 * statistics.mean(per_step), 3),
        "game_decision_games": float(len(per_game)),
    }


def run_bench(quick: bool = False, *, planner: bool = True) -> dict[str, float]:
    """planner_p50_ms_kairos, planner_p95_ms_kairos, planner_p95_ms_enhsp, game_decision_s."""
    figures: dict[str, float] = {}
    if planner:
        try:
            from cognition.prospection.bench import run_bench as planner_bench
        except ImportError:  # the planner's own bench is not there yet
            planner_bench = None
        if planner_bench is not None:
            try:
                figures.update(planner_bench(quick=quick))
            except Exception as exc:  # report what can be measured; say what could not
                print(f"planner bench failed: {exc!r}", file=sys.stderr)
    figures.update(game_decisions(quick=quick))
    return figures


if __name__ == "__main__":
    print(json.dumps(run_bench(quick="--quick" in sys.argv,
                               planner="--no-planner" not in sys.argv)))
