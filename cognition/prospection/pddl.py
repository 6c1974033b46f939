"""PDDL 2.1 numeric domain and problem texts generated from the operator table.

Comfort fluents are signed (`comfort_c`, `comfort_e`, `comfort_a`, only for expressed poles), so a
researcher opening the files sees the paper's picture: a disagreeable robot's A comfort must stay
at or below -Th. All numbers are literals rounded to `DIGITS`; the simulator compares against the
very same rounded bounds (`bounds.py`, stored on each operator), so validation is exact.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from cognition.personality import Personality, trait_of
from cognition.prospection.bounds import DIGITS, NumericBound, fluent, num, threshold_bound
from cognition.prospection.comfort import Comfort
from cognition.prospection.model import (
    PREDICATES,
    ROBOT_TURN,
    SETTLED,
    DomainSpec,
    Operator,
    misplaces,
)

TOTAL_COST = "total-cost"


def domain_name(spec: DomainSpec) -> str:
    """E.g. personalab_hc_la_speaking; neutral personalities get "neutral"."""
    label = re.sub(r"[^a-z0-9]+", "_", spec.personality.label.lower())
    condition = "speaking" if spec.verbal else "not_speaking"
    return f"personalab_{label}_{condition}{'' if spec.strict else '_relaxed'}"


def render_domain(spec: DomainSpec, operators: tuple[Operator, ...]) -> str:
    """The numeric domain: predicates of the turn structure, comfort fluents, operators."""
    return domain_template(spec, operators).render(operators)


@dataclass(frozen=True)
class DomainTemplate:
    """A domain rendered once with cost placeholders; `render` picks operators and costs.

    Replanning draws fresh costs and prunes dominated operators every call; filling the
    template costs a few string operations instead of a full rendering.
    """

    header: str
    actions: Mapping[str, str]

    def render(self, operators: tuple[Operator, ...]) -> str:
        body = [self.actions[op.name].replace(_cost_slot(op.name), num(op.cost))
                for op in operators]
        return self.header + "\n".join(body) + "\n)\n"


def domain_template(spec: DomainSpec, operators: tuple[Operator, ...]) -> DomainTemplate:
    """The template for a spec; `operators` must be the full (unpruned) table."""
    p = spec.personality
    functions = [fluent(trait_of(pole)) for pole in p.poles()]
    functions += ["cells_left", "replacements", TOTAL_COST]
    header = [
        f"; PersonaLab Prospection domain for {p.as_text()} ({p.label}),"
        f" {'Speaking' if spec.verbal else 'Not-Speaking'} condition.",
        f"; Threshold {num(spec.model.threshold)}: every expressed pole keeps |comfort| >= it.",
        f"; Metric: comfort deficit below {num(spec.model.comfortable)} at the end (settle_*"
        f" tiers of {num(spec.model.tier_step)}) + each motivation's expected shortfall.",
        *([] if spec.strict else
          ["; Relaxed: a motivation may push another pole under the threshold (the strict"
           " domain has no plan from this state)."]),
        *([] if misplaces(p) else
          ["; pick_place_wrong left out: dominated by pick_place_precise unless the robot is LC."]),
        f"(define (domain {domain_name(spec)})",
        "  (:requirements :strips :negative-preconditions :disjunctive-preconditions"
        " :numeric-fluents :action-costs)",
        "  (:predicates " + " ".join(f"({q})" for q in PREDICATES) + ")",
        "  (:functions " + " ".join(f"({f})" for f in functions) + ")",
    ]
    return DomainTemplate(
        header="\n".join(header) + "\n",
        actions=MappingProxyType({op.name: _render_operator(spec, op, operators)
                                  for op in operators}),
    )


def _cost_slot(name: str) -> str:
    return f"@cost:{name}@"


def _render_operator(spec: DomainSpec, op: Operator, operators: tuple[Operator, ...]) -> str:
    pre: list[str] = [f"({q})" if v else f"(not ({q}))" for q, v in op.requires.items()]
    if op.needs_cell:
        pre.append("(>= (cells_left) 1)")
    if op.needs_done:
        pre += ["(<= (cells_left) 0)", "(not (wrong_pending))"]
    if op.replaces:
        pre.append(f"(<= (replacements) {spec.model.max_replacements - 1})")
    pre += [b.pddl() for b in op.guards]
    eff: list[str] = [f"({q})" if v else f"(not ({q}))" for q, v in op.sets.items()]
    if op.cells_delta:
        eff.append(f"(decrease (cells_left) {-op.cells_delta})")
    if op.replaces:
        eff.append("(increase (replacements) 1)")
    for pole in spec.personality.poles():
        trait = trait_of(pole)
        d = round(op.comfort_delta.get(trait, 0.0), DIGITS)
        if d > 0:
            eff.append(f"(increase ({fluent(trait)}) {num(d)})")
        elif d < 0:
            eff.append(f"(decrease ({fluent(trait)}) {num(-d)})")
    eff.append(f"(increase ({TOTAL_COST}) {_cost_slot(op.name)})")
    return (
        f"  ; {op.kind} -> {op.action_id}, {num(op.duration_s)} s\n"
        f"  (:action {op.name}\n"
        f"    :parameters ()\n"
        f"    :precondition (and {' '.join(pre)})\n"
        f"    :effect (and {' '.join(eff)}))"
    )


@dataclass(frozen=True)
class ProblemState:
    """The slice of the world a problem needs (mirrors prospection.PlanningState)."""

    comfort: Comfort
    cells_left: int
    robot_turn: bool
    replacements_done: int
    wrong_pending: bool
    human_notified: bool = False


def initial_atoms(spec: DomainSpec, state: ProblemState) -> dict[str, bool]:
    """Truth of each predicate in the problem's initial state."""
    atoms = dict.fromkeys(PREDICATES, False)
    atoms.update({
        ROBOT_TURN: state.robot_turn,
        "human_notified": state.human_notified and not state.robot_turn,
        "wrong_pending": state.wrong_pending,
    })
    return atoms


