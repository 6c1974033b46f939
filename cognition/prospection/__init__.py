"""Prospection (paper §3.4): numeric planning over personality comfort. FINAL API.

Usage by the dispatcher::

    from cognition.prospection import Prospection, PlanningState
    pro = Prospection(personality, verbal=True, engine="kairos", rng=random.Random(seed))
    comfort = pro.initial_comfort()                       # Comfort(c, e, a), signed
    robot_first = pro.robot_starts()                      # the study's dominance rule
    plan = pro.plan(PlanningState(comfort, cells_left=9, robot_turn=robot_first,
                                  replacements_done=0, verbal=True, wrong_pending=False,
                                  human_notified=False))
    step = plan.first      # PlanStep(action_id, kind, pole, expected_comfort, correction, ...)
    # execute step; then the model's feedback from what really happened:
    comfort = pro.after_action(comfort, step.action_id, duration_s, correction=step.correction)
    comfort = pro.after_perception(comfort, user_state)   # only a *changed* state has effect
    if failed or perception_changed or pro.needs_replan(step.expected_comfort, comfort):
        plan = pro.plan(new_state)
    pro.write_files(plan, session_dir)  # -> (domain.pddl, problem.pddl), plus a .plan file

PlanStep.action_id is a catalogue id (pick_place_precise, pick_place_wrong, replace_human,
tell_human_turn, notify_turn_sound, advise_robot_took_turn), "human_turn" (kind "human": wait
for the human's block), or "motivate_<POLE>" (kind "motivational", pole set: ask Episodic
Memory which Table 1 action; after_action accepts that Table 1 id). `correction=True` marks a
pick_place_precise that fixes the misplaced block (Embodiment.perform(..., correct=cell)).
A pick_place_wrong is always followed by its correction before the turn is handed over;
`wrong_pending=True` in a state (e.g. a block perceived misaligned) makes the plan fix it first.
Kinds: "task", "complementary", "motivational", "human".

Comfort is signed per trait (an L pole lives below -threshold), 0 for a neutral trait
(|w| < 1/3). No step of a plan takes a pole that is beyond the threshold under it; only if no
such plan exists (rare: poles at the threshold after a perception) `plan()` falls back to a
relaxed domain where a motivation may dip another pole briefly (`Plan.relaxed`).
Planning is deterministic for a given rng state (kairos searches to its optimality proof),
so the same seed gives the same game. `plan()` raises NoPlanError only if
the engine proves no plan exists (with motivational actions every consistent state has one),
PlannerError if the engine fails, PlanValidationError if its plan does not check out.

Modules: comfort (the dynamics and their constants), model (operators, costs, pruning),
bounds + pddl (PDDL 2.1 text), simulate (our validator), engines (kairos, ENHSP), dominance,
replan, prospection (this facade), bench (run_bench), __main__ (plan one state from the CLI).

The plan metric is the comfort deficit (README.md): pass Episodic Memory's reward shares
(`PlanningState(..., motivation_share=(("HC", memory.reward_share("HC", user)), ...))`) so
what the robot learned changes what it plans; `Plan.cost` is the deficit, `Plan.closing` the
metric's bookkeeping actions (in `ipc()`, never executed).

Additions to contracts.md (all with defaults, nothing removed): PlanningState.human_notified,
motivation_share; Plan.closing; Prospection(dominance_rule=) (jitter= removed: no random costs);
PlanStep.correction / duration_s / pddl_action / motivational_pole; Plan.cost / relaxed / first /
action_ids() / to_dict() / ipc(); Prospection(threshold=None -> ComfortModel's 5.0, model=,
dominance_rule=); after_action(correction=); Prospection.needs_replan / below_threshold / domain /
problem / operators; write_files(stem=); NoPlanError; engines: PlannerEngine protocol,
KairosEngine, EnhspEngine, get_engine, PlannerError, PlannerTimeoutError.
"""

from cognition.prospection.comfort import Comfort, ComfortModel
from cognition.prospection.dominance import DOMINANCE_RULES, DominanceRule, robot_starts
from cognition.prospection.engines import (
    EnhspEngine,
    KairosEngine,
    PlannerEngine,
    PlannerError,
    PlannerTimeoutError,
    get_engine,
)
from cognition.prospection.prospection import (
    NoPlanError,
    Plan,
    PlanningState,
    PlanStep,
    Prospection,
)
from cognition.prospection.replan import REPLAN_TOLERANCE, needs_replan
from cognition.prospection.simulate import PlanValidationError

__all__ = [
    "DOMINANCE_RULES",
    "REPLAN_TOLERANCE",
    "Comfort",
    "ComfortModel",
    "DominanceRule",
    "EnhspEngine",
    "KairosEngine",
    "NoPlanError",
    "Plan",
    "PlanStep",
    "PlanValidationError",
    "PlannerEngine",
    "PlannerError",
    "PlannerTimeoutError",
    "PlanningState",
    "Prospection",
    "get_engine",
    "needs_replan",
    "robot_starts",
]
