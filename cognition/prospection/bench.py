"""Planner latency on typical mid-game replanning (issue 4 goal: kairos p95 <= 20 ms).

`rollout` plays the plan-execute-replan loop the dispatcher runs, without a robot: it executes
each plan's first step with a perturbed real duration and an occasional change of the user's
perceived state, and replans every step, so the measured problems are the ones a game poses.
"""

from __future__ import annotations

import random
import statistics
import time
from collections.abc import Iterator
from dataclasses import dataclass, replace

from cognition.percentile import percentile
from cognition.perception.user_state import ATTENTIONS, EMOTIONS, UserState
from cognition.personality import STUDY_PERSONALITIES, Personality
from cognition.prospection.comfort import Comfort
from cognition.prospection.engines import EnhspEngine, KairosEngine, PlannerEngine
from cognition.prospection.prospection import Plan, PlanningState, Prospection

#: Safety bound on a rollout's steps (a game takes ~15-25).
MAX_STEPS = 80


@dataclass(frozen=True)
class Decision:
    """One replanning: the state planned from and the resulting plan."""

    state: PlanningState
    plan: Plan


def rollout(pro: Prospection, rng: random.Random, *, perception_rate: float = 0.2,
            ) -> Iterator[Decision]:
    """Replan before every step of one simulated game; yield each decision."""
    state = PlanningState(pro.initial_comfort(), 9, pro.robot_starts(), 0, pro.verbal, False)
    for _ in range(MAX_STEPS):
        if state.cells_left == 0 and not state.wrong_pending:
            return
        plan = pro.plan(state)
        yield Decision(state, plan)
        step = plan.first
        if step is None:
            return
        duration = step.duration_s * rng.uniform(0.7, 1.4)
        comfort = pro.after_action(state.comfort, step.action_id, duration,
                                   correction=step.correction)
        if rng.random() < perception_rate:
            user = UserState(rng.choice(EMOTIONS), rng.choice(ATTENTIONS), "sim")
            comfort = pro.after_perception(comfort, user)
        state = _advance(state, step.action_id, step.correction, comfort)


def _advance(state: PlanningState, action_id: str, correction: bool,
             comfort: Comfort) -> PlanningState:
    """The game-state effect of one executed step (mirrors the operators' predicates)."""
    new = replace(state, comfort=comfort)
    if correction:
        return replace(new, wrong_pending=False)
    if action_id in ("pick_place_precise", "pick_place_wrong"):
        return replace(new, cells_left=state.cells_left - 1, robot_turn=False,
                       human_notified=False,
                       wrong_pending=action_id == "pick_place_wrong")
    if action_id in ("tell_human_turn", "notify_turn_sound"):
        return replace(new, human_notified=True)
    if action_id == "human_turn":
        return replace(new, cells_left=state.cells_left - 1, robot_turn=True,
                       human_notified=False)
    if action_id == "replace_human":
        return replace(new, cells_left=state.cells_left - 1, robot_turn=True,
                       replacements_done=state.replacements_done + 1)
    return new


def _states(personalities: tuple[Personality, ...], seeds: int) -> list[
        tuple[Personality, bool, PlanningState]]:
    """Mid-game states: every decision of a rollout except the opening plan."""
    out = []
    for i, p in enumerate(personalities):
        for verbal in (True, False):
            for seed in range(seeds):
                rng = random.Random(1000 * i + 10 * seed + verbal)
                pro = Prospection(p, verbal=verbal, rng=rng)
                out += [(p, verbal, d.state) for d in list(rollout(pro, rng))[1:]]
    return out


def _time(engine: PlannerEngine, cases: list[tuple[Personality, bool, PlanningState]],
          seed: int) -> tuple[list[float], list[float]]:
    """Wall-clock and process-CPU milliseconds of each replanning.

    CPU time counts every thread of this process (kairos searches in its own), so it shows
    the work a replan needs even when a shared machine makes the wall clock wait for a core.
    """
    wall, cpu = [], []
    for p, verbal, state in cases:
        pro = Prospection(p, verbal=verbal, engine=engine, rng=random.Random(seed))
        start, start_cpu = time.perf_counter(), time.process_time()
        pro.plan(state)
        wall.append((time.perf_counter() - start) * 1000.0)
        cpu.append((time.process_time() - start_cpu) * 1000.0)
    return wall, cpu


def run_bench(quick: bool = False) -> dict[str, float]:
    """planner_p50_ms_kairos, planner_p95_ms_kairos, planner_p95_ms_enhsp (ms per replan).

    Extra keys: planner_p95_cpu_ms_kairos (CPU, load-independent), and the sample sizes.
    """
    personalities = STUDY_PERSONALITIES[::4] if quick else STUDY_PERSONALITIES
    cases = _states(personalities, 1 if quick else 2)
    kairos_ms, kairos_cpu = _time(KairosEngine(), cases, seed=7)
    sample = random.Random(3).sample(cases, min(len(cases), 3 if quick else 10))
    enhsp_ms, _ = _time(EnhspEngine(), sample, seed=7)
    return {
        "planner_p50_ms_kairos": round(statistics.median(kairos_ms), 3),
        "planner_p95_ms_kairos": round(percentile(kairos_ms, 0.95), 3),
        "planner_p95_ms_enhsp": round(percentile(enhsp_ms, 0.95), 3),
        "planner_p95_cpu_ms_kairos": round(percentile(kairos_cpu, 0.95), 3),
        "planner_replans_kairos": float(len(kairos_ms)),
        "planner_solves_enhsp": float(len(enhsp_ms)),
    }


if __name__ == "__main__":
    import json
    import sys

    print(json.dumps(run_bench(quick="--quick" in sys.argv)))
