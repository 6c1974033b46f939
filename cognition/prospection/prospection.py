"""Prospection (paper §3.4): plan the game ahead while keeping personality comfort.

The facade the dispatcher uses: it turns the current state into a PDDL 2.1 numeric problem,
asks a real planner, checks the answer on the operator table, and returns typed plan steps
with the comfort expected after each. It also owns the comfort dynamics the dispatcher needs
between plans (`after_action`, `after_perception`) and the replanning test.
"""

from __future__ import annotations

import dataclasses
import random
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from cognition.actions import CATALOGUE, ERR_UNKNOWN_ACTION, UnknownActionError
from cognition.personality import POLES, Personality, trait_of
from cognition.prospection import dominance
from cognition.prospection.comfort import Comfort, ComfortModel, pole_sign
from cognition.prospection.engines import PlannerEngine, get_engine
from cognition.prospection.model import DomainSpec, Operator, build_operators, prune
from cognition.prospection.pddl import DomainTemplate, ProblemState, domain_template, render_problem
from cognition.prospection.replan import REPLAN_TOLERANCE, needs_replan
from cognition.prospection.simulate import PlanValidationError, applicable, validate

if TYPE_CHECKING:
    from cognition.perception.user_state import UserState

BOARD_CELLS = 9
#: Step ids that are not catalogue actions: the human's turn, a correction, motivate_<POLE>.
PLAN_ONLY_IDS: frozenset[str] = frozenset(
    {"human_turn", "correct_block"} | {f"motivate_{pole}" for pole in POLES})
#: Reward shares are rounded to this so a game reuses few domains (and parsed domains).
SHARE_STEP = 0.05

ERR_STATE = "invalid planning state: {reason}"
ERR_NO_PLAN = "planner {engine} proved no plan keeps comfort and completes the board from {state}"
ERR_INVALID_PLAN = "planner {engine} returned an invalid plan: {reason}"


class NoPlanError(RuntimeError):
    """No plan exists for this state (never with motivational actions available)."""


@dataclass(frozen=True)
class PlanStep:
    """One step: a catalogue id, "human_turn", or "motivate_<POLE>" (ask Episodic Memory).

    `correction` marks a pick_place_precise that fixes the misplaced block (Embodiment
    `correct=`); `duration_s` is the nominal duration the expectation assumed.
    """

    action_id: str
    kind: str
    pole: str | None
    expected_comfort: Comfort
    correction: bool = False
    duration_s: float = 0.0
    pddl_action: str = ""

    @property
    def motivational_pole(self) -> str | None:
        """The pole to motivate for a motivate_<POLE> step, else None."""
        return self.pole if self.kind == "motivational" else None


@dataclass(frozen=True)
class Plan:
    """A solved problem: steps, which engine, how long it took, and the PDDL it solved."""

    steps: tuple[PlanStep, ...]
    engine: str
    solve_ms: float
    pddl_domain: str
    pddl_problem: str
    cost: float = 0.0        # the plan metric: comfort deficit (see model.py)
    relaxed: bool = False    # solved in the relaxed domain (see Prospection.plan)
    #: The metric's bookkeeping (finish, settle_<pole>_<tier>) that closes the plan: not
    #: steps to execute, but part of the PDDL plan (`ipc`), so validators accept it.
    closing: tuple[str, ...] = ()

    @property
    def first(self) -> PlanStep | None:
        """The step to execute now (None: nothing left to do)."""
        return self.steps[0] if self.steps else None

    def action_ids(self) -> tuple[str, ...]:
        return tuple(s.action_id for s in self.steps)

    def to_dict(self) -> dict[str, object]:
        """JSON-safe summary for a plan event (PDDL texts left out: write_files has them)."""
        return {
            "engine": self.engine,
            "solve_ms": round(self.solve_ms, 3),
            "cost": self.cost,
            "steps": [
                {"action": s.action_id, "kind": s.kind, "pole": s.pole,
                 "correction": s.correction, "expected_comfort": s.expected_comfort.to_dict()}
                for s in self.steps
            ],
        }

    def ipc(self) -> str:
        """The plan in IPC format (one ground action per line), as planners print it."""
        names = (*(s.pddl_action for s in self.steps), *self.closing)
        return "".join(f"({name})\n" for name in names)


