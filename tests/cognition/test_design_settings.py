"""The study-level design choices change what happens in a real game (text embodiment).

Self-correction: when the robot re-centres its own off-centre blocks; the dominance rule: who
places the first block. Real dispatcher, planner and simulated user; many seeds.
"""

import pytest

from cognition.dispatcher import DispatcherConfig
from cognition.personality import Personality
from cognition.play import build_game
from cognition.prospection import Prospection
from cognition.prospection.dominance import robot_starts

UNSCRUPULOUS = Personality.parse("C=-1")     # places wrongly, so it has mistakes to correct
SEEDS = range(8)


def corrections_of_own_blocks(events) -> list[int]:
    """Indices of the events that re-centre one of the robot's (red) blocks."""
    return [i for i, e in enumerate(events)
            if e.kind == "correction" and e.colour == "R" and e.source_cell == e.target_cell]


def human_moves_after(events, i: int) -> bool:
    return any(e.kind == "human_move" for e in events[i:])


def play(mode: str, seed: int):
    game = build_game(UNSCRUPULOUS, verbal=False, seed=seed, user_error_p=0.0,
                      self_correction=mode)
    end = game.run()
    return game.events, end


def test_now_re_centres_own_blocks_during_the_game():
    during = 0
    for seed in SEEDS:
        events, end = play("now", seed)
        assert end.valid
        during += sum(human_moves_after(events, i) for i in corrections_of_own_blocks(events))
    assert during > 0


def test_at_end_re_centres_own_blocks_only_once_the_board_is_full():
    total = 0
    for seed in SEEDS:
        events, end = play("at_end", seed)
        assert end.valid and end.board.count(".") == 0
        for i in corrections_of_own_blocks(events):
            total += 1
            assert not human_moves_after(events, i)   # the board was already full
    assert total > 0


def test_human_leaves_own_off_centre_blocks_and_the_game_still_finishes():
    left = 0
    for seed in SEEDS:
        events, end = play("human", seed)
        assert end.board.count(".") == 0                # every game finishes, board full
        assert not corrections_of_own_blocks(events)
        left += end.stats.get("left_off_centre", 0)
        assert end.valid == (end.stats.get("left_off_centre", 0) == 0)
    assert left > 0


def test_an_unknown_self_correction_is_refused_in_words():
    with pytest.raises(ValueError, match="unknown self-correction 'later'"):
        DispatcherConfig(self_correction="later")


@pytest.mark.parametrize(("text", "rules_that_let_the_robot_start"), [
    ("E=1,A=1", {"sum_robot_ties", "either_pole"}),      # a tie
    ("E=-1,A=-1", {"sum_robot_ties", "either_pole"}),    # a tie
    ("E=1,A=0", {"sum", "sum_robot_ties", "either_pole"}),
    ("E=-1,A=1", set()),
    ("C=1", {"sum_robot_ties"}),                         # neutral: a tie, no dominant pole
])
def test_dominance_rules_and_their_ties(text, rules_that_let_the_robot_start):
    person = Personality.parse(text)
    starts = {rule for rule in ("sum", "sum_robot_ties", "either_pole", "human_first")
              if robot_starts(person, rule)}
    assert starts == rules_that_let_the_robot_start


def test_the_dominance_rule_decides_who_starts_a_real_game():
    tie = Personality.parse("E=1,A=1")
    for rule, robot_first in (("sum", False), ("either_pole", True)):
        end = build_game(tie, verbal=True, seed=1, dominance_rule=rule).run()
        assert end.robot_started is robot_first and end.valid
    with pytest.raises(ValueError, match="unknown dominance rule"):
        Prospection(tie, verbal=True, dominance_rule="loudest")
