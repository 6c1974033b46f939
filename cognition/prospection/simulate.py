"""Plan simulation and validation over the operator table (our own numeric VAL).

The dispatcher needs each step's expected comfort, and tests need to know a planner's answer is
right; both come from replaying the plan on the same operators the PDDL was generated from,
checking every precondition (turn predicates, cells, replacement counter, comfort bounds) and
the goal. kairos' own validator is an independent second check in the tests.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from cognition.personality import TRAITS, trait_of
from cognition.prospection.bounds import DIGITS, AnyOf, Guard, fluent
from cognition.prospection.comfort import Comfort
from cognition.prospection.model import SETTLED, WRONG_PENDING, DomainSpec, Operator
from cognition.prospection.pddl import ProblemState, goal_bounds, initial_atoms

#: Slack for float sums against bounds (literals have 4 decimals; sums drift ~1e-12).
TOLERANCE = 1e-6

ERR_UNKNOWN_STEP = "step {index}: {name!r} is not an action of this domain"
ERR_PRECONDITION = "step {index}: {name} not applicable: {reason}"
ERR_GOAL = "plan ends without reaching the goal: {reason}"


class PlanValidationError(ValueError):
    """A plan that does not solve its problem; the message says which step and why."""


@dataclass(frozen=True)
class Simulation:
    """Comfort after each step, final cost, and the verdict."""

    comforts: tuple[Comfort, ...]
    cost: float
    valid: bool
    reason: str = ""
    operators: tuple[Operator, ...] = field(default=())


def _holds(bound: Guard, values: dict[str, float]) -> bool:
    if isinstance(bound, AnyOf):
        return any(_holds(b, values) for b in bound.options)
    x = values[bound.fluent]
    return x >= bound.value - TOLERANCE if bound.op == ">=" else x <= bound.value + TOLERANCE


def simulate(
    spec: DomainSpec, operators: Sequence[Operator], state: ProblemState, names: Sequence[str],
    *, check_goal: bool = True,
) -> Simulation:
    """Replay `names` from `state`; never raises, the verdict is in the result."""
    try:
        return _run(spec, tuple(operators), state, names, check_goal)
    except PlanValidationError as exc:
        return Simulation(comforts=(), cost=0.0, valid=False, reason=str(exc))


def validate(
    spec: DomainSpec, operators: Sequence[Operator], state: ProblemState, names: Sequence[str],
) -> Simulation:
    """Like `simulate` but raises PlanValidationError for an invalid plan."""
    return _run(spec, tuple(operators), state, names, True)


def _run(
    spec: DomainSpec, operators: tuple[Operator, ...], state: ProblemState,
    names: Sequence[str], check_goal: bool,
) -> Simulation:
    by_name = {op.name: op for op in operators}
    atoms = initial_atoms(spec, state)
    poles = spec.personality.poles()
    # Start from the values the problem file states (rounded literals), as the planner does.
    comfort = Comfort(*(round(state.comfort.get(t), DIGITS) for t in TRAITS))
    values = {fluent(trait_of(p)): comfort.get(trait_of(p)) for p in poles}
    cells, replacements, cost = state.cells_left, state.replacements_done, 0.0
    comforts: list[Comfort] = []
    used: list[Operator] = []
    for index, name in enumerate(names):
        op = by_name.get(name)
        if op is None:
            raise PlanValidationError(ERR_UNKNOWN_STEP.format(index=index, name=name))
        reason = _violation(spec, op, atoms, values, cells, replacements)
        if reason:
            raise PlanValidationError(ERR_PRECONDITION.format(index=index, name=name,
                                                              reason=reason))
        atoms.update(op.sets)
        cells += op.cells_delta
        replacements += int(op.replaces)
        delta = {t: round(op.comfort_delta.get(t, 0.0), DIGITS)
                 for t in (trait_of(p) for p in poles)}
        for trait, d in delta.items():
            values[fluent(trait)] += d
        comfort = comfort.shifted(delta)
        cost += op.cost
        comforts.append(comfort)
        used.append(op)
    if check_goal:
        reasons = []
        if cells > 0:
            reasons.append(f"{cells} cells left")
        if atoms[WRONG_PENDING]:
            reasons.append("a misplaced block is not corrected")
        reasons += [f"{b.pddl()} fails" for b in goal_bounds(spec) if not _holds(b, values)]
        reasons += [f"pole {p} never settled" for p in poles if not atoms[SETTLED[trait_of(p)]]]
        if reasons:
            raise PlanValidationError(ERR_GOAL.format(reason="; ".join(reasons)))
    return Simulation(comforts=tuple(comforts), cost=round(cost, DIGITS), valid=True,
                      operators=tuple(used))


def _violation(
    spec: DomainSpec, op: Operator, atoms: dict[str, bool],
    values: dict[str, float], cells: int, replacements: int,
) -> str:
    """Why `op` is not applicable, or "" if it is."""
    for q, truth in op.requires.items():
        if atoms[q] != truth:
            return f"needs ({q}) {'true' if truth else 'false'}"
    if op.needs_cell and cells < 1:
        return "no cell left"
    if op.needs_done and (cells > 0 or atoms[WRONG_PENDING]):
        return "the board is not done"
    if op.replaces and replacements >= spec.model.max_replacements:
        return f"already replaced the human {replacements} times"
    for bound in op.guards:
        if not _holds(bound, values):
            return f"{bound.pddl()} fails with {_values_text(values)}"
    return ""


def _values_text(values: dict[str, float]) -> str:
    return ", ".join(f"{name}={x:.4f}" for name, x in values.items())


def applicable(spec: DomainSpec, operators: Sequence[Operator], state: ProblemState,
               ) -> tuple[Operator, ...]:
    """Operators applicable in `state` itself (a quick dead-end test before planning)."""
    ops = tuple(operators)
    atoms = initial_atoms(spec, state)
    values = {fluent(trait_of(p)): round(state.comfort.get(trait_of(p)), DIGITS)
              for p in spec.personality.poles()}
    return tuple(op for op in ops if not _violation(spec, op, atoms, values,
                                                    state.cells_left, state.replacements_done))
