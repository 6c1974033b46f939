"""What Episodic Memory learned changes what Prospection plans (paper §3.4, issue 18).

A memory that learned a pole's motivational actions pay off in a perceived state expects a
motivation to restore more comfort there; the plan metric (the comfort deficit, see
cognition/prospection/README.md) then makes motivating worth it in states where the untrained
memory's prior does not. Real planner, real memory learning, many states: the trained rate
must be clearly higher, and every plan must still keep comfort above the threshold.
"""

import dataclasses
import random

from cognition.memory.episodic import EpisodicMemory
from cognition.perception.user_state import ATTENTIONS, EMOTIONS, UserState
from cognition.personality import STUDY_PERSONALITIES, trait_of
from cognition.prospection import Comfort, PlanningState, Prospection
from cognition.prospection.comfort import pole_sign

N_STATES = 60


def trained(verbal: bool, user: UserState, pole: str, rounds: int = 10) -> EpisodicMemory:
    """A memory in which every action of `pole` met its expected reaction in `user`'s state."""
    memory = EpisodicMemory.initial(verbal=verbal)
    for _ in range(rounds):
        for action in memory.options(pole):
            memory.update(user, action.id, memory.expected_outcome(user, action.id))
    return memory


def states(seed: int) -> list[tuple[Prospection, UserState, PlanningState]]:
    """Mid-game states: random personality, condition, comfort near the threshold, board."""
    rng = random.Random(seed)
    out = []
    for _ in range(N_STATES):
        person = rng.choice([p for p in STUDY_PERSONALITIES if p.poles()])
        verbal = rng.random() < 0.5
        pro = Prospection(person, verbal=verbal)
        th = pro.model.threshold
        values = {"C": 0.0, "E": 0.0, "A": 0.0}
        for pole in person.poles():
            values[trait_of(pole)] = pole_sign(pole) * (th + rng.uniform(0.3, 2.5))
        cells = rng.randint(2, 6)
        state = PlanningState(Comfort(values["C"], values["E"], values["A"]), cells,
                              rng.random() < 0.5, 0, verbal, False)
        user = UserState(rng.choice(EMOTIONS), rng.choice(ATTENTIONS), "sim")
        out.append((pro, user, state))
    return out


def motivations(pro: Prospection, state: PlanningState, memory: EpisodicMemory,
                user: UserState, pole: str) -> int:
    """Steps motivating `pole` in the plan made with `memory`'s shares; checks the plan."""
    shares = {p: memory.reward_share(p, user) for p in pro.personality.poles()}
    plan = pro.plan(dataclasses.replace(state, motivation_share=tuple(sorted(shares.items()))))
    if not plan.relaxed:
        for step in plan.steps:
            assert not pro.below_threshold(step.expected_comfort), plan.action_ids()
    return sum(s.kind == "motivational" and s.pole == pole for s in plan.steps)


def test_a_memory_that_learned_motivation_pays_off_plans_it_more_often():
    untrained_n = trained_n = more = fewer = 0
    for pro, user, state in states(seed=18):
        pole = pro.personality.poles()[0]
        memory, learned = EpisodicMemory.initial(verbal=state.verbal), trained(
            state.verbal, user, pole)
        assert memory.reward_share(pole, user) < learned.reward_share(pole, user)
        u = motivations(pro, state, memory, user, pole)
        t = motivations(pro, state, learned, user, pole)
        untrained_n, trained_n = untrained_n + u, trained_n + t
        more, fewer = more + (t > u), fewer + (t < u)
    print(f"motivations of the learned pole per plan: untrained {untrained_n / N_STATES:.2f},"
          f" trained {trained_n / N_STATES:.2f}; plans with more {more}, fewer {fewer}"
          f" of {N_STATES}")
    assert trained_n >= 1.2 * untrained_n
    assert more >= 3 * max(fewer, 1)


def test_an_unlearned_pole_plans_as_the_prior():
    pro, user, state = states(seed=3)[0]
    memory = EpisodicMemory.initial(verbal=state.verbal)
    shares = {p: memory.reward_share(p, user) for p in pro.personality.poles()}
    assert all(0.0 < s < 1.0 for s in shares.values())
    assert pro.plan(state).steps   # no shares given: the prior
