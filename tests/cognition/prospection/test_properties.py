"""Property: with motivational actions, every consistent game state has a valid plan.

This is the claim behind the motivation window (model.motivation_window): no state dead-ends,
whatever the personality, comfort (even far under the threshold), board and turn; and a strict
plan never lets a pole that is beyond the threshold dip under it.
"""

import random

import kairos
from hypothesis import given, settings
from hypothesis import strategies as st

from cognition.personality import Personality
from cognition.prospection import Comfort, PlanningState, Prospection

WEIGHTS = st.sampled_from((-1.0, -0.5, 0.0, 0.5, 1.0))
MAGNITUDE = st.floats(min_value=-2.0, max_value=12.0, allow_nan=False)


@settings(max_examples=30, deadline=None)
@given(c=WEIGHTS, e=WEIGHTS, a=WEIGHTS, mc=MAGNITUDE, me=MAGNITUDE, ma=MAGNITUDE,
       cells=st.integers(0, 9), robot_turn=st.booleans(), verbal=st.booleans(),
       replacements=st.integers(0, 2), wrong=st.booleans(), notified=st.booleans(),
       seed=st.integers(0, 2**16))
def test_every_state_has_a_valid_plan(c, e, a, mc, me, ma, cells, robot_turn, verbal,
                                      replacements, wrong, notified, seed):
    person = Personality(c=c, e=e, a=a)
    sign = {t: (w > 0) - (w < 0) for t, w in zip("CEA", (c, e, a), strict=True)}
    comfort = Comfort(sign["C"] * mc, sign["E"] * me, sign["A"] * ma)
    pro = Prospection(person, verbal=verbal, rng=random.Random(seed))
    state = PlanningState(comfort, cells, robot_turn, replacements, verbal,
                          wrong_pending=wrong, human_notified=notified and not robot_turn)
    plan = pro.plan(state)                      # validated by our simulator inside plan()
    problem = kairos.parse_problem(plan.pddl_problem, kairos.parse_domain(plan.pddl_domain))
    assert kairos.validate(problem, kairos.parse_plan(plan.ipc() or "; empty\n")).valid
    assert not pro.below_threshold(plan.steps[-1].expected_comfort if plan.steps else comfort)
    if not plan.relaxed:        # a pole once beyond the threshold never dips under it again
        under = set(pro.below_threshold(comfort))
        for step in plan.steps:
            now = set(pro.below_threshold(step.expected_comfort))
            assert now <= under, (step, now, under)
            under = now
