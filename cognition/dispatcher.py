"""The Action Dispatcher (paper §3.1, §4.2): the loop that turns a plan into a game.

perceive -> update memories and comfort -> (re)plan when needed -> next step -> behavioural
parameters -> execute through the Embodiment -> observe -> learn. Everything it decides is
emitted as a typed event. All edges are injected (embodiment, human, user perception,
Prospection, parameter and sentence generators, rng, clock, emit), so the same loop drives the
PyBullet arm, a text board or a real arm, and a seeded game is reproducible event for event.

Division of labour: Prospection decides *which kind* of step comes next (task, complementary,
or motivating a pole); Episodic Memory picks *which* Table 1 action motivates that pole; the
Game Player decides *where* a block goes and what must be corrected; the Personality Generator
decides *how* each action is executed. The Dispatcher only sequences and checks them.

Human turns: the human's cell comes from `HumanPlayer.wait_move`. In live sessions the
participant clicks and the robot side must put the blue block in the simulation, so
`animates_human=True` makes the Dispatcher call `Embodiment.place_human_block`; with a physical
board set it to False and perception alone sees the block. Either way the observed board is
the truth: a misplaced block (the human's or the robot's own wrong placement) is corrected
with pick_place_precise(correct=...) before the game goes on.

Replanning happens when an action fails, when a perceived user state changes comfort, and when
the outcome differs from what the plan expected (comfort or board).
"""

from __future__ import annotations

import math
import random
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

from cognition.actions import Action, UnknownActionError, get_action
from cognition.clock import Clock
from cognition.embodiment import (
    HUMAN,
    N_CELLS,
    ROBOT,
    BoardObservation,
    Colour,
    Embodiment,
    HumanPlayer,
    MotionResult,
)
from cognition.events import (
    ActionEvent,
    CorrectionEvent,
    Emit,
    EndEvent,
    ErrorEvent,
    HumanMoveEvent,
    MemoryEvent,
    PathEvent,
    PerceptionEvent,
    PlanEvent,
    SentenceEvent,
)
from cognition.game import Correction, GamePlayer, IllegalMoveError, is_valid_final
from cognition.memory.episodic import EpisodicMemory, state_key
from cognition.memory.semantic import SemanticMemory
from cognition.parameters import BehaviourParameters, ParameterGenerator
from cognition.perception.user_state import UserPerception, UserState
from cognition.personality import POLES, Personality, weighted_pole

if TYPE_CHECKING:
    from cognition.prospection import Comfort, Plan, PlanStep, Prospection
    from cognition.speech.request import SentenceGenerator

ERR_TOO_MANY_STEPS = "the game did not finish within {n} steps"
ERR_HUMAN_RETRIES = "the human gave {n} impossible moves in a row"
ERR_NO_PLAN = "Prospection found no plan ({reason}); falling back to the next task step"
ERR_PLANNER = "Prospection failed ({error}); falling back to the next task step"
ERR_UNKNOWN_STEP = "plan step {step!r} is not an action the dispatcher knows"
ERR_CORRECTION = "could not correct the block at cell {cell}: {detail}"
ERR_SNAPSHOT = "cannot resume from snapshot: {why}"
ERR_MOTION = "action {action} failed: {detail}"
ERR_MISMATCHES = "{n} plans in a row did not fit the world; doing the next task step"
ERR_SENTENCE = "no sentence for {action}: {error}"
ERR_VERBAL = "verbal action {action!r} requested in the Not-Speaking condition"

HUMAN_TURN = "human_turn"
MOTIVATE_PREFIX = "motivate_"
CORRECTION_KEY = "correct_block"
SNAPSHOT_VERSION = 1
MAX_MISMATCHES = 3

TURN_ACTIONS = frozenset({"tell_human_turn", "notify_turn_sound"})

#: How the pole shaping an action's parameters is chosen (see `Dispatcher._driving_pole`).
PoleRule = Literal["weighted", "catalogue"]
POLE_RULES: tuple[PoleRule, ...] = ("weighted", "catalogue")
ERR_POLE_RULE = "unknown pole rule {rule!r}: choose one of " + ", ".join(POLE_RULES)

