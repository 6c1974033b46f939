"""Mechanics of the Action Dispatcher: corrections, failures, fallbacks, resume, events."""

import io
import json
import subprocess
import sys

import pytest

from cognition.dispatcher import ERR_HUMAN_RETRIES, Dispatcher, DispatcherConfig, DispatcherError
from cognition.events import EVENT_TYPES, ActionEvent
from cognition.game import is_valid_final
from cognition.personality import Personality
from cognition.play import build_game, main
from cognition.prospection import NoPlanError, Prospection
from cognition.text_embodiment import TextEmbodiment

INTROVERT = Personality.parse("E=-1")        # lets the human start
DISAGREEABLE = Personality.parse("C=1,A=-1")  # starts


class ScriptedHuman:
    """Plays the given cells first, then defers to the simulated user."""

    def __init__(self, cells, fallback):
        self.cells = list(cells)
        self.fallback = fallback

    def wait_move(self, board):
        return self.cells.pop(0) if self.cells else self.fallback.wait_move(board)


def kinds(events):
    return [e.kind for e in events]


def test_human_misplacement_is_detected_and_corrected():
    game = build_game(INTROVERT, verbal=True, seed=4, user_error_p=0.0)
    game.dispatcher.human = ScriptedHuman([1], game.user)  # an edge first: impossible board
    end = game.run()
    moves = [e for e in game.events if e.kind == "human_move"]
    assert moves[0].cell == 1 and not moves[0].valid and moves[0].reason
    corrections = [e for e in game.events if e.kind == "correction"]
    assert corrections[0].source_cell == 1 and corrections[0].colour == "B"
    fix = next(e for e in game.events if isinstance(e, ActionEvent) and e.detail.startswith(
        "correction"))
    assert fix.action == "pick_place_precise" and fix.placed_cell == corrections[0].target_cell
    assert end.valid and end.board == "BRB/RBR/BRB" and not end.robot_started


def test_occupied_cell_is_refused_and_the_human_asked_again():
    game = build_game(DISAGREEABLE, verbal=False, seed=2, user_error_p=0.0)
    robot_first = None

    class Human:
        def wait_move(self, board):
            nonlocal robot_first
            occupied = [c for c, v in enumerate(board.cells) if v is not None]
            if robot_first is None:
                robot_first = occupied[0]
                return robot_first
            return game.user.wait_move(board)

    game.dispatcher.human = Human()
    end = game.run()
    refused = [e for e in game.events if e.kind == "human_move" and e.reason ==
               "cell is not free"]
    assert refused and refused[0].cell == robot_first
    assert end.valid


def test_a_human_who_never_moves_possibly_is_a_clear_error():
    game = build_game(INTROVERT, verbal=False, seed=1)

    class Stubborn:
        def wait_move(self, board):
            return 42

    game.dispatcher.human = Stubborn()
    with pytest.raises(DispatcherError) as info:
        game.run()
    assert str(info.value) == ERR_HUMAN_RETRIES.format(n=DispatcherConfig().max_human_retries)
    assert game.events[-1].kind == "error" and game.events[-1].fatal


def test_failed_actions_trigger_replanning_and_the_game_still_ends_valid():
    game = build_game(Personality.parse("C=-1,E=1"), verbal=True, seed=3)
    game.embodiment.fail_p = 0.5
    end = game.run()
    failed = [e for e in game.events if isinstance(e, ActionEvent) and not e.ok]
    assert failed
    assert any(e.kind == "plan" and e.reason == "failure" for e in game.events)
    assert end.valid


def test_perception_changes_trigger_replanning():
    game = build_game(Personality.parse("E=1,A=1"), verbal=True, seed=5)
    game.run()
    assert any(e.kind == "plan" and e.reason == "perception" for e in game.events)
    assert sum(e.kind == "perception" for e in game.events) > 1


def test_speaking_without_a_sentence_generator_emits_requests_with_no_text():
    game = build_game(Personality.parse("E=1"), verbal=True, seed=1, sentences=False)
    game.run()
    sentences = [e for e in game.events if e.kind == "sentence"]
    assert sentences and all(e.sentence is None for e in sentences)
    assert not any("say[" in line for line in game.embodiment.transcript)


