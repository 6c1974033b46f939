"""The planning model as data: operators with their conditions, effects and costs.

One table drives three consumers: the PDDL generator (`pddl.py`), the plan simulator/validator
(`simulate.py`) and the expected comfort of each plan step, so the planner, the prediction and
the check can never drift apart.

Turn structure (the game of paper §4.2): on the robot's turn it places a block (precisely, or
wrongly: a correction is then due before the turn is handed over), then hands the turn over
(aloud or with the wave sound) and the human places one; the robot may instead take the
human's turn (`replace_human`, at most `max_replacements` times) and, when Speaking, advise
the human it did. Every robot and human step keeps each expressed pole beyond the threshold
afterwards (the paper's subgoal, as a precondition); motivational actions can go anywhere but
only when a pole is within `motivation_window` of the threshold ("predicted to fall below").

The plan metric is stated in comfort (paper §3.4: "a sequence of actions that maximizes
comfortability"): minimise the comfort deficit, i.e. how far each expressed pole ends the game
below its comfortable level (threshold + initial margin, in `tier_step` steps: the `settle_*`
bookkeeping actions that close every plan), plus, for each motivational action, the comfort
Episodic Memory expects it *not* to restore (full reward - expected reward). Ordinary steps
cost nothing by themselves: what they do to comfort (decay, offsets) shows in the final
deficit. So personality shapes the plan only through comfort, and a motivation is planned
when what the memory expects it to restore outweighs that shortfall and the decay it costs.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType

from cognition.actions import CATALOGUE
from cognition.personality import Personality, trait_of
from cognition.prospection.bounds import (
    AnyOf,
    Guard,
    threshold_bound,
    under_bound,
    window_bound,
)
from cognition.prospection.comfort import ComfortModel, pole_sign

#: Slack added to the motivation window (comfort units).
WINDOW_MARGIN = 0.1

#: The reward share assumed for a pole no memory speaks for (an untrained memory's order).
PRIOR_SHARE = 0.5

#: Predicates of the turn structure (see module docstring).
ROBOT_TURN = "robot_turn"
NOTIFIED = "human_notified"
WRONG_PENDING = "wrong_pending"
JUST_REPLACED = "just_replaced"
GAME_OVER = "game_over"     # the board is done: only settle_* actions remain
SETTLED: Mapping[str, str] = MappingProxyType({t: f"settled_{t.lower()}" for t in "CEA"})
PREDICATES: tuple[str, ...] = (ROBOT_TURN, NOTIFIED, WRONG_PENDING, JUST_REPLACED, GAME_OVER,
                               *SETTLED.values())


@dataclass(frozen=True)
class Operator:
    """One ground PDDL action.

    `requires` maps predicates to the truth they need; `sets` to the truth they get.
    `guard` is "threshold" (every expressed pole must stay beyond the threshold after the
    action) or "window" (motivational: only when the pole's |comfort| is near the threshold).
    """

    name: str
    action_id: str
    kind: str
    pole: str | None
    duration_s: float
    requires: Mapping[str, bool]
    sets: Mapping[str, bool]
    comfort_delta: Mapping[str, float]
    cost: float
    guard: str = "threshold"
    cells_delta: int = 0
    needs_cell: bool = False
    replaces: bool = False
    correction: bool = False
    optional: bool = False      # no task effect: only worth doing for the comfort it brings
    needs_done: bool = False    # settle_*: the board is complete and nothing is left to fix
    guards: tuple[Guard, ...] = ()   # comfort preconditions, fixed on the full table


@dataclass(frozen=True)
class DomainSpec:
    """What a generated domain depends on: personality, condition, comfort model, options."""

    personality: Personality
    verbal: bool
    model: ComfortModel
    motivational: bool = True   # False: an ablation without motivational actions
    #: True: a motivation never pushes another pole under the threshold (unless it already
    #: is). Prospection falls back to False only for the rare state where that has no plan.
    strict: bool = True
    #: pole -> Episodic Memory's reward share in [0, 1] for motivating it in the perceived
    #: state (`EpisodicMemory.reward_share`); a pole not listed gets PRIOR_SHARE.
    shares: tuple[tuple[str, float], ...] = ()

    def share(self, pole: str) -> float:
        """The memory's reward share for motivating `pole`, clipped to [0, 1]."""
        return min(max(dict(self.shares).get(pole, PRIOR_SHARE), 0.0), 1.0)


def operator_cost(spec: DomainSpec, name: str) -> float:
    """Comfort a step is charged beyond what it does to the comfort fluents.

    A motivation: the comfort Episodic Memory does not expect it to restore, (1 - share) x
    reward. Every other step: nothing (its comfort effect shows in the final deficit).
    """
    if name.startswith("motivate_"):
        pole = name.removeprefix("motivate_").upper()
        return round((1.0 - spec.share(pole)) * spec.model.reward, 3)
    return 0.0


def motivation_window(spec: DomainSpec, pole: str, operators: tuple[Operator, ...]) -> float:
    """How close to the threshold a pole must be before motivating it is allowed.

    The largest |comfort| loss of any single step that may be *needed*, plus what the other
    poles' motivations take from it, plus a margin. Motivation may go before any step, so a
    needed step that would take the pole below the threshold always finds the pole within the
    window, with room left for the other poles to motivate first without pushing it under:
    no solvable state dead-ends, and motivation fires only when a fall below the threshold
    is predicted. A step is never needed when another step is
    applicable wherever it is and loses no more on any pole (`_substitutes`): an
    agreeable robot never *needs* to replace the human, an unscrupulous one never needs to
    place precisely. A tight window keeps the optimal search small.
    """
    trait = trait_of(pole)
    sign = pole_sign(pole)
    needed = _needed_steps(spec, operators)
    worst = max((-sign * op.comfort_delta.get(trait, 0.0) for op in needed), default=0.0)
    others = sum(max(-sign * op.comfort_delta.get(trait, 0.0), 0.0) for op in operators
                 if op.kind == "motivational" and op.pole != pole)
    return round(max(worst, 0.0) + others + WINDOW_MARGIN, 3)


def _losses(spec: DomainSpec, op: Operator) -> tuple[float, ...]:
    return tuple(max(-g, 0.0) for g in _gains(spec, op))


def _substitutes(spec: DomainSpec, a: Operator, b: Operator) -> bool:
    """`a` can replace `b` in any plan step for step: applicable wherever `b` is (it needs a
    subset of b's conditions, no more cells, no replacement counter) and loses no more
    comfort on any expressed pole."""
    return (
        a.kind != "motivational" and not a.replaces and (b.needs_cell or not a.needs_cell)
        and all(b.requires.get(q) == v for q, v in a.requires.items())
        and all(x <= y for x, y in zip(_losses(spec, a), _losses(spec, b), strict=True))
    )


def _needed_steps(spec: DomainSpec, operators: tuple[Operator, ...]) -> tuple[Operator, ...]:
    """Non-motivational steps without a substitute (ties keep the first one)."""
    steps = [op for op in operators if op.kind not in ("motivational", "settle")]

    def replaceable(i: int, b: Operator) -> bool:
        return any(
            j != i and _substitutes(spec, a, b)
            and not (_substitutes(spec, b, a) and j > i)
            for j, a in enumerate(steps)
        )

    return tuple(op for i, op in enumerate(steps) if not replaceable(i, op))


def misplaces(personality: Personality) -> bool:
    """Whether pick_place_wrong is in the domain: only for an unscrupulous (LC) robot.

    For any other robot a wrong placement plus its correction is strictly worse than placing
    precisely on every pole (no C gain, twice the decay) and costs more, so no optimal plan
    uses it; leaving it out also keeps the motivation window of HC tight.
    """
    return "LC" in personality.poles()


def replaces(personality: Personality) -> bool:
    """Whether replace_human is in the domain: only for a disagreeable (LA) robot.

    Replacing the human is LA's complementary action (paper §3.4); for any other robot it
    would only be a way to skip the human's turn, which no participant should see.
    """
    return "LA" in personality.poles()


def build_operators(spec: DomainSpec) -> tuple[Operator, ...]:
    """All operators for a personality and condition (Not-Speaking: no verbal operator)."""
    p, m = spec.personality, spec.model

    def op(name: str, action_id: str, kind: str, pole: str | None, **kw: object) -> Operator:
        duration = m.duration(name)
        action = CATALOGUE.get(name)   # a catalogue step reports the catalogue's kind and pole
        if action is not None:
            kind, pole = action.kind, action.pole
        requires = {GAME_OVER: False, **kw.pop("requires")}  # type: ignore[dict-item]
        return Operator(
            name=name, action_id=action_id, kind=kind, pole=pole, duration_s=duration,
            comfort_delta=MappingProxyType(m.delta(p, name, duration)),
            cost=operator_cost(spec, name), requires=requires,
            **kw,  # type: ignore[arg-type]
        )

    free = {ROBOT_TURN: True, WRONG_PENDING: False}
    ops: list[Operator] = [
        op("pick_place_precise", "pick_place_precise", "task", "HC",
           requires=free,
           sets={ROBOT_TURN: False, NOTIFIED: False, JUST_REPLACED: False},
           cells_delta=-1, needs_cell=True),
    ]
    if misplaces(p):
        ops.append(
            op("pick_place_wrong", "pick_place_wrong", "complementary", "LC",
               requires=free,
               sets={ROBOT_TURN: False, NOTIFIED: False, WRONG_PENDING: True,
                     JUST_REPLACED: False},
               cells_delta=-1, needs_cell=True))
    ops += [
        op("correct_block", "pick_place_precise", "task", None,
           requires={WRONG_PENDING: True},
           sets={WRONG_PENDING: False, JUST_REPLACED: False}, correction=True),
        op("notify_turn_sound", "notify_turn_sound", "task", None,
           requires={ROBOT_TURN: False, NOTIFIED: False, WRONG_PENDING: False},
           sets={NOTIFIED: True, JUST_REPLACED: False},
           needs_cell=True),
        op("human_turn", "human_turn", "human", None,
           requires={ROBOT_TURN: False, NOTIFIED: True},
           sets={ROBOT_TURN: True, NOTIFIED: False},
           cells_delta=-1, needs_cell=True),
    ]
    if replaces(p):
        ops.append(
            op("replace_human", "replace_human", "complementary", "LA",
               requires={ROBOT_TURN: False, NOTIFIED: False, WRONG_PENDING: False},
               sets={ROBOT_TURN: True, JUST_REPLACED: True}, cells_delta=-1,
               needs_cell=True, replaces=True))
    if spec.verbal:
        ops += [
            op("tell_human_turn", "tell_human_turn", "complementary", "HE",
               requires={ROBOT_TURN: False, NOTIFIED: False, WRONG_PENDING: False},
               sets={NOTIFIED: True, JUST_REPLACED: False}, needs_cell=True),
            op("advise_robot_took_turn", "advise_robot_took_turn", "task", None,
               requires={JUST_REPLACED: True}, sets={JUST_REPLACED: False}, optional=True),
        ]
    if spec.motivational:
        for pole in p.poles():
            name = f"motivate_{pole.lower()}"
            ops.append(op(name, f"motivate_{pole}", "motivational", pole, requires={},
                          sets={}, guard="window"))
    return _guarded(spec, tuple(ops)) + settle_operators(spec)


def settle_operators(spec: DomainSpec) -> tuple[Operator, ...]:
    """The metric as actions: once the board is done, each pole settles at the highest tier
    its comfort reaches, paying the deficit below the comfortable level (constant costs, so
    both engines optimise it exactly; kairos does not optimise a final-state metric).

    The poles settle in a fixed order (the first one closes the game), so a planner never
    explores the same ending in another order.
    """
    m = spec.model
    out = []
    poles = spec.personality.poles()
    for index, pole in enumerate(poles):
        trait = trait_of(pole)
        requires = ({GAME_OVER: False} if index == 0
                    else {SETTLED[trait_of(poles[index - 1])]: True, SETTLED[trait]: False})
        for k in range(m.tiers() + 1):
            level = m.threshold + k * m.tier_step
            out.append(Operator(
                name=f"settle_{pole.lower()}_{k}", action_id="settle", kind="settle", pole=pole,
                duration_s=0.0, requires=requires, sets={SETTLED[trait]: True, GAME_OVER: True},
                comfort_delta=MappingProxyType({}),
                cost=round(max(m.comfortable - level, 0.0), 3), guard="tier",
                needs_done=True, guards=(threshold_bound(pole, level),)))
    return tuple(out)


def _guarded(spec: DomainSpec, ops: tuple[Operator, ...]) -> tuple[Operator, ...]:
    """Attach each operator's comfort guards, computed once on the full table.

    Pruning later removes operators but must not move a guard (the motivation window depends
    on the table), so the guards travel with the operators. A motivation is allowed while its
    pole is within the needed window of the threshold or below the comfortable level less one
    metric tier (above that it could not lower the deficit by a tier). A motivation must not push another
    pole under the threshold either, unless that pole is already under it (then it can only
    be restored by its own motivation, which must stay possible).
    """
    th = spec.model.threshold
    out = []
    for op in ops:
        if op.guard == "window":
            assert op.pole is not None
            others = [q for q in spec.personality.poles() if q != op.pole and spec.strict]
            guards: tuple[Guard, ...] = (
                window_bound(op.pole, th, max(motivation_window(spec, op.pole, ops),
                                               spec.model.initial_margin - spec.model.tier_step)),
                *(AnyOf((threshold_bound(q, th, op.comfort_delta.get(trait_of(q), 0.0)),
                         under_bound(q, th)))
                  for q in others),
            )
        else:
            guards = tuple(threshold_bound(pole, th, op.comfort_delta.get(trait_of(pole), 0.0))
                           for pole in spec.personality.poles())
        out.append(replace(op, guards=guards))
    return tuple(out)


def _gains(spec: DomainSpec, op: Operator) -> tuple[float, ...]:
    """The operator's |comfort| change per expressed pole (positive = more comfortable)."""
    return tuple(pole_sign(p) * op.comfort_delta.get(trait_of(p), 0.0)
                 for p in spec.personality.poles())


def _signature(op: Operator) -> tuple[object, ...]:
    """Everything but comfort and cost: operators with equal signatures are alternatives."""
    return (tuple(sorted(op.requires.items())), tuple(sorted(op.sets.items())), op.guard,
            op.cells_delta, op.needs_cell, op.replaces, op.correction)


def prune(spec: DomainSpec, operators: tuple[Operator, ...]) -> tuple[Operator, ...]:
    """Drop operators no optimal plan would use, to keep replanning fast.

    - an optional step that makes no expressed pole more comfortable is pure cost;
    - of two alternatives with the same logical effects (tell vs sound for a robot without an
      E pole), one that is no more comfortable on any pole and no cheaper is dominated.
    A dominating operator loses no more comfort than the dominated one, so the motivation
    window (the gentlest path's loss) is unchanged.
    """
    kept = [op for op in operators
            if not (op.optional and all(g <= 0.0 for g in _gains(spec, op)))]
    sig = {op.name: _signature(op) for op in kept}
    gain = {op.name: _gains(spec, op) for op in kept}

    def dominated(index: int, b: Operator) -> bool:
        if b.kind == "settle":
            return False   # the tiers differ in their bounds, not in their effects
        for j, a in enumerate(kept):
            if j == index or sig[a.name] != sig[b.name]:
                continue
            ga, gb = gain[a.name], gain[b.name]
            if a.cost <= b.cost and all(x >= y for x, y in zip(ga, gb, strict=True)) and (
                    a.cost < b.cost or ga != gb or j < index):
                return True
        return False

    return tuple(op for i, op in enumerate(kept) if not dominated(i, op))