#: When the robot fixes its own misplaced (off-centre) blocks (see `Dispatcher._due`).
SelfCorrection = Literal["now", "at_end", "human"]
SELF_CORRECTIONS: tuple[SelfCorrection, ...] = ("now", "at_end", "human")
ERR_SELF_CORRECTION = ("unknown self-correction {value!r}: choose one of "
                       + ", ".join(SELF_CORRECTIONS))


class DispatcherError(RuntimeError):
    """The loop cannot continue (too many steps, a human who never makes a possible move)."""


@dataclass(frozen=True)
class DispatcherConfig:
    """Tuning that is policy, not personality.

    mismatch_gain: share of a motivational action's comfort reward obtained when the user does
        not react as Episodic Memory expected (the expected-vs-actual gap of paper Fig. 3).
    parameter_poles: "weighted" gives the Personality Generator only the pole driving each
        action; "all" gives it the whole personality.
    pole_rule: which pole drives a task or complementary action. "weighted" (the authors'
        rule, paper §3.3): one of the robot's own poles drawn by weighted random choice on
        |weights|, so an HC+HE robot also places blocks with the extravert's amplitude.
        "catalogue": the action's catalogue pole whenever the robot has it (every precise
        placement of an HC robot is HC), otherwise the weighted draw. A motivational action
        is always driven by the pole it motivates.
    self_correction: when the robot re-centres a block it placed off-centre itself (a wrong
        placement): "now" at once, "at_end" once the board is full (the mistake stays in
        sight during the game, the board still ends correct), "human" never (left to the
        participant: the game ends with it off-centre). A block the robot dropped in a cell
        that is not its own is moved at once under every setting, since the other player
        needs that cell and the game must always be completable; the human's misplaced
        blocks are always corrected at once.
    """

    language: str = "en"
    parameter_poles: Literal["weighted", "all"] = "weighted"
    pole_rule: PoleRule = "weighted"
    self_correction: SelfCorrection = "at_end"
    max_steps: int = 400
    max_human_retries: int = 5
    mismatch_gain: float = 0.5

    def __post_init__(self) -> None:
        if self.pole_rule not in POLE_RULES:
            raise ValueError(ERR_POLE_RULE.format(rule=self.pole_rule))
        if self.self_correction not in SELF_CORRECTIONS:
            raise ValueError(ERR_SELF_CORRECTION.format(value=self.self_correction))