def test_sentences_are_said_with_the_generator():
    game = build_game(Personality.parse("E=1"), verbal=True, seed=1)
    game.run()
    said = [e.sentence for e in game.events if e.kind == "sentence"]
    assert said and all(isinstance(s, str) and s for s in said)
    assert sum("say[" in line for line in game.embodiment.transcript) == len(said)


class NoPlanProspection(Prospection):
    def plan(self, state):
        raise NoPlanError("no plan (test)")


def test_without_any_plan_the_game_falls_back_to_task_steps():
    game = build_game(DISAGREEABLE, verbal=True, seed=1)
    d = game.dispatcher
    d.prospection = NoPlanProspection(DISAGREEABLE, verbal=True)
    end = game.run()
    assert end.valid
    plans = [e for e in game.events if e.kind == "plan"]
    assert plans and all(p.engine == "fallback" for p in plans)
    assert any(e.kind == "error" for e in game.events)


def test_max_steps_guard():
    game = build_game(DISAGREEABLE, verbal=True, seed=1)
    game.dispatcher.config = DispatcherConfig(max_steps=2)
    with pytest.raises(DispatcherError):
        game.run()


def test_step_by_step_snapshot_and_resume():
    game = build_game(DISAGREEABLE, verbal=True, seed=8)
    d = game.dispatcher
    for _ in range(6):
        assert d.step()
    snap = json.loads(json.dumps(d.snapshot()))
    assert snap["personality"] == "C=1,E=0,A=-1"

    body = TextEmbodiment(game.clock)
    body.setup()
    body.reset(99)
    body.restore_board(tuple(snap["board"]))
    events = []
    resumed = Dispatcher.resume(
        snap, embodiment=body, human=game.user, perception=game.user,
        prospection=Prospection(DISAGREEABLE, verbal=True), generator=d.generator,
        clock=game.clock, emit=events.append,
    )
    assert resumed.episodic.to_dict() == d.episodic.to_dict()
    end = resumed.run()
    assert end.valid
    assert events[0].kind in ("perception", "plan")
    assert any(e.kind == "plan" and e.reason == "resume" for e in events)


def test_resume_rejects_a_broken_snapshot():
    with pytest.raises(DispatcherError):
        Dispatcher.resume({"version": 1}, embodiment=None)


def test_every_event_is_json_safe_and_typed():
    game = build_game(Personality.parse("C=-1,A=1"), verbal=True, seed=2)
    game.run()
    for event in game.events:
        d = json.loads(json.dumps(event.to_dict()))
        assert d["kind"] in EVENT_TYPES and "t" in d
        if d["kind"] == "action":
            assert {"action", "pole", "verbal", "role", "params", "comfort"} <= set(d)
    assert {"action", "human_move", "perception", "plan", "memory", "end"} <= set(
        kinds(game.events))
    assert is_valid_final(tuple(game.embodiment.observe_board().cells))


def test_cli_json_last_line():
    out = io.StringIO()
    code = main(["--personality", "C=1,E=0,A=-1", "--condition", "speaking", "--seed", "3",
                 "--json"], out=out)
    lines = out.getvalue().strip().splitlines()
    events = [json.loads(line) for line in lines]
    assert code == 0
    assert {"action", "human_move", "perception", "plan", "end"} <= {e["kind"] for e in events}
    last = events[-1]
    assert list(last)[:4] == ["kind", "board", "valid", "robot_started"]
    assert last["kind"] == "end" and last["valid"] is True
    assert last["board"] == "RBR/BRB/RBR" and last["robot_started"] is True


def test_cli_text_output_and_bad_personality(capsys):
    out = io.StringIO()
    assert main(["--personality", "E=-1", "--condition", "not_speaking", "--seed", "1"],
                out=out) == 0
    assert "end" in out.getvalue().splitlines()[-1]
    with pytest.raises(SystemExit) as info:
        main(["--personality", "C=7", "--condition", "speaking"])
    assert info.value.code == 2
    assert "must be a finite number in [-1, 1]" in capsys.readouterr().err


def test_cognition_imports_no_web_or_simulator_stack():
    code = (
        "import sys, cognition.play, cognition.dispatcher, cognition.bench;"
        "bad = [m for m in ('django', 'celery', 'channels', 'pybullet', 'viser')"
        " if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=".", timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.parametrize("text,verbal,seed", [("C=-1,E=1", False, 100), ("C=-1,A=-1", False, 101),
                                              ("E=-1,A=1", True, 100), ("C=1,E=-1", True, 101)])
