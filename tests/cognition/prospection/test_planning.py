"""Prospection.plan end to end with kairos: valid plans, goals, and personality in the choices."""

import random
from collections import Counter
from pathlib import Path

import kairos
import pytest

from cognition.personality import Personality
from cognition.prospection import (
    Comfort,
    NoPlanError,
    PlanningState,
    PlanValidationError,
    Prospection,
)
from cognition.prospection.bench import rollout
from cognition.prospection.pddl import ProblemState
from cognition.prospection.prospection import ERR_STATE
from cognition.prospection.simulate import simulate, validate

SEEDS = range(3)


def start_state(pro: Prospection, cells: int = 9) -> PlanningState:
    return PlanningState(pro.initial_comfort(), cells, pro.robot_starts(), 0, pro.verbal, False)


def executed(text: str, verbal: bool, seeds=SEEDS) -> Counter:
    """Counts of the first step of every replanning over whole simulated games."""
    counts: Counter = Counter()
    for seed in seeds:
        rng = random.Random(seed)
        pro = Prospection(Personality.parse(text), verbal=verbal, rng=rng)
        for decision in rollout(pro, rng):
            step = decision.plan.first
            if step is not None:
                counts["correction" if step.correction else step.action_id] += 1
    return counts


@pytest.mark.parametrize("text", ["C=1,A=-1", "C=-1,E=1", "E=-1,A=1", "C=0,E=0,A=0"])
@pytest.mark.parametrize("verbal", [True, False])
def test_plan_is_valid_for_kairos_validator_and_ours(text, verbal):
    pro = Prospection(Personality.parse(text), verbal=verbal)
    state = start_state(pro)
    plan = pro.plan(state)
    assert plan.engine == "kairos" and plan.steps
    problem = kairos.parse_problem(plan.pddl_problem, kairos.parse_domain(plan.pddl_domain))
    report = kairos.validate(problem, kairos.parse_plan(plan.ipc()))
    assert report.valid, report.diagnostics
    cells = sum(s.action_id in ("pick_place_precise", "pick_place_wrong", "replace_human",
                                "human_turn") and not s.correction for s in plan.steps)
    assert cells == 9
    final = plan.steps[-1].expected_comfort
    assert not pro.below_threshold(final)


def test_expected_comfort_matches_after_action_with_nominal_durations():
    pro = Prospection(Personality.parse("C=1,E=-1"), verbal=True)
    state = start_state(pro, cells=5)
    comfort = state.comfort
    for step in pro.plan(state).steps:
        comfort = pro.after_action(comfort, step.action_id, step.duration_s,
                                   correction=step.correction)
        assert comfort.c == pytest.approx(step.expected_comfort.c, abs=1e-3)
        assert comfort.e == pytest.approx(step.expected_comfort.e, abs=1e-3)


def test_comfort_below_threshold_makes_the_plan_start_by_motivating():
    pro = Prospection(Personality.parse("E=1,A=1"), verbal=True)
    state = PlanningState(Comfort(0.0, 3.0, 8.0), 6, True, 0, True, False)
    first = pro.plan(state).first
    assert first is not None and first.action_id == "motivate_HE"
    assert first.kind == "motivational" and first.motivational_pole == "HE"


def test_not_speaking_plans_never_contain_verbal_actions():
    counts = executed("E=1,A=-1", verbal=False, seeds=range(2))
    assert not {"tell_human_turn", "advise_robot_took_turn"} & set(counts)


def test_disagreeable_replaces_the_human_agreeable_never():
    assert executed("A=-1", True)["replace_human"] > executed("A=1", True)["replace_human"]
    assert executed("A=1", True)["replace_human"] == 0


def test_unscrupulous_places_wrongly_and_always_corrects():
    lc, hc = executed("C=-1", False), executed("C=1", False)
    assert lc["pick_place_wrong"] > hc["pick_place_wrong"] == 0
    assert lc["correction"] == lc["pick_place_wrong"]


def test_extrovert_tells_the_turn_aloud_introvert_uses_the_sound():
    he, le = executed("E=1", True), executed("E=-1", True)
    assert he["tell_human_turn"] > he["notify_turn_sound"]
    assert le["notify_turn_sound"] > le["tell_human_turn"]


def test_stronger_weight_motivates_more_often():
    assert executed("E=1", True)["motivate_HE"] > executed("E=0.5", True)["motivate_HE"]
    assert executed("A=-1", False)["motivate_LA"] > executed("A=-0.5", False)["motivate_LA"]


def test_wave_sound_makes_an_extrovert_motivate_more_in_not_speaking():
    assert executed("E=1", False)["motivate_HE"] > executed("E=1", True)["motivate_HE"]


def test_same_seed_same_plans():
    def plans(seed: int) -> list[tuple[str, ...]]:
        rng = random.Random(seed)
        pro = Prospection(Personality.parse("C=-1,A=-1"), verbal=True, rng=rng)
        return [d.plan.action_ids() for d in rollout(pro, rng)]

    assert plans(4) == plans(4)