def goal_bounds(spec: DomainSpec) -> tuple[NumericBound, ...]:
    """The comfort subgoal: every expressed pole beyond the threshold at the end."""
    return tuple(threshold_bound(pole, spec.model.threshold) for pole in spec.personality.poles())


def render_problem(spec: DomainSpec, state: ProblemState, name: str = "replan") -> str:
    """The problem: current comfort and board; goal = board full, nothing to fix, comfort kept."""
    p: Personality = spec.personality
    init = [f"({q})" for q, v in initial_atoms(spec, state).items() if v]
    init += [f"(= ({fluent(trait_of(pole))}) {num(state.comfort.get(trait_of(pole)))})"
             for pole in p.poles()]
    init += [
        f"(= (cells_left) {state.cells_left})",
        f"(= (replacements) {state.replacements_done})",
        f"(= ({TOTAL_COST}) 0)",
    ]
    goal = ["(<= (cells_left) 0)", "(not (wrong_pending))"] + [b.pddl() for b in goal_bounds(spec)]
    goal += [f"({SETTLED[trait_of(pole)]})" for pole in p.poles()]
    turn = "robot" if state.robot_turn else (
        "human (notified)" if state.human_notified else "human (not yet notified)")
    return "\n".join([
        f"; {p.label} robot, {state.cells_left} cells left, {turn}'s turn,"
        f" {state.replacements_done} replacements done"
        f"{', a misplaced block to fix' if state.wrong_pending else ''}.",
        "; Goal: board complete, nothing to fix, every expressed pole beyond the threshold;"
        " minimise the comfort deficit (each pole's settle_* tier below its comfortable level,"
        " plus what each motivation is expected not to restore).",
        f"(define (problem {name}) (:domain {domain_name(spec)})",
        "  (:init " + " ".join(init) + ")",
        "  (:goal (and " + " ".join(goal) + "))",
        f"  (:metric minimize ({TOTAL_COST})))",
    ]) + "\n"
