"""Headless play: one whole game with a simulated user and the text embodiment.

    python -m cognition.play --personality "C=1,E=0,A=-1" --condition speaking --seed 3 --json

prints one JSON object per event; the last line is the end event, e.g.
{"kind": "end", "board": "RBR/BRB/RBR", "valid": true, "robot_started": true, ...}.
`build_game` / `play_game` are the same wiring as a library, for tests, benches and bots.
Every random stream derives from the seed, so the same seed gives the same game.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from cognition.assembly import DispatcherEdges, build_dispatcher
from cognition.clock import SimClock
from cognition.dispatcher import POLE_RULES, SELF_CORRECTIONS, Dispatcher, PoleRule, SelfCorrection
from cognition.events import EndEvent, Event
from cognition.parameters import ParameterGenerator
from cognition.personality import Personality, PersonalityError
from cognition.prospection import (
    DOMINANCE_RULES,
    KairosEngine,
    Plan,
    PlannerEngine,
    PlannerError,
    PlannerTimeoutError,
    get_engine,
)
from cognition.prospection.engines import ERR_ENGINE, ERR_TIMEOUT
from cognition.seeds import stream
from cognition.sim_user import SimulatedUser
from cognition.text_embodiment import TextEmbodiment

CONDITIONS: dict[str, bool] = {"speaking": True, "not_speaking": False}
PLANNERS: tuple[str, ...] = ("kairos", "enhsp")

ERR_CONDITION = "unknown condition {name!r}: choose speaking or not_speaking"


class ReproducibleKairosEngine(KairosEngine):
    """kairos searched to its optimality proof: the answer depends only on the problem.

    The default KairosEngine stops its anytime search after a wall-clock budget of a few ms
    (the live-latency goal) and polls a search thread, so under CPU load the same problem can
    yield a different plan and the same seed a different game. Headless play, tests and bots
    need "same seed, same game", so they block on kairos' own solve until the proof (~30 ms).
    """

    def solve(self, domain: str, problem: str) -> list[str] | None:
        """Proven-optimal plan, None when kairos proves there is none; other outcomes raise."""
        import kairos

        try:
            parsed = kairos.parse_problem(problem, self._domain(domain))
        except kairos.PddlError as exc:
            raise PlannerError(ERR_ENGINE.format(engine=self.name, detail=exc)) from exc
        result = kairos.Planner().solve(parsed, timeout=self.timeout_s, anytime=True,
                                        threads=1)
        if result.status == kairos.Status.SOLVED and result.plan is not None:
            if result.stop_reason != kairos.StopReason.PROVEN_OPTIMAL:
                raise PlannerTimeoutError(ERR_TIMEOUT.format(engine=self.name,
                                                             timeout_s=self.timeout_s))
            return [step.name.strip("()").split()[0].lower() for step in result.plan.steps]
        if result.status in (kairos.Status.UNSOLVABLE, kairos.Status.NO_PLAN_FOUND):
            return None
        detail = "; ".join(str(d) for d in result.diagnostics) or str(result.status)
        raise PlannerError(ERR_ENGINE.format(engine=self.name, detail=detail))


def reproducible_engine(planner: str | PlannerEngine) -> PlannerEngine:
    """The engine for a planner name whose answers never depend on wall-clock time."""
    if not isinstance(planner, str):
        return planner
    if planner.lower() == "kairos":
        return ReproducibleKairosEngine()
    return get_engine(planner)


@dataclass
class Game:
    """A wired game: the dispatcher plus the simulated pieces it talks to."""

    dispatcher: Dispatcher
    embodiment: TextEmbodiment
    user: SimulatedUser
    clock: SimClock
    events: list[Event] = field(default_factory=list)

    def run(self) -> EndEvent:
        """Play to the end."""
        return self.dispatcher.run()


def build_game(
    personality: Personality,
    *,
    verbal: bool,
    seed: int,
    planner: str | PlannerEngine = "kairos",
    generator: ParameterGenerator | None = None,
    sentences: bool = True,
    on_event: Callable[[Event], None] | None = None,
    user_error_p: float = 0.1,
    language: str = "en",
    reproducible: bool = True,
    pddl_dir: Path | None = None,
    pole_rule: PoleRule = "weighted",
    self_correction: SelfCorrection = "at_end",
    dominance_rule: str = "sum",
) -> Game:
    """Wire a Dispatcher to a TextEmbodiment and a SimulatedUser, all seeded from `seed`.

    `reproducible=False` keeps the planner's own (wall-clock bounded) search, as live
    sessions do. `pole_rule` chooses which pole drives each action, `self_correction` when
    the robot fixes its own off-centre blocks (`DispatcherConfig`); `dominance_rule` who starts.
    With `pddl_dir`, each plan's PDDL domain, problem and plan are written there (numbered),
    so a researcher can open what the planner solved.
    """
    from cognition.generator import RuleBasedGenerator

    clock = SimClock()
    embodiment = TextEmbodiment(clock)
    embodiment.setup()
    embodiment.reset(seed)
    user = SimulatedUser(stream(seed, "user"), clock, error_p=user_error_p)
    sentence_generator = None
    if sentences and verbal:
        from cognition.speech.offline import OfflineSentenceGenerator

        sentence_generator = OfflineSentenceGenerator(stream(seed, "speech"))
    events: list[Event] = []

    def emit(event: Event) -> None:
        events.append(event)
        user.on_event(event)
        if on_event is not None:
            on_event(event)

    on_plan = None
    if pddl_dir is not None:
        directory = Path(pddl_dir)
        counter = iter(range(1, 10_000))

        def on_plan(plan: Plan) -> None:
            dispatcher.prospection.write_files(plan, directory, stem=f"plan{next(counter):03d}")

    edges = DispatcherEdges(
        embodiment=embodiment, human=user, perception=user,
        generator=generator if generator is not None else RuleBasedGenerator(),
        sentences=sentence_generator, clock=clock, emit=emit, language=language, on_plan=on_plan,
    )
    dispatcher = build_dispatcher(personality, verbal=verbal, seed=seed, edges=edges,
                                  engine=reproducible_engine(planner) if reproducible else planner,
                                  pole_rule=pole_rule, self_correction=self_correction,
                                  dominance_rule=dominance_rule)
    return Game(dispatcher=dispatcher, embodiment=embodiment, user=user, clock=clock,
                events=events)


def play_game(personality: Personality, *, verbal: bool, seed: int,
              planner: str | PlannerEngine = "kairos", **kwargs: object) -> list[Event]:
    """Play one game and return all its events (the last one is the EndEvent)."""
    game = build_game(personality, verbal=verbal, seed=seed, planner=planner,
                      **kwargs)  # type: ignore[arg-type]
    game.run()
    return game.events


def _human_line(event: Event) -> str:
    d = event.to_dict()
    kind = d.pop("kind")
    t = d.pop("t")
    if kind == "action":
        body = f"{d['action']} ({d['role']}, {d['pole'] or '-'}) comfort={d['comfort']}"
    elif kind == "plan":
        body = f"[{d['engine']} {d['solve_ms']:.1f} ms, {d['reason']}] " + " ".join(d["steps"])
    else:
        body = ", ".join(f"{k}={v}" for k, v in d.items() if v not in (None, "", (), []))
    return f"{t:8.2f}  {kind:<10} {body}"


def main(argv: Sequence[str] | None = None, out: TextIO | None = None) -> int:
    """CLI entry point; returns the process exit code (0 = valid board at the end)."""
    out = out or sys.stdout
    parser = argparse.ArgumentParser(prog="python -m cognition.play", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--personality", required=True, help='e.g. "C=1,E=0,A=-1"')
    parser.add_argument("--condition", required=True, choices=sorted(CONDITIONS))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--planner", choices=PLANNERS, default="kairos")
    parser.add_argument("--generator", choices=("rules", "default"), default="rules",
                        help="rules: RuleBasedGenerator; default: the trained model if present")
    parser.add_argument("--language", choices=("en", "it"), default="en")
    parser.add_argument("--pole-rule", choices=POLE_RULES, default="weighted",
                        help="weighted: each action draws one of the robot's poles by |w| (the authors' "
                             "rule); catalogue: an action's own pole when the robot has it")
    parser.add_argument("--self-correction", choices=SELF_CORRECTIONS, default="at_end",
                        help="when the robot re-centres its own off-centre blocks: at_end (default), now, "
                             "or human (never)")
    parser.add_argument("--dominance-rule", choices=DOMINANCE_RULES, default="sum",
                        help="who starts: sum (w_E - w_A > 0, ties to the human; the paper's), "
                             "sum_robot_ties, either_pole, human_first")
    parser.add_argument("--json", action="store_true", help="one JSON object per event")
    parser.add_argument("--pddl-dir", type=Path, default=None,
                        help="write every plan's PDDL domain/problem/plan into this folder")
    args = parser.parse_args(argv)
    try:
        personality = Personality.parse(args.personality)
    except PersonalityError as exc:
        parser.error(str(exc))
    generator: ParameterGenerator | None = None
    if args.generator == "default":
        from cognition.generator import default_generator

        generator = default_generator()

    def show(event: Event) -> None:
        line = json.dumps(event.to_dict()) if args.json else _human_line(event)
        print(line, file=out, flush=True)

    game = build_game(personality, verbal=CONDITIONS[args.condition], seed=args.seed,
                      planner=args.planner, generator=generator, on_event=show,
                      language=args.language, pddl_dir=args.pddl_dir, pole_rule=args.pole_rule,
                      self_correction=args.self_correction, dominance_rule=args.dominance_rule)
    end = game.run()
    return 0 if end.valid else 1


if __name__ == "__main__":
    raise SystemExit(main())