def test_board_already_complete_gives_empty_plan():
    pro = Prospection(Personality.parse("C=1"), verbal=True)
    plan = pro.plan(PlanningState(pro.initial_comfort(), 0, True, 2, True, False))
    assert plan.steps == () and plan.first is None


def test_replanning_mid_human_turn_does_not_notify_again():
    pro = Prospection(Personality.parse("E=1"), verbal=True)
    state = PlanningState(pro.initial_comfort(), 4, False, 0, True, False, human_notified=True)
    ids = pro.plan(state).action_ids()
    assert ids[ids.index("human_turn") - 1] != "tell_human_turn" or ids.count("human_turn") > 1
    assert ids[0] in ("human_turn", "motivate_HE")


def test_invalid_state_is_rejected_with_a_clear_message():
    pro = Prospection(Personality.parse("C=1"), verbal=True)
    with pytest.raises(ValueError, match="cells_left=10"):
        pro.plan(PlanningState(pro.initial_comfort(), 10, True, 0, True, False))
    with pytest.raises(ValueError, match="replacements_done=3"):
        pro.plan(PlanningState(pro.initial_comfort(), 3, True, 3, True, False))
    assert "invalid planning state" in ERR_STATE


class NoPlanEngine:
    name = "none"

    def solve(self, domain: str, problem: str) -> list[str] | None:
        return None


class BadPlanEngine:
    name = "bad"

    def solve(self, domain: str, problem: str) -> list[str] | None:
        return ["human_turn"]       # not applicable: nobody told the human


def test_engine_without_plan_raises_no_plan_error():
    pro = Prospection(Personality.parse("C=1"), verbal=True, engine=NoPlanEngine())
    with pytest.raises(NoPlanError, match="no plan"):
        pro.plan(start_state(pro))


def test_invalid_engine_answer_is_caught_by_validation():
    pro = Prospection(Personality.parse("C=1"), verbal=True, engine=BadPlanEngine())
    with pytest.raises(PlanValidationError, match="human_turn not applicable"):
        pro.plan(PlanningState(pro.initial_comfort(), 3, False, 0, True, False))


def test_validator_reports_unmet_goal_and_unknown_steps():
    pro = Prospection(Personality.parse("C=1"), verbal=True)
    state = ProblemState(pro.initial_comfort(), 2, True, 0, False)
    spec, ops = pro.spec(), pro.operators()
    with pytest.raises(PlanValidationError, match="1 cells left"):
        validate(spec, ops, state, ["pick_place_precise", "notify_turn_sound"])
    assert not simulate(spec, ops, state, ["fly"]).valid
    assert validate(spec, ops, state,
                    ["pick_place_precise", "notify_turn_sound", "human_turn"]
                    + ["settle_hc_0"]).valid


def test_write_files_for_researchers(tmp_path: Path):
    pro = Prospection(Personality.parse("C=1,A=-1"), verbal=False)
    plan = pro.plan(start_state(pro, cells=4))
    domain_path, problem_path = pro.write_files(plan, tmp_path / "session")
    assert domain_path.read_text().startswith("; PersonaLab Prospection domain")
    assert "(:init" in problem_path.read_text()
    assert (tmp_path / "session" / "prospection.plan").read_text().count("\n(") >= 1


def test_strict_plans_never_dip_and_the_relaxed_fallback_is_flagged():
    pro = Prospection(Personality.parse("C=1,A=-1"), verbal=True)
    plan = pro.plan(PlanningState(Comfort(6.0, 0.0, -6.0), 5, True, 0, True, False))
    assert not plan.relaxed
    assert all(not pro.below_threshold(s.expected_comfort) for s in plan.steps)
    # two poles exactly at the threshold and one to restore: no strict plan exists
    stuck = Prospection(Personality.parse("C=-1,E=-1,A=-1"), verbal=True)
    plan = stuck.plan(PlanningState(Comfort(0.0, -5.0, -5.0), 2, True, 0, True, False))
    assert plan.relaxed and "_relaxed" in plan.pddl_domain
    assert not stuck.below_threshold(plan.steps[-1].expected_comfort)


@pytest.mark.parametrize("text", ["C=-1,E=1", "E=-1,A=-1", "C=1,A=1"])
def test_plan_steps_agree_with_the_catalogue_and_serialise(text):
    import json

    from cognition.actions import get_action
    from cognition.prospection.prospection import PLAN_ONLY_IDS

    pro = Prospection(Personality.parse(text), verbal=True, rng=random.Random(1))
    plan = pro.plan(start_state(pro))
    for step in plan.steps:
        if step.action_id in PLAN_ONLY_IDS:
            assert step.kind in ("human", "motivational")
            continue
        action = get_action(step.action_id)
        assert step.correction or (step.kind, step.pole) == (action.kind, action.pole)
    data = json.loads(json.dumps(plan.to_dict()))
    assert data["engine"] == "kairos" and len(data["steps"]) == len(plan.steps)
