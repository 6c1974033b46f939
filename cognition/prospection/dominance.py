"""Who starts the game (paper §3.4, dominance): a named rule, chosen per study.

The paper: "a more dominant individual may start the task ... high extroversion, low
agreeableness might be rewarded for starting the task first". Dominance is therefore
extroversion against agreeableness, and the rules differ only where the paper is silent:

- ``sum`` (default, the paper's reading): dominance = w_E - w_A; the robot starts when it is
  positive (extrovert and/or disagreeable prevails), the human when it is negative. A tie
  (HE+HA, LE+LA, both traits neutral) lets the human start: in a collaborative study the
  participant is invited to begin unless a dominant trait prevails.
- ``sum_robot_ties``: the same sum, but a tie lets the robot start.
- ``either_pole``: the robot starts if it expresses either dominant pole (HE or LA, |w| >= 1/3),
  whatever its other trait (so HE+HA and LE+LA robots start too).
- ``human_first``: the human always starts (dominance not modelled; a control).
C plays no part in any rule.
"""

from __future__ import annotations

from typing import Literal

from cognition.personality import Personality

DominanceRule = Literal["sum", "sum_robot_ties", "either_pole", "human_first"]
DOMINANCE_RULES: tuple[DominanceRule, ...] = ("sum", "sum_robot_ties", "either_pole",
                                              "human_first")
ERR_RULE = "unknown dominance rule {rule!r}: choose one of " + ", ".join(DOMINANCE_RULES)


def dominance(personality: Personality) -> float:
    """Signed dominance score: extroversion minus agreeableness."""
    return personality.weight("E") - personality.weight("A")


def robot_starts(personality: Personality, rule: str = "sum") -> bool:
    """True if the robot places the first block under `rule` (see the module docstring)."""
    if rule == "sum":
        return dominance(personality) > 0.0
    if rule == "sum_robot_ties":
        return dominance(personality) >= 0.0
    if rule == "either_pole":
        return bool({"HE", "LA"} & set(personality.poles()))
    if rule == "human_first":
        return False
    raise ValueError(ERR_RULE.format(rule=rule))