def test_a_clumsy_user_and_a_failing_arm_still_end_on_a_valid_board(text, verbal, seed):
    game = build_game(Personality.parse(text), verbal=verbal, seed=seed, user_error_p=0.5)
    game.embodiment.fail_p = 0.15
    game.embodiment.wrong_misaligned_p = 0.3
    end = game.run()
    assert end.valid
    assert not game.embodiment.observe_board().misaligned


class RecordingGenerator:
    """Wraps the rule-based generator and records which personality each action got."""

    def __init__(self):
        from cognition.generator import RuleBasedGenerator

        self.inner = RuleBasedGenerator()
        self.calls = []

    def parameters(self, personality, action_text):
        self.calls.append((personality, action_text))
        return self.inner.parameters(personality, action_text)


def test_each_action_is_driven_by_one_pole_drawn_by_abs_weight():
    from collections import Counter

    personality = Personality.parse("E=1,A=-0.5")
    drivers = Counter()
    for seed in range(4):
        gen = RecordingGenerator()
        game = build_game(personality, verbal=True, seed=seed, generator=gen)
        game.run()
        for p, _ in gen.calls:
            assert len(p.poles()) == 1  # the generator sees one pole at a time
        for e in game.events:
            if isinstance(e, ActionEvent) and e.action == "pick_place_precise":
                drivers[e.pole] += 1  # HC is not this robot's: HE or LA by |w|
    assert set(drivers) == {"HE", "LA"}
    assert drivers["HE"] > drivers["LA"]


def test_parameter_poles_all_gives_the_whole_personality():
    personality = Personality.parse("E=1,A=-1")
    gen = RecordingGenerator()
    game = build_game(personality, verbal=False, seed=1, generator=gen)
    game.dispatcher.config = DispatcherConfig(parameter_poles="all")
    game.run()
    assert gen.calls and all(p == personality for p, _ in gen.calls)


def _placement_poles(personality, rule, seeds):
    from collections import Counter

    poles = Counter()
    for seed in seeds:
        game = build_game(personality, verbal=False, seed=seed, sentences=False, pole_rule=rule)
        game.run()
        poles.update(e.pole for e in game.events
                     if isinstance(e, ActionEvent) and e.action.startswith("pick_place"))
    return poles


def test_weighted_rule_draws_either_pole_for_a_placement():
    """The authors' rule: an HC+HE robot's placements are sometimes the extravert's."""
    poles = _placement_poles(Personality.parse("C=1,E=1"), "weighted", range(3))
    assert set(poles) == {"HC", "HE"}


def test_catalogue_rule_gives_placements_their_own_pole():
    poles = _placement_poles(Personality.parse("C=1,E=1"), "catalogue", range(3))
    assert set(poles) == {"HC"}


def test_motivational_actions_express_the_pole_they_motivate_under_both_rules():
    for rule in ("weighted", "catalogue"):
        game = build_game(Personality.parse("C=-1,A=-1"), verbal=True, seed=2, pole_rule=rule)
        game.run()
        motivational = [e for e in game.events if isinstance(e, ActionEvent) and e.role == "motivational"]
        assert motivational
        from cognition.actions import get_action

        assert all(e.pole == get_action(e.action).pole for e in motivational)


def test_same_seed_same_game_under_the_weighted_rule():
    first = build_game(Personality.parse("E=1,A=-1"), verbal=True, seed=7, pole_rule="weighted")
    second = build_game(Personality.parse("E=1,A=-1"), verbal=True, seed=7, pole_rule="weighted")
    first.run()
    second.run()
    def record(game):  # solve_ms is wall time, everything else is decided by the seed
        return [{k: v for k, v in e.to_dict().items() if k != "solve_ms"} for e in game.events]

    assert record(first) == record(second)


def test_an_unknown_pole_rule_is_refused_in_words():
    from cognition.dispatcher import ERR_POLE_RULE

    with pytest.raises(ValueError) as info:
        DispatcherConfig(pole_rule="strongest")  # type: ignore[arg-type]
    assert str(info.value) == ERR_POLE_RULE.format(rule="strongest")