@dataclass(frozen=True)
class PlanningState:
    """What Prospection needs from Semantic Memory to plan from now.

    `human_notified`: the human was already told it is their turn (replanning mid-turn).
    `motivation_share`: pole -> Episodic Memory's reward share for motivating it in the
    perceived state (`EpisodicMemory.reward_share`); empty: the prior (model.PRIOR_SHARE).
    """

    comfort: Comfort
    cells_left: int
    robot_turn: bool
    replacements_done: int
    verbal: bool
    wrong_pending: bool
    human_notified: bool = False
    motivation_share: tuple[tuple[str, float], ...] = ()

    def problem_state(self) -> ProblemState:
        return ProblemState(
            comfort=self.comfort, cells_left=self.cells_left, robot_turn=self.robot_turn,
            replacements_done=self.replacements_done, wrong_pending=self.wrong_pending,
            human_notified=self.human_notified,
        )


class Prospection:
    """Plans for one robot personality in one condition; cheap to build, no I/O until plan()."""

    def __init__(
        self,
        personality: Personality,
        *,
        verbal: bool,
        engine: PlannerEngine | str = "kairos",
        threshold: float | None = None,
        rng: random.Random | None = None,
        model: ComfortModel | None = None,
        dominance_rule: str = "sum",
    ) -> None:
        self.personality = personality
        self.verbal = verbal
        self.engine = get_engine(engine)
        base = model or ComfortModel()
        self.model = base if threshold is None else dataclasses.replace(base, threshold=threshold)
        self.rng = rng   # kept for callers; planning itself is deterministic
        if dominance_rule not in dominance.DOMINANCE_RULES:
            raise ValueError(dominance.ERR_RULE.format(rule=dominance_rule))
        self.dominance_rule = dominance_rule
        self._last_user: tuple[str, str] | None = None
        self._tables: dict[tuple[object, ...], tuple[tuple[Operator, ...], DomainTemplate]] = {}

    # -- the planning model -------------------------------------------------------------------
    def spec(self, verbal: bool | None = None, *, strict: bool = True,
             shares: tuple[tuple[str, float], ...] = ()) -> DomainSpec:
        return DomainSpec(self.personality, self.verbal if verbal is None else verbal,
                          self.model, strict=strict, shares=_rounded(shares))

    def operators(self, verbal: bool | None = None, *, strict: bool = True,
                  shares: tuple[tuple[str, float], ...] = ()) -> tuple[Operator, ...]:
        """The full operator table (motivations charged by `shares`; default the prior)."""
        return self._table(self.verbal if verbal is None else verbal, strict, shares)[0]

    def _table(self, verbal: bool, strict: bool = True,
               shares: tuple[tuple[str, float], ...] = (),
               ) -> tuple[tuple[Operator, ...], DomainTemplate]:
        """Operators and the domain template, built once per variant and reward shares."""
        key = (verbal, strict, _rounded(shares))
        cached = self._tables.get(key)
        if cached is None:
            spec = self.spec(verbal, strict=strict, shares=shares)
            ops = build_operators(spec)
            cached = (ops, domain_template(spec, ops))
            self._tables[key] = cached
        return cached

    def domain(self, verbal: bool | None = None) -> str:
        """The full PDDL domain with the prior reward shares (what a researcher reads).

        `plan()` solves it with the state's reward shares and dominated operators pruned;
        `Plan.pddl_domain` holds exactly what was solved.
        """
        return self._table(self.verbal if verbal is None else verbal)[1].render(
            self.operators(verbal))

    def problem(self, state: PlanningState) -> str:
        return render_problem(self.spec(state.verbal), state.problem_state())

    def initial_comfort(self) -> Comfort:
        """Every expressed pole starts `initial_margin` beyond the threshold."""
        return self.model.initial(self.personality)

    def robot_starts(self) -> bool:
        """Dominance: the study's rule (cognition.prospection.dominance) and its ties."""
        return dominance.robot_starts(self.personality, self.dominance_rule)

    # -- planning -------------------------------------------------------------------------------
    def plan(self, state: PlanningState) -> Plan:
        """Solve from `state`; raises NoPlanError if the engine proves there is no plan.

        The strict domain first (no step, motivation included, pushes a pole under the
        threshold); only if it has no plan - two poles at the threshold and one to restore,
        say after a perception - the relaxed one, where a motivation may dip another pole.
        """
        _check_state(state, self.model.max_replacements)
        problem_state = state.problem_state()
        start = time.perf_counter()
        shares = state.motivation_share
        for strict in (True, False):
            spec = self.spec(state.verbal, strict=strict, shares=shares)
            operators = prune(spec, self.operators(state.verbal, strict=strict, shares=shares))
            domain = self._table(state.verbal, strict, shares)[1].render(operators)
            problem = render_problem(spec, problem_state)
            if strict and not _done(spec, problem_state) and not applicable(
                    spec, operators, problem_state):
                continue  # the strict domain is stuck at once: skip proving it
            names = self.engine.solve(domain, problem)
            if names is not None:
                break
        solve_ms = (time.perf_counter() - start) * 1000.0
        if names is None:
            raise NoPlanError(ERR_NO_PLAN.format(engine=self.engine.name, state=state))
        try:
            sim = validate(spec, operators, problem_state, names)
        except PlanValidationError as exc:
            raise PlanValidationError(ERR_INVALID_PLAN.format(engine=self.engine.name,
                                                              reason=exc)) from exc
        steps = tuple(
            PlanStep(action_id=op.action_id, kind=op.kind, pole=op.pole, expected_comfort=c,
                     correction=op.correction, duration_s=op.duration_s, pddl_action=op.name)
            for op, c in zip(sim.operators, sim.comforts, strict=True) if op.kind != "settle"
        )
        return Plan(steps=steps, engine=self.engine.name, solve_ms=solve_ms,
                    pddl_domain=domain, pddl_problem=problem, cost=sim.cost,
                    relaxed=not strict,
                    closing=tuple(op.name for op in sim.operators if op.kind == "settle"))

    # -- comfort dynamics between plans ---------------------------------------------------------
    def after_action(self, comfort: Comfort, action_id: str, duration_s: float, *,
                     correction: bool = False) -> Comfort:
        """Comfort after really doing `action_id` for `duration_s` s (the model's feedback).

        Table 1 ids count as motivating their pole; a correction of a misplaced block is a
        standard action (no conscientious offset), as in the plan.
        """
        key = action_id
        action = CATALOGUE.get(action_id)
        if action is not None and action.kind == "motivational" and action.pole:
            key = f"motivate_{action.pole}"
        elif correction:
            key = "correct_block"
        elif action is None and action_id not in PLAN_ONLY_IDS:
            raise UnknownActionError(ERR_UNKNOWN_ACTION.format(action_id=action_id))
        return comfort.shifted(self.model.delta(self.personality, key, max(duration_s, 0.0)))

    def after_perception(self, comfort: Comfort, user: UserState) -> Comfort:
        """Asynchronous change when the perceived user state *changes* (paper §3.4).

        A state equal to the last one seen changes nothing, so the dispatcher may call this on
        every perception tick; a new state applies its sensitivity once.
        """
        key = (user.emotion, user.attention)
        if key == self._last_user:
            return comfort
        self._last_user = key
        return comfort.shifted(self.model.perception_delta(self.personality, user))

    def needs_replan(self, expected: Comfort, actual: Comfort, *,
                     tolerance: float = REPLAN_TOLERANCE) -> bool:
        """Outcome differs from expectation: too far off, or fell below a threshold."""
        return needs_replan(expected, actual, tolerance=tolerance,
                            threshold=self.model.threshold, poles=self.personality.poles())

    def below_threshold(self, comfort: Comfort) -> tuple[str, ...]:
        """Expressed poles whose |comfort| is under the threshold now."""
        return tuple(p for p in self.personality.poles()
                     if pole_sign(p) * comfort.get(trait_of(p)) < self.model.threshold)

    # -- files for researchers ------------------------------------------------------------------
    def write_files(self, plan: Plan, directory: Path, *, stem: str = "prospection",
                    ) -> tuple[Path, Path]:
        """Write <stem>_domain.pddl and <stem>_problem.pddl (and <stem>.plan beside them)."""
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        domain_path = directory / f"{stem}_domain.pddl"
        problem_path = directory / f"{stem}_problem.pddl"
        domain_path.write_text(plan.pddl_domain, encoding="utf-8")
        problem_path.write_text(plan.pddl_problem, encoding="utf-8")
        (directory / f"{stem}.plan").write_text(
            f"; engine {plan.engine}, {plan.solve_ms:.1f} ms, cost {plan.cost}\n" + plan.ipc(),
            encoding="utf-8")
        return domain_path, problem_path


def _done(spec: DomainSpec, state: ProblemState) -> bool:
    """The board is done: only the settle_* bookkeeping is left to plan."""
    return state.cells_left <= 0 and not state.wrong_pending


def _rounded(shares: tuple[tuple[str, float], ...]) -> tuple[tuple[str, float], ...]:
    """Shares sorted and rounded to SHARE_STEP (a cache key and a stable domain text)."""
    return tuple(sorted((pole, round(round(x / SHARE_STEP) * SHARE_STEP, 3))
                        for pole, x in shares))


def _check_state(state: PlanningState, max_replacements: int) -> None:
    """Reject states no game can be in, with a message naming the field."""
    if not 0 <= state.cells_left <= BOARD_CELLS:
        raise ValueError(ERR_STATE.format(reason=f"cells_left={state.cells_left} not in 0..9"))
    if not 0 <= state.replacements_done <= max_replacements:
        raise ValueError(ERR_STATE.format(
            reason=f"replacements_done={state.replacements_done} not in 0..{max_replacements}"))