class Dispatcher:
    """One game with one personality and condition. Constructing it does no I/O."""

    def __init__(
        self,
        *,
        personality: Personality,
        verbal: bool,
        embodiment: Embodiment,
        human: HumanPlayer,
        perception: UserPerception,
        prospection: Prospection,
        generator: ParameterGenerator,
        rng: random.Random,
        clock: Clock,
        emit: Emit,
        sentences: SentenceGenerator | None = None,
        episodic: EpisodicMemory | None = None,
        semantic: SemanticMemory | None = None,
        game: GamePlayer | None = None,
        animates_human: bool = True,
        config: DispatcherConfig | None = None,
        on_plan: Callable[[Plan], None] | None = None,
    ) -> None:
        self.personality = personality
        self.verbal = verbal
        self.embodiment = embodiment
        self.human = human
        self.perception = perception
        self.prospection = prospection
        self.generator = generator
        self.sentences = sentences
        self.rng = rng
        self.clock = clock
        self._emit = emit
        self._episodic = episodic  # the packaged initial table loads lazily (no I/O here)
        self.semantic = semantic if semantic is not None else SemanticMemory(verbal=verbal)
        self.game = game if game is not None else GamePlayer()
        self.animates_human = animates_human
        self.config = config or DispatcherConfig()
        # e.g. lambda plan: prospection.write_files(plan, session_dir), for researchers.
        self.on_plan = on_plan
        self.comfort: Comfort | None = None
        self.notified = False
        self.just_replaced = False
        self.finished = False
        self.end_event: EndEvent | None = None
        self.stats: Counter[str] = Counter()
        self._queue: list[PlanStep] = []
        self._replan_reason: str | None = "start"
        self._last_user: UserState | None = None
        self._started = False
        self._steps = 0
        self._n_actions = 0
        self._n_plans = 0
        self._mismatches = 0

    @property
    def episodic(self) -> EpisodicMemory:
        """This condition's Episodic Memory (the initial data file is read on first use)."""
        if self._episodic is None:
            self._episodic = EpisodicMemory.initial(verbal=self.verbal)
        return self._episodic

    # --- public loop -------------------------------------------------------------------------
    def start(self) -> None:
        """Decide who starts (Prospection's dominance rule) and the initial comfort."""
        if self._started:
            return
        self._started = True
        if self.comfort is None:
            self.comfort = self.prospection.initial_comfort()
        if self.semantic.robot_started is None:
            robot_starts = bool(self.prospection.robot_starts())
            self.semantic.robot_started = robot_starts
            self.semantic.robot_turn = robot_starts
        # Perception is the truth: adopt what is on the board (fresh game or resumed session).
        self._observe_board()

    def step(self) -> bool:
        """Execute one plan step (a robot action or a human turn); False once the game is over."""
        if self.finished:
            return False
        self.start()
        self._steps += 1
        if self._steps > self.config.max_steps:
            message = ERR_TOO_MANY_STEPS.format(n=self.config.max_steps)
            self._send(ErrorEvent(t=self.clock(), message=message, fatal=True))
            self._finish()
            raise DispatcherError(message)
        self._perceive_user()
        if self._board_done():
            self._finish()
            return False
        if self._mismatches >= MAX_MISMATCHES:
            # The plans keep disagreeing with the world: do the obvious task step once.
            self._send(ErrorEvent(t=self.clock(), message=ERR_MISMATCHES.format(
                n=self._mismatches)))
            self._mismatches = 0
            self._queue = [self._fallback_step()]
            self._replan_reason = None
        elif self._replan_reason is not None or not self._queue:
            self._replan(self._replan_reason or "plan exhausted")
        step = self._queue.pop(0)
        before = self.stats["mismatch"]
        self._execute(step)
        self._mismatches = self._mismatches + 1 if self.stats["mismatch"] > before else 0
        if self._board_done():
            self._finish()
        return not self.finished

    def run(self) -> EndEvent:
        """Play until the board is complete; returns the end event."""
        while self.step():
            pass
        assert self.end_event is not None
        return self.end_event

    # --- perception --------------------------------------------------------------------------
    def _perceive_user(self) -> None:
        """Read the user's state; a change moves comfort asynchronously and asks for a replan."""
        user = self.perception.current()
        key = (user.emotion, user.attention)
        if self._last_user is not None and key == (self._last_user.emotion,
                                                   self._last_user.attention):
            return
        assert self.comfort is not None
        before = self.comfort
        self.comfort = self.prospection.after_perception(self.comfort, user)
        self._last_user = user
        self.semantic.see_user(user)
        board = self.embodiment.observe_board()
        self.semantic.see_board(board)
        self._send(PerceptionEvent(
            t=self.clock(), emotion=user.emotion, attention=user.attention, source=user.source,
            board=board.as_text(), comfort=self.comfort.to_dict(), misaligned=board.misaligned,
        ))
        if _gap(before, self.comfort) > 1e-9 and self._replan_reason is None:
            self._replan_reason = "perception"

    def _observe_board(self) -> BoardObservation:
        """Perceive the board, adopt legal new blocks and remember whether a fix is pending."""
        board = self.embodiment.observe_board()
        self.semantic.see_board(board)
        self.game.accept(board)
        self.semantic.wrong_pending = bool(self._due(board))
        return board

    def _due(self, board: BoardObservation, *, end: bool = False) -> tuple[Correction, ...]:
        """The corrections to make now under the study's self-correction setting.

        Only the robot's own off-centre blocks wait ("at_end": until the board is full) or
        stay ("human"); everything else must be fixed at once for the game to go on.
        """
        fixes = self.game.corrections(board)
        mode = self.config.self_correction
        if mode == "now" or (mode == "at_end" and end):
            return fixes
        return tuple(f for f in fixes if not (f.kind == "realign" and f.colour == ROBOT))

    # --- planning ----------------------------------------------------------------------------
    def _planning_state(self) -> Any:
        from cognition.prospection import PlanningState

        assert self.comfort is not None
        user = self.semantic.user
        shares = {pole: self.episodic.reward_share(pole, user) for pole in self.personality.poles()}
        return PlanningState(
            comfort=self.comfort,
            cells_left=self.semantic.cells_left,
            robot_turn=self.semantic.robot_turn,
            replacements_done=self.semantic.replacements_done,
            verbal=self.verbal,
            wrong_pending=self.semantic.wrong_pending,
            human_notified=self.notified,
            # What this memory learned about motivating each pole in the perceived state.
            motivation_share=tuple(sorted(shares.items())),
        )

    def _replan(self, reason: str) -> None:
        """Ask Prospection for a plan from the current state; fall back to the task if none."""
        self._replan_reason = None
        assert self.comfort is not None
        from cognition.prospection import NoPlanError

        plan: Plan | None = None
        try:
            plan = self.prospection.plan(self._planning_state())
        except NoPlanError:
            self._send(ErrorEvent(t=self.clock(), message=ERR_NO_PLAN.format(reason=reason)))
        except Exception as exc:  # a planner crash must not kill a participant's session
            self._send(ErrorEvent(t=self.clock(), message=ERR_PLANNER.format(error=exc)))
        steps = tuple(plan.steps) if plan is not None else ()
        self._n_plans += 1
        if plan is None or not steps:
            self.stats["fallback"] += 1
            self._queue = [self._fallback_step()]
            self._send(PlanEvent(t=self.clock(), steps=(self._queue[0].action_id,),
                                 engine="fallback", reason=reason, solve_ms=0.0,
                                 comfort=self.comfort.to_dict()))
            return
        self._queue = list(steps)
        if self.on_plan is not None:
            self.on_plan(plan)
        self._send(PlanEvent(
            t=self.clock(), steps=tuple(s.action_id for s in steps), engine=plan.engine,
            reason=reason, solve_ms=round(plan.solve_ms, 3), comfort=self.comfort.to_dict(),
        ))

    def _fallback_step(self) -> PlanStep:
        """The game's next obligatory task step, with no comfort goal (used only without plan)."""
        from cognition.prospection import PlanStep

        if self.semantic.wrong_pending or self.semantic.robot_turn:
            action_id = "pick_place_precise"
        elif not self.notified:
            action_id = "tell_human_turn" if self.verbal else "notify_turn_sound"
        else:
            action_id = HUMAN_TURN
        assert self.comfort is not None
        kind = "human" if action_id == HUMAN_TURN else get_action(action_id).kind
        return PlanStep(action_id=action_id, kind=kind, pole=None, expected_comfort=self.comfort,
                        correction=self.semantic.wrong_pending)

    # --- execution ---------------------------------------------------------------------------
    def _execute(self, step: PlanStep) -> None:
        """Run one plan step if the world still allows it; otherwise replan."""
        sid = step.action_id
        s = self.semantic
        if sid == HUMAN_TURN:
            if s.robot_turn or not self.notified:
                self._mismatch("human turn not due")
                return
            self._human_turn()
        elif sid.startswith(MOTIVATE_PREFIX) or step.kind == "motivational":
            self._motivate(step)
        elif step.correction or sid == CORRECTION_KEY:
            if not s.wrong_pending:
                self._mismatch("nothing to correct")
                return
            self._correct_all(step)
        elif sid in ("pick_place_precise", "pick_place_wrong"):
            if not s.robot_turn or s.wrong_pending:
                self._mismatch(f"{sid} not possible now")
            else:
                self._place_robot_block(step)
        elif sid == "replace_human":
            if s.robot_turn or self.notified or s.wrong_pending or self.game.to_move() == ROBOT:
                self._mismatch("cannot replace the human now")
                return
            self._replace_human(step)
        elif sid in TURN_ACTIONS:
            if s.robot_turn or self.notified:
                self._mismatch("turn already handed over")
                return
            self._hand_over(step)
        elif sid == "advise_robot_took_turn":
            if not self.just_replaced:
                self._mismatch("nothing to advise")
                return
            self._simple_action(step, get_action(sid))
            self.just_replaced = False
        else:
            try:
                self._simple_action(step, get_action(sid))
            except UnknownActionError:
                self._send(ErrorEvent(t=self.clock(), message=ERR_UNKNOWN_STEP.format(step=sid)))
                self._replan_reason = "unknown step"

    def _mismatch(self, why: str) -> None:
        """The plan assumed a world that is not the one perceived: replan."""
        self.stats["mismatch"] += 1
        self._replan_reason = f"outcome differs: {why}"

    def _place_robot_block(self, step: PlanStep) -> None:
        action = get_action(step.action_id)
        cell = self.game.next_cell(ROBOT, self.rng)
        result = self._act(step, action, cell=cell, colour=ROBOT)
        if not result.ok:
            return
        board = self._observe_board()
        if board.cells[cell] is None and result.placed_cell is None:
            self._replan_reason = "failure"
            return
        self.semantic.robot_turn = False
        self.notified = False
        self.just_replaced = False
        if action.id == "pick_place_wrong":
            self.stats["wrong_placements"] += 1
            if not self.semantic.wrong_pending:
                self._mismatch("the wrong placement landed legally")

    def _replace_human(self, step: PlanStep) -> None:
        action = get_action("replace_human")
        cell = self.game.next_cell(HUMAN, self.rng)
        result = self._act(step, action, cell=cell, colour=HUMAN)
        if not result.ok:
            return
        self._observe_board()
        self.semantic.replacements_done += 1
        self.semantic.robot_turn = True
        self.just_replaced = True
        self.notified = False
        self.stats["replacements"] += 1

    def _hand_over(self, step: PlanStep) -> None:
        """Tell the human it is their turn (aloud or with the wave sound)."""
        if self.semantic.wrong_pending:
            # The human cannot play on a board with a block in the wrong cell: fix it first.
            self._correct_all(None)
        result = self._simple_action(step, get_action(step.action_id))
        if result.ok:
            self.notified = True
            self.just_replaced = False

    def _motivate(self, step: PlanStep) -> None:
        """Motivate a pole: Episodic Memory picks the Table 1 action, then learns from the user."""
        pole = step.pole or _pole_from_id(step.action_id) or weighted_pole(self.personality,
                                                                          self.rng)
        if pole is None:
            self._mismatch("no pole to motivate")
            return
        user_before = self.perception.current()
        action = self.episodic.choose(pole, user_before, self.rng)
        expected = self.episodic.expected_outcome(user_before, action.id)
        before = self.comfort
        result = self._act(step, action)
        self.stats[f"motivate_{pole}"] += 1
        if not result.ok:
            return  # nothing was shown to the user, so there is nothing to learn
        user_after = self.perception.current()
        reward = self.episodic.update(user_before, action.id, user_after.emotion)
        if user_after.emotion != expected and before is not None:
            self._scale_reward(before, pole)
        assert self.comfort is not None
        self._send(MemoryEvent(t=self.clock(), action=action.id, state=state_key(user_before),
                               expected=expected, observed=user_after.emotion,
                               reward=round(reward, 4), comfort=self.comfort.to_dict()))

    def _scale_reward(self, before: Comfort, pole: str) -> None:
        """An unexpected reaction yields only part of the motivational reward."""
        assert self.comfort is not None
        trait = pole[1]
        gain = self.comfort.get(trait) - before.get(trait)
        delta = {trait: (self.config.mismatch_gain - 1.0) * gain}
        self.comfort = self.comfort.shifted(delta)
        if self._replan_reason is None:
            self._replan_reason = "outcome differs: unexpected reaction"

    def _simple_action(self, step: PlanStep | None, action: Action) -> MotionResult:
        return self._act(step, action)

    def _act(
        self,
        step: PlanStep | None,
        action: Action,
        *,
        cell: int | None = None,
        colour: Colour = ROBOT,
        correct: int | None = None,
        detail: str = "",
    ) -> MotionResult:
        """Parameters -> embodiment -> comfort update -> ActionEvent."""
        if action.verbal and not self.verbal:  # defensive: Not-Speaking never speaks
            raise DispatcherError(ERR_VERBAL.format(action=action.id))
        pole = self._driving_pole(action)
        params = self.generator.parameters(self._parameter_personality(pole), action.description)
        t0 = self.clock()
        if action.speech:
            self._speak(action, params)
            result = MotionResult(ok=True, duration_s=max(0.0, self.clock() - t0))
        elif action.sound:
            self.embodiment.play_sound(params)
            result = MotionResult(ok=True, duration_s=max(0.0, self.clock() - t0))
        else:
            result = self.embodiment.perform(action, params, cell=cell, colour=colour,
                                             correct=correct)
        duration = result.duration_s if result.duration_s > 0 else max(0.0, self.clock() - t0)
        assert self.comfort is not None
        self.comfort = self.prospection.after_action(self.comfort, action.id, duration,
                                                     correction=correct is not None)
        self.semantic.did(action.id)
        self._n_actions += 1
        self.stats[f"action:{action.id}"] += 1
        expected = step.expected_comfort.to_dict() if step is not None else None
        self._send(ActionEvent(
            t=self.clock(), action=action.id, pole=pole,
            verbal=action.verbal,
            role=action.kind, params=params.to_dict(), comfort=self.comfort.to_dict(),
            expected_comfort=expected, cell=cell, placed_cell=result.placed_cell, ok=result.ok,
            duration_s=round(duration, 3), detail=detail or result.detail,
        ))
        if result.path is not None and result.path.points:
            self._send(PathEvent(t=self.clock(), action=action.id, hz=result.path.hz,
                                 points=result.path.points, marks=dict(result.path.marks)))
        if not result.ok:
            self._send(ErrorEvent(t=self.clock(), message=ERR_MOTION.format(
                action=action.id, detail=result.detail or "unknown")))
            self._replan_reason = "failure"
        elif step is not None and self._replan_reason is None and \
                self.prospection.needs_replan(step.expected_comfort, self.comfort):
            self._replan_reason = "outcome differs: comfort"
        return result

    def _driving_pole(self, action: Action) -> str | None:
        """The one pole this action expresses (one pole per action, paper §3.3).

        A motivational action expresses the pole it motivates. A task or complementary action
        expresses one of the robot's own poles drawn by weighted random choice on |weights|
        (rule "weighted"), or its catalogue pole when the robot has that pole (rule
        "catalogue"; a wrong placement by an unscrupulous robot is then always LC).
        None for a neutral personality.
        """
        if action.kind == "motivational":
            return action.pole
        if self.config.pole_rule == "catalogue" and action.pole is not None and \
                action.pole in self.personality.poles():
            return action.pole
        return weighted_pole(self.personality, self.rng)

    def _parameter_personality(self, pole: str | None) -> Personality:
        """What the Personality Generator is given: the driving pole only ("weighted", as the
        authors' "<pole><|sep|><action>" input) or every trait ("all")."""
        if self.config.parameter_poles == "all" or pole is None:
            return self.personality
        trait = pole[1]
        weights = {t: (self.personality.weight(t) if t == trait else 0.0) for t in "CEA"}
        return Personality(c=weights["C"], e=weights["E"], a=weights["A"])

    def _speak(self, action: Action, params: BehaviourParameters) -> None:
        """Ask for a sentence (if a generator exists), say it, and log the request."""
        user = self.semantic.user
        sentence: str | None = None
        if self.sentences is not None:
            from cognition.speech.request import SentenceRequest

            request = SentenceRequest(
                action_id=action.id, personality=self.personality,
                language_style=params.language_style or (), emotion=user.emotion,
                attention=user.attention, history=self.semantic.history(),
                language=self.config.language,  # type: ignore[arg-type]
            )
            try:
                sentence = self.sentences.sentence(request)
            except Exception as exc:  # a speech backend failure must not end the session
                self._send(ErrorEvent(t=self.clock(), message=ERR_SENTENCE.format(
                    action=action.id, error=exc)))
        self._send(SentenceEvent(
            t=self.clock(), action=action.id, sentence=sentence, language=self.config.language,
            emotion=user.emotion, attention=user.attention, language_style=params.language_style,
        ))
        if sentence:
            self.embodiment.say(sentence, params)
            self.semantic.said(sentence)

    # --- human turn and corrections ----------------------------------------------------------
    def _human_turn(self) -> None:
        """Wait for the human's cell, place/observe the block, correct it if misplaced."""
        t0 = self.clock()
        for _ in range(self.config.max_human_retries):
            board = self.embodiment.observe_board()
            cell = self.human.wait_move(board)
            if not isinstance(cell, int) or not 0 <= cell < N_CELLS or \
                    board.cells[cell] is not None:
                self._send(HumanMoveEvent(t=self.clock(), cell=int(cell) if isinstance(cell, int)
                                          else -1, valid=False, board=board.as_text(),
                                          reason="cell is not free"))
                continue
            reason = ""
            try:
                self.game.check_move(cell, HUMAN)
            except IllegalMoveError as exc:
                reason = str(exc)
            if self.animates_human:
                self.embodiment.place_human_block(cell)
            board = self._observe_board()
            self._send(HumanMoveEvent(t=self.clock(), cell=cell, valid=not reason,
                                      board=board.as_text(), reason=reason))
            if reason:
                self.stats["human_errors"] += 1
            break
        else:
            message = ERR_HUMAN_RETRIES.format(n=self.config.max_human_retries)
            self._send(ErrorEvent(t=self.clock(), message=message, fatal=True))
            raise DispatcherError(message)
        assert self.comfort is not None
        self.comfort = self.prospection.after_action(self.comfort, HUMAN_TURN,
                                                     max(0.0, self.clock() - t0))
        self.semantic.robot_turn = True
        self.notified = False
        self.just_replaced = False
        if self.semantic.wrong_pending:
            self._correct_all(None)
            self._replan_reason = self._replan_reason or "correction"

    def _correct_all(self, step: PlanStep | None, *, end: bool = False) -> None:
        """Fix every misplaced or off-centre block perception sees that is due (`_due`)."""
        board = self.embodiment.observe_board()
        for fix in self._due(board, end=end):
            self._correct(step, fix)
            step = None  # only the first correction is the planned one
        self._observe_board()

    def _correct(self, step: PlanStep | None, fix: Correction) -> None:
        self._send(CorrectionEvent(t=self.clock(), source_cell=fix.source_cell,
                                   target_cell=fix.target_cell, colour=fix.colour,
                                   reason=fix.reason))
        result = self._act(step, get_action("pick_place_precise"), cell=fix.target_cell,
                           colour=fix.colour, correct=fix.source_cell,
                           detail=f"correction: {fix.reason}")
        self.stats["corrections"] += 1
        if not result.ok:
            self._send(ErrorEvent(t=self.clock(), message=ERR_CORRECTION.format(
                cell=fix.source_cell, detail=result.detail)))

    # --- end ---------------------------------------------------------------------------------
    def _board_done(self) -> bool:
        """Full board; off-centre or misplaced blocks are fixed before the game ends."""
        if not self.game.is_complete() and self.semantic.cells_left > 0:
            return False
        board = self.embodiment.observe_board()
        if self._due(board, end=True):
            self._correct_all(None, end=True)
            board = self.embodiment.observe_board()
            if self._due(board, end=True):
                return False  # a correction failed: the next step plans it again
        return self.game.is_complete() or is_valid_final(board.cells)

    def _finish(self) -> None:
        if self.finished:
            return
        self.finished = True
        board = self.embodiment.observe_board()
        valid = is_valid_final(board.cells) and not board.misaligned
        if board.misaligned:
            self.stats["left_off_centre"] = len(board.misaligned)
        self.end_event = EndEvent(
            t=self.clock(), board=board.as_text(), valid=valid,
            robot_started=bool(self.semantic.robot_started), n_actions=self._n_actions,
            n_plans=self._n_plans, stats=dict(sorted(self.stats.items())),
        )
        self._send(self.end_event)

    def _send(self, event: Any) -> None:
        self._emit(event)

    # --- persistence -------------------------------------------------------------------------
    def snapshot(self) -> dict[str, Any]:
        """JSON-safe state at a consistent point, so a session can resume after a crash.

        The plan is not stored: a resumed dispatcher replans from the stored board and comfort.
        """
        assert self.comfort is not None, "snapshot() before start()"
        state = self.rng.getstate()
        return {
            "version": SNAPSHOT_VERSION,
            "personality": self.personality.as_text(),
            "verbal": self.verbal,
            "comfort": {"C": self.comfort.c, "E": self.comfort.e, "A": self.comfort.a},
            "board": list(self.game.cells),
            "starter": self.game.starter,
            "notified": self.notified,
            "just_replaced": self.just_replaced,
            "semantic": self.semantic.to_dict(),
            "episodic": self.episodic.to_dict(),
            "rng": [state[0], list(state[1]), state[2]],
            "counters": {"steps": self._steps, "actions": self._n_actions,
                         "plans": self._n_plans},
            "stats": dict(self.stats),
            # The perceived state whose comfort effect is already counted (not applied twice).
            "last_user": self._last_user.to_dict() if self._last_user is not None else None,
        }

    @classmethod
    def resume(cls, snapshot: Mapping[str, Any], **edges: Any) -> Dispatcher:
        """Rebuild a dispatcher from `snapshot()`; pass the same edges as to the constructor
        (except rng, memories and game, which come from the snapshot).

        The embodiment must show the stored board (a simulator re-creates it; a physical board
        simply is it); the first step observes it and corrects any difference.
        """
        from cognition.prospection import Comfort

        try:
            if snapshot["version"] != SNAPSHOT_VERSION:
                raise ValueError(f"version {snapshot['version']!r}")
            personality = Personality.parse(snapshot["personality"])
            verbal = bool(snapshot["verbal"])
            rng = random.Random()
            version, internal, gauss = snapshot["rng"]
            rng.setstate((version, tuple(internal), gauss))
            game = GamePlayer(snapshot["board"], starter=snapshot["starter"])
            semantic = SemanticMemory.from_dict(snapshot["semantic"])
            episodic = EpisodicMemory.from_dict(snapshot["episodic"], verbal=verbal)
            comfort = Comfort(c=snapshot["comfort"]["C"], e=snapshot["comfort"]["E"],
                              a=snapshot["comfort"]["A"])
        except (KeyError, TypeError, ValueError) as exc:
            raise DispatcherError(ERR_SNAPSHOT.format(why=exc)) from None
        dispatcher = cls(personality=personality, verbal=verbal, rng=rng, game=game,
                         semantic=semantic, episodic=episodic, **edges)
        dispatcher.comfort = comfort
        dispatcher.notified = bool(snapshot.get("notified", False))
        dispatcher.just_replaced = bool(snapshot.get("just_replaced", False))
        dispatcher.stats.update(snapshot.get("stats", {}))
        counters = snapshot.get("counters", {})
        dispatcher._n_actions = int(counters.get("actions", 0))
        dispatcher._n_plans = int(counters.get("plans", 0))
        if snapshot.get("last_user"):
            dispatcher._last_user = UserState.from_dict(snapshot["last_user"])
        dispatcher._replan_reason = "resume"
        return dispatcher


def _pole_from_id(action_id: str) -> str | None:
    if action_id.startswith(MOTIVATE_PREFIX):
        pole = action_id.removeprefix(MOTIVATE_PREFIX).upper()
        return pole if pole in POLES else None
    return None


def _gap(a: Comfort, b: Comfort) -> float:
    """Largest per-trait difference between two comforts."""
    return max(math.fabs(a.c - b.c), math.fabs(a.e - b.e), math.fabs(a.a - b.a))
