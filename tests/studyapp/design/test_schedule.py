"""Property tests for studyapp.design.schedule: the paper's design exactly, custom designs within ±1.

Every count is recomputed here from the rows with plain loops, independently of BalanceReport.
"""

from __future__ import annotations

import ast
import itertools
import sys
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cognition.personality import POLES, STUDY_PERSONALITIES
from studyapp.design import schedule
from studyapp.design.schedule import ScheduleError, SchedulePersonality

PAPER = schedule.paper_personalities()
FAST = settings(max_examples=30, deadline=None)

# --------------------------------------------------------------------------------- helpers


def personality_counts(rows):
    counts = Counter()
    for row in rows:
        for spec in row.personalities:
            counts[spec.label] += 1
    return counts


def cell_counts(rows):
    counts = Counter()
    for row in rows:
        for position, spec in enumerate(row.personalities):
            counts[(spec.label, position)] += 1
    return counts


def spread(values):
    values = list(values)
    return max(values) - min(values)


def assert_balanced(rows, design, k, *, exact_personality=False, exact_position=False):
    """Personality counts and (personality, position) counts within ±1, or exact."""
    labels = [p.label for p in design]
    per = personality_counts(rows)
    cells = cell_counts(rows)
    limit = 0 if exact_personality else 1
    assert spread(per[label] for label in labels) <= limit
    limit = 0 if exact_position else 1
    for pos in range(k):
        assert spread(cells[(label, pos)] for label in labels) <= limit
    for label in labels:  # and one personality across the session positions
        assert spread(cells[(label, pos)] for pos in range(k)) <= limit


def poles_of(spec):
    """Independent pole computation: sign of every weight with |w| >= 1/3."""
    out = []
    for trait, w in zip("CEA", spec.weights, strict=True):
        if abs(w) >= 1 / 3:
            out.append(("H" if w >= 0 else "L") + trait)
    return out


# ------------------------------------------------------------------------ the paper's design


def test_paper_personalities_are_the_twelve_two_trait_combinations():
    assert len(PAPER) == 12
    assert len({p.weights for p in PAPER}) == 12
    for p in PAPER:
        assert sorted(abs(w) for w in p.weights) == [0.0, 1.0, 1.0]
    assert [p.label for p in PAPER] == [p.label for p in STUDY_PERSONALITIES]
    assert "HC+LA" in {p.label for p in PAPER}


def test_block_sizes_of_the_paper_design():
    assert schedule.block_sizes(personalities=PAPER, sessions_per_participant=3) == (4, 12)


@FAST
@given(seed=st.integers(min_value=0, max_value=2**63))
def test_paper_design_24_participants_is_exactly_balanced(seed):
    rows = schedule.build_schedule(
        personalities=PAPER, sessions_per_participant=3, participants=24, seed=seed
    )
    assert [r.index for r in rows] == list(range(24))
    per = personality_counts(rows)
    assert all(per[p.label] == 6 for p in PAPER)
    cells = cell_counts(rows)
    assert all(cells[(p.label, pos)] == 2 for p in PAPER for pos in range(3))
    poles = Counter(pole for row in rows for spec in row.personalities for pole in poles_of(spec))
    assert all(poles[pole] == 24 for pole in POLES)
    for row in rows:
        row_poles = [pole for spec in row.personalities for pole in poles_of(spec)]
        assert sorted(row_poles) == sorted(POLES)  # each trait once high, once low
        assert len(set(row.personalities)) == 3
    report = schedule.balance_report(rows, personalities=PAPER)
    assert report.paper_design and report.paper_constraints
    assert report.paper_violations == ()
    assert report.max_deviation == 0 and report.pole_spread == 0
    assert report.pole_complete_rows == 24


@FAST
@given(seed=st.integers(min_value=0, max_value=2**32))
def test_paper_design_every_prefix_is_balanced_and_blocks_are_exact(seed):
    rows = schedule.build_schedule(
        personalities=PAPER, sessions_per_participant=3, participants=48, seed=seed
    )
    for n in range(1, 49):
        assert_balanced(
            rows[:n], PAPER, 3, exact_personality=n % 4 == 0, exact_position=n % 12 == 0
        )
    for block in range(12):  # each block of 4 meets every personality exactly once
        members = rows[4 * block : 4 * block + 4]
        assert sorted(s.label for r in members for s in r.personalities) == sorted(
            p.label for p in PAPER
        )


