"""Both engines behind one interface, cross-checked on generated problems.

Each engine's plan is checked by our simulator and by kairos' VAL-semantics validator; where one
engine finds no plan the other must prove none too. ENHSP starts a JVM per solve (~1 s), so it
sees only a handful of the generated problems; kairos sees them all.
"""

import random
import shutil
from dataclasses import dataclass

import kairos
import pytest

from cognition.personality import Personality
from cognition.prospection import (
    Comfort,
    ComfortModel,
    EnhspEngine,
    KairosEngine,
    PlannerError,
    get_engine,
)
from cognition.prospection.engines import ERR_UNKNOWN_ENGINE, PlannerEngine
from cognition.prospection.model import DomainSpec, build_operators
from cognition.prospection.pddl import ProblemState, render_domain, render_problem
from cognition.prospection.simulate import simulate

MODEL = ComfortModel()
PERSONALITIES = ("C=1,A=-1", "C=-1,E=1", "E=-1,A=1", "C=-0.5,E=0.5,A=-1")


@dataclass(frozen=True)
class Case:
    spec: DomainSpec
    state: ProblemState
    domain: str
    problem: str
    solvable: bool | None   # by construction; None: a strict domain, either may be true


def scaled(person: Personality, magnitude: float) -> Comfort:
    """Comfort at `magnitude` on each expressed pole's side."""
    start = MODEL.initial(person)
    ratio = magnitude / (MODEL.threshold + MODEL.initial_margin)
    return Comfort(start.c * ratio, start.e * ratio, start.a * ratio)


def generated(count: int, seed: int) -> list[Case]:
    """Random personalities, comfort starts, cells left, conditions and domain variants.

    The relaxed domain with motivation always has a plan (test_properties); without
    motivational actions and a comfort already under the threshold nothing can raise it again
    (decay and offsets only), so those have none; the strict domain may go either way.
    """
    rng = random.Random(seed)
    cases = []
    for i in range(count):
        person = Personality.parse(rng.choice(PERSONALITIES))
        unsolvable = i % 4 == 3
        strict = i % 4 == 1
        spec = DomainSpec(person, rng.random() < 0.5, MODEL, motivational=not unsolvable,
                          strict=strict)
        magnitude = 4.0 if unsolvable else rng.choice((3.0, 5.5, 8.0))
        robot_turn = rng.random() < 0.5
        state = ProblemState(scaled(person, magnitude), rng.randint(1, 6), robot_turn,
                             rng.randint(0, 1), wrong_pending=robot_turn and rng.random() < 0.3)
        ops = build_operators(spec)
        cases.append(Case(spec, state, render_domain(spec, ops), render_problem(spec, state),
                          solvable=None if strict else not unsolvable))
    return cases


def check(engine: PlannerEngine, case: Case) -> bool:
    """Solve and validate; True if a plan was found."""
    return plan_value(engine, case) is not None


def plan_value(engine: PlannerEngine, case: Case) -> float | None:
    """Solve and validate; the plan's metric value (comfort deficit), None if no plan."""
    names = engine.solve(case.domain, case.problem)
    if names is None:
        return None
    ops = build_operators(case.spec)
    ours = simulate(case.spec, ops, case.state, names)
    assert ours.valid, (engine.name, ours.reason)
    plan = kairos.parse_plan("".join(f"({n})\n" for n in names))
    report = kairos.validate_plan(case.domain, case.problem, plan)
    assert report.valid, (engine.name, report.diagnostics)
    return ours.cost


def test_kairos_solves_every_solvable_case_and_proves_the_rest():
    outcomes = set()
    for case in generated(24, seed=11):
        found = check(KairosEngine(), case)
        outcomes.add(found)
        if case.solvable is not None:
            assert found is case.solvable, case.problem
    assert outcomes == {True, False}


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("java") is None, reason="ENHSP needs Java 17")
def test_kairos_and_enhsp_agree_on_generated_problems():
    cases = generated(8, seed=5)
    picked = ([c for c in cases if c.solvable][:2] + [c for c in cases if c.solvable is None][:1]
              + [c for c in cases if c.solvable is False][:1])
    assert len(picked) == 4
    kairos_engine, enhsp = KairosEngine(), EnhspEngine()
    for case in picked:
        found_k = check(kairos_engine, case)
        found_e = check(enhsp, case)
        assert found_k == found_e
        assert case.solvable is None or found_k is case.solvable


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("java") is None, reason="ENHSP needs Java 17")
def test_kairos_and_optimal_enhsp_agree_on_the_plan_value():
    """The metric is the comfort deficit: kairos' optimum equals ENHSP's proven optimum
    (A* + hrmax), so neither engine settles for a less comfortable plan."""
    cases = [c for c in generated(8, seed=5) if c.solvable is not False][:4]
    kairos_engine, enhsp = KairosEngine(), EnhspEngine(search="opt")
    values = [(plan_value(kairos_engine, c), plan_value(enhsp, c)) for c in cases]
    assert all(k is not None for k, _ in values)
    for k, e in values:
        assert e == pytest.approx(k, abs=1e-6)
    assert len({k for k, _ in values}) > 1   # different problems, different deficits


def test_get_engine_by_name_and_passthrough():
    assert get_engine("kairos").name == "kairos"
    assert get_engine("ENHSP").name == "enhsp"
    engine = KairosEngine()
    assert get_engine(engine) is engine


def test_unknown_engine_and_bad_pddl_raise_planner_error():
    with pytest.raises(PlannerError, match="unknown planner engine 'ff'"):
        get_engine("ff")
    assert "unknown planner engine" in ERR_UNKNOWN_ENGINE
    with pytest.raises(PlannerError, match="planner kairos failed"):
        KairosEngine().solve("(define (domain broken)", "(define (problem p))")
    with pytest.raises(PlannerError, match="unknown ENHSP search"):
        EnhspEngine(search="magic")


def test_kairos_caches_parsed_domains():
    case = generated(1, seed=2)[0]
    engine = KairosEngine()
    engine.solve(case.domain, case.problem)
    engine.solve(case.domain, case.problem)
    assert len(engine._domains) == 1


def test_enhsp_command_line_has_quick_start_flags():
    from cognition.prospection.engines import JVM_FLAGS, _quick_start_enhsp, class_archive

    planner, pending, archive = _quick_start_enhsp("wastar")
    cmd = planner._get_cmd("d.pddl", "p.pddl", "plan.txt")
    assert cmd[0] == "java" and list(JVM_FLAGS) == cmd[1:1 + len(JVM_FLAGS)]
    assert any(f.startswith(("-XX:SharedArchiveFile=", "-XX:ArchiveClassesAtExit="))
               for f in cmd)
    assert archive == class_archive() and (pending is None) == archive.exists()
    assert "-h" in cmd and "WAStar" in cmd
