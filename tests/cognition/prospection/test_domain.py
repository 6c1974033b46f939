"""The generated PDDL: what it contains per personality and condition, and that planners read it."""

import kairos
import pytest

from cognition.actions import get_action
from cognition.personality import STUDY_PERSONALITIES, Personality
from cognition.prospection import PlanningState, Prospection
from cognition.prospection.comfort import ComfortModel
from cognition.prospection.model import DomainSpec, build_operators, operator_cost
from cognition.prospection.pddl import num, render_domain

VERBAL_OPERATORS = {"tell_human_turn", "advise_robot_took_turn"}


def operator_names(text: str, verbal: bool) -> set[str]:
    spec = DomainSpec(Personality.parse(text), verbal, ComfortModel())
    return {op.name for op in build_operators(spec)}


@pytest.mark.parametrize("personality", STUDY_PERSONALITIES, ids=lambda p: p.label)
def test_not_speaking_domain_has_no_verbal_action(personality):
    spec = DomainSpec(personality, False, ComfortModel())
    ops = build_operators(spec)
    assert not {op.name for op in ops} & VERBAL_OPERATORS
    for op in ops:
        if op.kind in ("task", "complementary"):
            assert not get_action(op.action_id).verbal
    assert "tell_human_turn" not in render_domain(spec, ops)


def test_speaking_domain_offers_the_verbal_turn_actions():
    assert VERBAL_OPERATORS <= operator_names("E=1,A=-1", True)


def test_motivational_operators_only_for_expressed_poles():
    names = operator_names("C=1,E=0,A=-1", True)
    assert {n for n in names if n.startswith("motivate_")} == {"motivate_hc", "motivate_la"}


def test_domain_has_comfort_fluents_threshold_guards_and_costs():
    pro = Prospection(Personality.parse("C=1,A=-1"), verbal=True)
    domain = pro.domain()
    assert "(comfort_c)" in domain and "(comfort_a)" in domain and "(comfort_e)" not in domain
    assert ":numeric-fluents" in domain and "(increase (total-cost)" in domain
    assert "(<= (comfort_a) -" in domain          # the disagreeable pole lives below -Th
    problem = pro.problem(PlanningState(pro.initial_comfort(), 9, True, 0, True, False))
    assert "(:metric minimize (total-cost))" in problem
    assert "(<= (cells_left) 0)" in problem and "(not (wrong_pending))" in problem
    assert "(>= (comfort_c) 5)" in problem and "(<= (comfort_a) -5)" in problem


@pytest.mark.parametrize("personality", STUDY_PERSONALITIES[::3], ids=lambda p: p.label)
@pytest.mark.parametrize("verbal", [True, False])
def test_kairos_and_unified_planning_parse_the_files(personality, verbal):
    from unified_planning.io import PDDLReader

    pro = Prospection(personality, verbal=verbal)
    domain = pro.domain()
    problem = pro.problem(PlanningState(pro.initial_comfort(), 9, pro.robot_starts(), 0,
                                        verbal, False))
    kairos.parse_problem(problem, kairos.parse_domain(domain))
    up_problem = PDDLReader().parse_problem_string(domain, problem)
    assert len(up_problem.actions) == len(pro.operators())


def kept_comfort(text: str, name: str) -> float:
    """|comfort| a step leaves the robot's poles (summed; positive: more comfortable)."""
    from cognition.prospection.comfort import pole_sign

    person = Personality.parse(text)
    model = ComfortModel()
    delta = model.delta(person, name, model.duration(name))
    return sum(pole_sign(p) * delta.get(p[1], 0.0) for p in person.poles())


@pytest.mark.parametrize(("text", "kinder", "harsher"), [
    ("A=-1", "replace_human", "human_turn"),
    ("C=-1", "pick_place_wrong", "pick_place_precise"),
    ("C=1", "pick_place_precise", "pick_place_wrong"),
    ("E=1", "tell_human_turn", "notify_turn_sound"),
    ("E=-1", "notify_turn_sound", "tell_human_turn"),
])
def test_personality_preferences_are_comfort(text, kinder, harsher):
    """What a robot prefers is what keeps it more comfortable, not an invented cost."""
    assert kept_comfort(text, kinder) > kept_comfort(text, harsher)


def test_ordinary_steps_cost_nothing_and_a_motivation_its_expected_shortfall():
    spec = DomainSpec(Personality.parse("C=1,A=-1"), True, ComfortModel(),
                      shares=(("HC", 0.8),))
    costs = {op.name: op.cost for op in build_operators(spec)}
    assert costs["pick_place_precise"] == costs["human_turn"] == 0.0
    assert costs["motivate_hc"] == pytest.approx(0.2 * spec.model.reward)
    assert costs["motivate_la"] == pytest.approx(0.5 * spec.model.reward)   # the prior
    assert costs["settle_hc_6"] == 0.0 and costs["settle_hc_0"] == spec.model.initial_margin
    assert operator_cost(spec, "replace_human") == 0.0


def test_only_a_disagreeable_robot_replaces_the_human():
    assert "replace_human" in operator_names("A=-1", True)
    assert "replace_human" not in operator_names("A=1,C=1", True)
    assert "replace_human" not in operator_names("C=-1", False)


def test_numbers_render_as_plain_pddl_literals():
    assert num(5.0) == "5" and num(-0.00001) == "0" and num(1.23456) == "1.2346"


def test_only_an_unscrupulous_robot_has_the_wrong_placement_in_its_domain():
    assert "pick_place_wrong" in operator_names("C=-1,E=1", True)
    assert "pick_place_wrong" not in operator_names("C=1,E=1", True)
    assert "pick_place_wrong" not in operator_names("C=0,A=-1", False)
    domain = Prospection(Personality.parse("C=1"), verbal=True).domain()
    assert "pick_place_wrong left out" in domain and "(:action pick_place_wrong" not in domain


def test_dominated_turn_notification_is_pruned_for_a_robot_without_e_pole():
    from cognition.prospection.model import prune

    spec = DomainSpec(Personality.parse("C=1,A=1"), True, ComfortModel())
    kept = {op.name for op in prune(spec, build_operators(spec))}
    assert "notify_turn_sound" in kept          # as cheap and shorter than telling aloud
    assert "tell_human_turn" not in kept
    assert "advise_robot_took_turn" not in kept  # pure cost without an E pole
    spec = DomainSpec(Personality.parse("E=1"), True, ComfortModel())
    assert {"tell_human_turn", "advise_robot_took_turn"} <= {
        op.name for op in prune(spec, build_operators(spec))}