@FAST
@given(n=st.integers(min_value=0, max_value=60), seed=st.integers(min_value=0, max_value=2**32))
def test_paper_design_any_participant_count_balances_within_one(n, seed):
    rows = schedule.build_schedule(
        personalities=PAPER, sessions_per_participant=3, participants=n, seed=seed
    )
    assert len(rows) == n
    assert_balanced(rows, PAPER, 3)
    report = schedule.balance_report(rows, personalities=PAPER)
    assert report.pole_complete_rows == n and report.pole_spread == 0
    assert report.paper_constraints == (n > 0 and n % 12 == 0)


def test_paper_design_is_recognised_whatever_the_labels_and_order():
    relabelled = [
        SchedulePersonality(label=f"robot-{i}", c=p.c, e=p.e, a=p.a) for i, p in enumerate(PAPER)
    ]
    relabelled.reverse()
    rows = schedule.build_schedule(
        personalities=relabelled, sessions_per_participant=3, participants=24, seed=3
    )
    report = schedule.balance_report(rows, personalities=relabelled)
    assert report.paper_constraints
    assert set(report.personality_counts) == {p.label for p in relabelled}


# ------------------------------------------------------------------ determinism and stability


def test_same_seed_same_rows_different_seed_different_rows():
    def build(seed):
        return schedule.build_schedule(
            personalities=PAPER, sessions_per_participant=3, participants=24, seed=seed
        )

    assert build(7) == build(7)
    assert build(7) != build(8)


def test_does_not_use_or_disturb_global_random():
    import random

    random.seed(123)
    expected = random.random()
    random.seed(123)
    schedule.build_schedule(
        personalities=PAPER, sessions_per_participant=3, participants=24, seed=1
    )
    assert random.random() == expected


@FAST
@given(
    m=st.integers(min_value=1, max_value=9),
    k=st.integers(min_value=1, max_value=4),
    n=st.integers(min_value=0, max_value=30),
    seed=st.integers(min_value=0, max_value=2**32),
)
def test_prefix_stable_so_growing_a_study_never_reshuffles_given_rows(m, k, n, seed):
    design = [SchedulePersonality(label=f"P{i}", c=i / 10, e=0.0, a=0.0) for i in range(m)]
    k = min(k, m)
    full = schedule.build_schedule(personalities=design, sessions_per_participant=k,
                                   participants=n + 7, seed=seed)
    assert schedule.build_schedule(personalities=design, sessions_per_participant=k,
                                   participants=n, seed=seed) == full[:n]


# ------------------------------------------------------------------------ custom designs

WEIGHTS = st.sampled_from([-1.0, -0.5, 0.0, 0.5, 1.0])


@st.composite
def designs(draw, *, max_size=10):
    triples = draw(
        st.lists(st.tuples(WEIGHTS, WEIGHTS, WEIGHTS), min_size=1, max_size=max_size, unique=True)
    )
    return [SchedulePersonality(label=f"P{i}", c=c, e=e, a=a) for i, (c, e, a) in enumerate(triples)]


@settings(max_examples=60, deadline=None)
@given(data=st.data(), seed=st.integers(min_value=0, max_value=2**32))
def test_custom_design_balances_within_one_and_never_repeats(data, seed):
    design = data.draw(designs())
    m = len(design)
    k = data.draw(st.integers(min_value=1, max_value=m))
    n = data.draw(st.integers(min_value=0, max_value=3 * m + 5))
    rows = schedule.build_schedule(
        personalities=design, sessions_per_participant=k, participants=n, seed=seed
    )
    assert len(rows) == n
    assert all(len(r.personalities) == k for r in rows)
    assert all(len(set(r.personalities)) == k for r in rows)
    block, superblock = schedule.block_sizes(personalities=design, sessions_per_participant=k)
    for j in range(n + 1):
        assert_balanced(
            rows[:j], design, k,
            exact_personality=j % block == 0, exact_position=j % superblock == 0,
        )
    check_report(rows, design, k)


@settings(max_examples=30, deadline=None)
@given(data=st.data(), seed=st.integers(min_value=0, max_value=2**32))
def test_more_sessions_than_personalities_repeats_evenly_when_allowed(data, seed):
    design = data.draw(designs(max_size=4))
    m = len(design)
    k = data.draw(st.integers(min_value=m + 1, max_value=m + 5))
    n = data.draw(st.integers(min_value=0, max_value=2 * m + 3))
    with pytest.raises(ScheduleError) as err:
        schedule.build_schedule(personalities=design, sessions_per_participant=k,
                                participants=n, seed=seed)
    assert str(err.value) == schedule.ERR_TOO_MANY_SESSIONS.format(sessions=k, personalities=m)
    rows = schedule.build_schedule(personalities=design, sessions_per_participant=k,
                                   participants=n, seed=seed, allow_repeats=True)
    for row in rows:  # within a participant, each personality floor(k/m) or ceil(k/m) times
        per = Counter(row.personalities)
        assert {per[p] for p in design} <= {k // m, -(-k // m)}
    assert_balanced(rows, design, k)
    report = check_report(rows, design, k)
    assert report.balanced


def check_report(rows, design, k):
    """The report agrees with an independent count."""
    report = schedule.balance_report(rows, personalities=design)
    labels = [p.label for p in design]
    per = personality_counts(rows)
    cells = cell_counts(rows)
    assert report.participants == len(rows)
    assert report.sessions_per_participant == (k if rows else 0)
    assert dict(report.personality_counts) == {label: per[label] for label in labels}
    assert list(report.personality_counts) == labels
    kk = report.sessions_per_participant
    assert dict(report.position_counts) == {
        label: tuple(cells[(label, pos)] for pos in range(kk)) for label in labels
    }
    poles = Counter(pole for row in rows for spec in row.personalities for pole in poles_of(spec))
    assert dict(report.pole_counts) == {pole: poles[pole] for pole in POLES}
    used = [pole for pole in POLES if any(pole in poles_of(p) for p in design)]
    assert report.pole_spread == (spread(poles[p] for p in used) if used else 0)
    assert report.personality_spread == spread(per[label] for label in labels)
    expected_position = max(
        [spread(cells[(label, pos)] for label in labels) for pos in range(kk)]
        + [spread(cells[(label, pos)] for pos in range(kk)) for label in labels if kk],
        default=0,
    )
    assert report.position_spread == expected_position
    assert report.max_deviation == max(report.personality_spread, report.position_spread)
    assert report.repeat_rows == sum(len(set(r.personalities)) < len(r.personalities) for r in rows)
    row_poles = [Counter(p for s in r.personalities for p in poles_of(s)) for r in rows]
    assert report.pole_repeat_rows == sum(any(v > 1 for v in c.values()) for c in row_poles)
    assert report.pole_complete_rows == sum(
        bool(used) and all(c[p] == 1 for p in used) for c in row_poles
    )
    assert not report.paper_design
    assert report.paper_violations == (schedule.VIOLATION_NOT_PAPER,)
    assert report.max_deviation <= 1
    return report


def test_pole_coverage_when_the_design_allows_it():
    # The paper's 12 with 2 sessions: rows of two personalities sharing no pole exist.
    for seed in range(5):
        rows = schedule.build_schedule(
            personalities=PAPER, sessions_per_participant=2, participants=24, seed=seed
        )
        report = schedule.balance_report(rows, personalities=PAPER)
        assert report.pole_repeat_rows == 0 and report.max_deviation == 0
    # Six single-pole personalities, 3 sessions: nobody meets a pole twice.
    singles = [
        SchedulePersonality(label=pole, c=w if t == "C" else 0.0, e=w if t == "E" else 0.0,
                        a=w if t == "A" else 0.0)
        for t in "CEA" for pole, w in ((f"H{t}", 1.0), (f"L{t}", -1.0))
    ]
    rows = schedule.build_schedule(
        personalities=singles, sessions_per_participant=6, participants=12, seed=0
    )
    report = schedule.balance_report(rows, personalities=singles)
    assert report.pole_complete_rows == 12 and report.max_deviation == 0


def test_one_personality_one_session():
    only = [SchedulePersonality(label="solo", c=1, e=0, a=0)]
    rows = schedule.build_schedule(
        personalities=only, sessions_per_participant=1, participants=3, seed=0
    )
    assert [r.labels for r in rows] == [("solo",)] * 3


# ----------------------------------------------------------------------------- the report


def test_report_of_a_partial_paper_schedule_names_its_violations():
    rows = schedule.build_schedule(
        personalities=PAPER, sessions_per_participant=3, participants=4, seed=0
    )
    report = schedule.balance_report(rows, personalities=PAPER)
    assert report.paper_design and not report.paper_constraints
    assert report.personality_spread == 0  # one complete block
    assert report.paper_violations == (schedule.VIOLATION_POSITION_COUNTS.format(low=0, high=1),)
    assert report.balanced


def test_report_accepts_rows_of_completed_sessions_only():
    full = schedule.build_schedule(
        personalities=PAPER, sessions_per_participant=3, participants=24, seed=0
    )
    done = [schedule.ScheduleRow(index=r.index, personalities=r.personalities[:1]) for r in full]
    report = schedule.balance_report(done, personalities=PAPER, sessions_per_participant=3)
    assert report.sessions_per_participant == 3
    assert sum(report.personality_counts.values()) == 24
    assert all(counts[1:] == (0, 0) for counts in report.position_counts.values())
    assert schedule.VIOLATION_INCOMPLETE.format(count=24) in report.paper_violations


def test_report_of_no_rows():
    report = schedule.balance_report([], personalities=PAPER, sessions_per_participant=3)
    assert report.participants == 0 and report.max_deviation == 0
    assert report.paper_violations == (schedule.VIOLATION_NO_ROWS,)


def test_report_rejects_a_personality_outside_the_design():
    stranger = SchedulePersonality(label="stranger", c=0.5, e=0.5, a=0.5)
    rows = [schedule.ScheduleRow(index=0, personalities=(stranger,))]
    with pytest.raises(ScheduleError) as err:
        schedule.balance_report(rows, personalities=PAPER)
    assert str(err.value) == schedule.ERR_UNKNOWN_PERSONALITY.format(index=0, label="stranger")


# ----------------------------------------------------------------------------- bad designs


def build(personalities=PAPER, k=3, n=24):
    return schedule.build_schedule(
        personalities=personalities, sessions_per_participant=k, participants=n, seed=0
    )


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"personalities": []}, schedule.ERR_NO_PERSONALITIES),
        ({"k": 0}, schedule.ERR_BAD_SESSIONS.format(value=0)),
        ({"k": True}, schedule.ERR_BAD_SESSIONS.format(value=True)),
        ({"n": -1}, schedule.ERR_BAD_PARTICIPANTS.format(value=-1)),
        ({"k": 13}, schedule.ERR_TOO_MANY_SESSIONS.format(sessions=13, personalities=12)),
        (
            {"personalities": [*PAPER, SchedulePersonality(label="HC+HE", c=0.5, e=0, a=0)]},
            schedule.ERR_DUPLICATE_LABEL.format(label="HC+HE"),
        ),
        (
            {"personalities": [*PAPER, SchedulePersonality(label="copy", c=1, e=1, a=0)]},
            schedule.ERR_DUPLICATE_WEIGHTS.format(first="HC+HE", second="copy"),
        ),
    ],
)
def test_bad_designs_are_refused_with_a_clear_message(kwargs, message):
    with pytest.raises(ScheduleError) as err:
        build(**kwargs)
    assert str(err.value) == message


def test_bad_personality_specs():
    with pytest.raises(ScheduleError) as err:
        SchedulePersonality(label="", c=0, e=0, a=0)
    assert str(err.value) == schedule.ERR_EMPTY_LABEL
    with pytest.raises(ScheduleError) as err:
        SchedulePersonality(label="wild", c=1.5, e=0, a=0)
    assert str(err.value).startswith(schedule.ERR_BAD_WEIGHTS.format(label="wild", reason=""))
    assert SchedulePersonality(label="x", c=1, e=0, a=-1) == SchedulePersonality(label="x", c=1.0, e=0.0,
                                                                          a=-1.0)
    assert SchedulePersonality(label="x", c=1, e=0, a=-1).poles == ("HC", "LA")


def test_zero_participants_is_an_empty_schedule():
    assert build(n=0) == []


# --------------------------------------------------------------------------------- purity


def test_schedule_module_is_pure():
    """No Django (nor any third-party package): only the stdlib and cognition."""
    source = Path(schedule.__file__).read_text()
    roots = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            roots.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            roots.add(node.module.split(".")[0])
    assert roots - {"__future__", "cognition"} <= set(sys.stdlib_module_names)
    assert "django" not in roots


def test_itertools_sanity_of_the_paper_block_construction():
    """The 4 sign vectors of one parity give 4 rows covering the 12 personalities once."""
    for parity in (1, -1):
        vectors = [v for v in itertools.product((1, -1), repeat=3) if v[0] * v[1] * v[2] == parity]
        met = [w for c, e, a in vectors for w in ((c, e, 0), (-c, 0, a), (0, -e, -a))]
        assert sorted(met) == sorted(tuple(int(x) for x in p.weights) for p in PAPER)
