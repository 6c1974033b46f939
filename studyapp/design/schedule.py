"""Counterbalanced personality schedules, generated in advance (pure: no Django).

Why pure: a schedule is the study's design, fixed before anyone enrolls. Keeping it free of Django
lets services, commands and the dashboard share it and lets property tests check its balance.

Why rows in advance: enrollment then only hands out "the next unused row", so balance never
depends on timing or on ``random`` at enrollment (the mistake peers make).

Two constructions, both built block by block so that *every prefix* of the rows is balanced too
(the first participants to enroll are as balanced as the final sample) and so that
``build_schedule(participants=n)[:j] == build_schedule(participants=j)`` (prefix-stable: adding
participants later never reshuffles rows already handed out):

* The paper's design (§4.3: the 12 two-trait personalities, 3 sessions). A participant's row is
  one C+E, one C+A and one E+A personality chosen so each trait is met once high and once low.
  Such rows are given by a sign vector (c, e, a) -> (c,e,0), (-c,0,a), (0,-e,-a). The four vectors
  with c*e*a = +1 (and likewise the four with -1) give four rows that together contain each of
  the 12 personalities exactly once: that is a **block of 4 participants**. Three blocks whose
  session orders follow a 3x3 Latin square form a **superblock of 12 participants** in which
  every personality is met exactly once in every session position. 24 participants = 2
  superblocks: each personality 6 times, 2 per position, each pole 24 times.
* Any other design (m personalities, k sessions): a cyclic order of the personalities, rows are
  its windows of k consecutive entries. With g = gcd(m, k), blocks of m/g participants meet each
  personality exactly k/g times, and a superblock of m participants meets every personality
  exactly once per position. No personality repeats within a row when k <= m. The cyclic order
  is chosen (hill climbing from the seed) to avoid meeting a pole twice, which is as much pole
  coverage as a design allows without giving up count balance.
"""

from __future__ import annotations

import itertools
import math
import random
from collections import Counter
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace

from cognition.personality import POLES, STUDY_PERSONALITIES, Personality, PersonalityError

ERR_NO_PERSONALITIES = "a design needs at least one personality"
ERR_BAD_SESSIONS = "sessions per participant must be an integer >= 1, got {value!r}"
ERR_BAD_PARTICIPANTS = "participants must be an integer >= 0, got {value!r}"
ERR_TOO_MANY_SESSIONS = (
    "{sessions} sessions per participant but only {personalities} personalities: a participant "
    "would meet a personality twice (pass allow_repeats=True to accept that)"
)
ERR_DUPLICATE_LABEL = "personality label {label!r} appears twice in the design"
ERR_DUPLICATE_WEIGHTS = "personalities {first!r} and {second!r} have the same weights"
ERR_EMPTY_LABEL = "a personality needs a non-empty label"
ERR_BAD_WEIGHTS = "personality {label!r}: {reason}"
ERR_UNKNOWN_PERSONALITY = (
    "row {index} contains {label!r}, which is not one of the design's personalities"
)

# Why a paper design fails its constraints, as the dashboard shows them.
VIOLATION_NOT_PAPER = "not the paper's design (the 12 two-trait personalities, 3 sessions)"
VIOLATION_NO_ROWS = "no participants"
VIOLATION_INCOMPLETE = "{count} participant(s) do not have exactly 3 sessions"
VIOLATION_POLES = "{count} participant(s) do not meet all 6 poles exactly once"
VIOLATION_PERSONALITY_COUNTS = "personality counts are not all equal (min {low}, max {high})"
VIOLATION_POLE_COUNTS = "pole counts are not all equal (min {low}, max {high})"
VIOLATION_POSITION_COUNTS = (
    "personality × session position counts are not all equal (min {low}, max {high})"
)

#: Hill-climbing steps spent looking for a pole-friendly cyclic order (custom designs only).
POLE_SEARCH_STEPS = 1500
#: ...restarting from a fresh shuffle after this many steps without a new best.
POLE_SEARCH_PATIENCE = 200
#: Bound on steps x k^2 (the cost of one step), so long rows keep a build in tens of ms.
POLE_SEARCH_WORK = 24_000


class ScheduleError(ValueError):
    """A design that cannot be scheduled: no personalities, bad counts, duplicates."""


@dataclass(frozen=True)
class SchedulePersonality:
    """One personality of a design: a label plus C, E, A weights (frozen: used as a dict key)."""

    label: str
    c: float
    e: float
    a: float

    def __post_init__(self) -> None:
        if not isinstance(self.label, str) or not self.label.strip():
            raise ScheduleError(ERR_EMPTY_LABEL)
        try:
            p = Personality(c=self.c, e=self.e, a=self.a)
        except PersonalityError as exc:
            raise ScheduleError(ERR_BAD_WEIGHTS.format(label=self.label, reason=exc)) from None
        # Normalised floats, so DB values (1.0) and literals (1) compare and hash equal.
        object.__setattr__(self, "c", p.c)
        object.__setattr__(self, "e", p.e)
        object.__setattr__(self, "a", p.a)

    @classmethod
    def from_personality(
        cls, personality: Personality, *, label: str | None = None
    ) -> SchedulePersonality:
        """Wrap a cognition Personality; the label defaults to its canonical one ("HC+LA")."""
        return cls(
            label=label or personality.label, c=personality.c, e=personality.e, a=personality.a
        )

    @property
    def weights(self) -> tuple[float, float, float]:
        """(c, e, a): the identity of a personality regardless of its label."""
        return (self.c, self.e, self.a)

    @property
    def poles(self) -> tuple[str, ...]:
        """Non-neutral poles, e.g. ("HC", "LA"); what pole coverage and pole counts are about."""
        return Personality(c=self.c, e=self.e, a=self.a).poles()

    def to_personality(self) -> Personality:
        """The cognition Personality that a session with this spec runs."""
        return Personality(c=self.c, e=self.e, a=self.a)


@dataclass(frozen=True)
class ScheduleRow:
    """One participant's sessions in order; ``index`` is the 0-based enrollment order."""

    index: int
    personalities: tuple[SchedulePersonality, ...]

    @property
    def labels(self) -> tuple[str, ...]:
        """Personality labels in session order (for CSV export and logs)."""
        return tuple(p.label for p in self.personalities)


@dataclass(frozen=True)
class BalanceReport:
    """The balance a set of rows achieves, for the dashboard and for tests.

    Spreads are max - min: 0 is perfectly even, 1 is the best possible when the slots do not
    divide evenly. ``position_spread`` is the worse of "within one session position, across
    personalities" and "within one personality, across positions".
    """

    participants: int
    sessions_per_participant: int
    personality_counts: Mapping[str, int]  # label -> sessions, in design order
    pole_counts: Mapping[str, int]  # every pole in POLES -> sessions expressing it
    position_counts: Mapping[str, tuple[int, ...]]  # label -> counts at positions 1..k
    personality_spread: int
    position_spread: int
    pole_spread: int  # over the poles the design's personalities express
    repeat_rows: int  # participants meeting some personality more than once
    pole_repeat_rows: int  # participants meeting some pole more than once
    pole_complete_rows: int  # participants meeting every pole of the design exactly once
    paper_design: bool  # the paper's 12 personalities with 3 sessions
    paper_violations: tuple[str, ...]  # why the paper's constraints fail; empty when they hold

    @property
    def max_deviation(self) -> int:
        """The worst spread of personality and position counts (<= 1 means balanced)."""
        return max(self.personality_spread, self.position_spread)

    @property
    def paper_constraints(self) -> bool:
        """True when this is the paper's design and every §4.3 constraint holds exactly."""
        return self.paper_design and not self.paper_violations

    @property
    def balanced(self) -> bool:
        """Counts within ±1 and no personality met twice (unless k > number of personalities)."""
        may_repeat = self.sessions_per_participant > len(self.personality_counts)
        return self.max_deviation <= 1 and (may_repeat or self.repeat_rows == 0)


def paper_personalities() -> tuple[SchedulePersonality, ...]:
    """The paper's 12 personalities (two traits at ±1, the third 0), labelled like "HC+LA"."""
    return tuple(SchedulePersonality.from_personality(p) for p in STUDY_PERSONALITIES)


_PAPER_WEIGHTS = frozenset(p.weights for p in paper_personalities())


def is_paper_design(
    *, personalities: Sequence[SchedulePersonality], sessions_per_participant: int
) -> bool:
    """Whether the paper's pole-covering construction applies (labels and order do not matter)."""
    weights = [p.weights for p in personalities]
    return (
        sessions_per_participant == 3
        and len(weights) == len(_PAPER_WEIGHTS)
        and set(weights) == _PAPER_WEIGHTS
    )


def block_sizes(
    *, personalities: Sequence[SchedulePersonality], sessions_per_participant: int
) -> tuple[int, int]:
    """(block, superblock) in participants: after every complete block each personality has been
    met equally often; after every complete superblock, equally often in every position."""
    _check_schedulable(personalities, sessions_per_participant, allow_repeats=True)
    m, k = len(personalities), sessions_per_participant
    return (m // math.gcd(m, k), m)


def build_schedule(
    *,
    personalities: Sequence[SchedulePersonality],
    sessions_per_participant: int,
    participants: int,
    seed: int,
    allow_repeats: bool = False,
) -> list[ScheduleRow]:
    """The whole schedule of one condition: ``participants`` rows, deterministic from ``seed``.

    Balance: personality counts within ±1, (personality, position) counts within ±1, for the
    whole schedule and for every prefix of it; exact after complete blocks (see ``block_sizes``).
    """
    design = tuple(personalities)
    _check_schedulable(design, sessions_per_participant, allow_repeats=allow_repeats)
    if isinstance(participants, bool) or not isinstance(participants, int) or participants < 0:
        raise ScheduleError(ERR_BAD_PARTICIPANTS.format(value=participants))
    rng = random.Random(seed)
    if is_paper_design(personalities=design, sessions_per_participant=sessions_per_participant):
        rows: Iterator[tuple[SchedulePersonality, ...]] = _paper_rows(design, rng)
    else:
        rows = _cyclic_rows(design, sessions_per_participant, rng)
    return [
        ScheduleRow(index=i, personalities=row)
        for i, row in enumerate(itertools.islice(rows, participants))
    ]


def balance_report(
    rows: Sequence[ScheduleRow],
    *,
    personalities: Sequence[SchedulePersonality],
    sessions_per_participant: int | None = None,
) -> BalanceReport:
    """Count what ``rows`` achieve. Rows may be partial (e.g. only sessions already completed);
    ``sessions_per_participant`` defaults to the longest row."""
    design = tuple(personalities)
    _check_schedulable(design, 1, allow_repeats=True)
    _check_known(rows, design)
    k = sessions_per_participant
    if k is None:
        k = max((len(r.personalities) for r in rows), default=0)
    labels = [p.label for p in design]
    design_poles = sorted({pole for p in design for pole in p.poles}, key=POLES.index)
    tally = _tally_rows(rows, design_poles)

    position_counts = {
        label: tuple(tally.per_cell[(label, pos)] for pos in range(k)) for label in labels
    }
    by_position = [[position_counts[label][pos] for label in labels] for pos in range(k)]
    position_spread = max(
        [_spread(col) for col in by_position] + [_spread(c) for c in position_counts.values()],
        default=0,
    )
    paper = is_paper_design(personalities=design, sessions_per_participant=k)
    report = BalanceReport(
        participants=len(rows),
        sessions_per_participant=k,
        personality_counts={label: tally.per_personality[label] for label in labels},
        pole_counts={pole: tally.per_pole[pole] for pole in POLES},
        position_counts=position_counts,
        personality_spread=_spread([tally.per_personality[label] for label in labels]),
        position_spread=position_spread,
        pole_spread=_spread([tally.per_pole[p] for p in design_poles]),
        repeat_rows=tally.repeat_rows,
        pole_repeat_rows=tally.pole_repeat_rows,
        pole_complete_rows=tally.pole_complete_rows,
        paper_design=paper,
        paper_violations=(),
    )
    return _with_paper_violations(report, rows, by_position)


# ---------------------------------------------------------------------------------------------
# internals


def _check_schedulable(
    personalities: Sequence[SchedulePersonality], sessions: int, *, allow_repeats: bool
) -> None:
    if not personalities:
        raise ScheduleError(ERR_NO_PERSONALITIES)
    if isinstance(sessions, bool) or not isinstance(sessions, int) or sessions < 1:
        raise ScheduleError(ERR_BAD_SESSIONS.format(value=sessions))
    labels: set[str] = set()
    weights: dict[tuple[float, float, float], str] = {}
    for p in personalities:
        if p.label in labels:
            raise ScheduleError(ERR_DUPLICATE_LABEL.format(label=p.label))
        labels.add(p.label)
        if p.weights in weights:
            raise ScheduleError(
                ERR_DUPLICATE_WEIGHTS.format(first=weights[p.weights], second=p.label)
            )
        weights[p.weights] = p.label
    if sessions > len(personalities) and not allow_repeats:
        raise ScheduleError(
            ERR_TOO_MANY_SESSIONS.format(sessions=sessions, personalities=len(personalities))
        )


def _check_known(rows: Sequence[ScheduleRow], design: Sequence[SchedulePersonality]) -> None:
    """Refuse rows holding a personality outside the design: counting it would silently skew
    every spread (its label has no slot in the report)."""
    known = set(design)
    for row in rows:
        for spec in row.personalities:
            if spec not in known:
                raise ScheduleError(
                    ERR_UNKNOWN_PERSONALITY.format(index=row.index, label=spec.label)
                )


@dataclass
class _RowTally:
    """Raw counts over the rows, gathered in one pass for ``balance_report`` to summarise."""

    per_personality: Counter[str] = field(default_factory=Counter)
    per_pole: Counter[str] = field(default_factory=Counter)
    per_cell: Counter[tuple[str, int]] = field(default_factory=Counter)  # (label, position)
    repeat_rows: int = 0
    pole_repeat_rows: int = 0
    pole_complete_rows: int = 0


def _tally_rows(rows: Sequence[ScheduleRow], design_poles: Sequence[str]) -> _RowTally:
    """Count sessions per personality, pole and (personality, position), and the participants
    who repeat a personality or a pole or who meet every pole of the design exactly once."""
    tally = _RowTally()
    for row in rows:
        row_poles: Counter[str] = Counter()
        for position, spec in enumerate(row.personalities):
            tally.per_personality[spec.label] += 1
            tally.per_cell[(spec.label, position)] += 1
            row_poles.update(spec.poles)
        tally.per_pole.update(row_poles)
        tally.repeat_rows += len(set(row.personalities)) < len(row.personalities)
        tally.pole_repeat_rows += any(n > 1 for n in row_poles.values())
        tally.pole_complete_rows += bool(design_poles) and all(row_poles[p] == 1 for p in design_poles)
    return tally


def _spread(values: Sequence[int]) -> int:
    return max(values) - min(values) if values else 0


def _paper_rows(
    design: Sequence[SchedulePersonality], rng: random.Random
) -> Iterator[tuple[SchedulePersonality, ...]]:
    """Endless rows of the paper's design, superblock after superblock (see module docstring)."""
    by_weights = {p.weights: p for p in design}
    signs = list(itertools.product((1.0, -1.0), repeat=3))
    parity_sets = {
        parity: [v for v in signs if v[0] * v[1] * v[2] == parity] for parity in (1.0, -1.0)
    }
    block_no = 0
    parity_pair: list[float] = []
    while True:
        # Latin square: type t (0 = C+E, 1 = C+A, 2 = E+A) sits at position (base[t] + shift[b]) % 3
        # in block b, so across the superblock's 3 blocks each personality visits every position.
        base = rng.sample(range(3), 3)
        shifts = rng.sample(range(3), 3)
        for shift in shifts:
            if block_no % 2 == 0:  # alternate the two halves of the 8 rows, in a random order
                parity_pair = rng.sample((1.0, -1.0), 2)
            vectors = rng.sample(parity_sets[parity_pair[block_no % 2]], 4)
            for c, e, a in vectors:
                triple = (
                    by_weights[(c, e, 0.0)],  # C+E
                    by_weights[(-c, 0.0, a)],  # C+A: the other C pole
                    by_weights[(0.0, -e, -a)],  # E+A: the other E pole and the other A pole
                )
                row: list[SchedulePersonality] = list(triple)
                for t, spec in enumerate(triple):
                    row[(base[t] + shift) % 3] = spec
                yield tuple(row)
            block_no += 1


def _cyclic_rows(
    design: Sequence[SchedulePersonality], k: int, rng: random.Random
) -> Iterator[tuple[SchedulePersonality, ...]]:
    """Endless rows of a custom design: windows of a pole-friendly cyclic order, superblock after
    superblock; each superblock re-randomises rotation, direction, session order and block order
    (none of which changes any count)."""
    m = len(design)
    g = math.gcd(m, k)
    per_block = m // g
    order = _pole_friendly_cycle(design, k, rng)
    while True:
        start = rng.randrange(m)
        cycle = order[start:] + order[:start]
        if rng.random() < 0.5:
            cycle.reverse()
        columns = rng.sample(range(k), k)
        for offset in rng.sample(range(g), g):
            # Block `offset`: rows start at offset, offset+k, ... (mod m); together they are a
            # contiguous cyclic run, so any prefix of the block is balanced within ±1.
            first = rng.randrange(per_block)
            for r in range(per_block):
                begin = ((first + r) % per_block) * k + offset
                window = [cycle[(begin + j) % m] for j in range(k)]
                yield tuple(window[col] for col in columns)


def _pole_friendly_cycle(
    design: Sequence[SchedulePersonality], k: int, rng: random.Random
) -> list[SchedulePersonality]:
    """A cyclic order whose length-k windows repeat poles as little as a quick search finds."""
    order = list(design)
    rng.shuffle(order)
    m = len(order)
    if k == 1 or m == 1:
        return order
    pole_ids = {p: tuple(POLES.index(pole) for pole in p.poles) for p in order}

    def cost(start: int) -> int:
        seen = [0] * len(POLES)
        repeats = 0
        for j in range(k):
            for pole in pole_ids[order[(start + j) % m]]:
                repeats += seen[pole] > 0
                seen[pole] += 1
        return repeats

    total = sum(cost(s) for s in range(m))
    best_order, best = list(order), total
    # Each personality sits in k windows; a window holding more poles than the design has
    # distinct poles must repeat the excess, so this floor lets hopeless searches stop at once.
    distinct = len({pole for ids in pole_ids.values() for pole in ids})
    floor = max(0, k * sum(len(ids) for ids in pole_ids.values()) - m * distinct)
    since_best = 0
    for _ in range(min(POLE_SEARCH_STEPS, POLE_SEARCH_WORK // (k * k))):
        if best <= floor:
            break
        if since_best > POLE_SEARCH_PATIENCE:  # stuck: restart from a fresh shuffle
            rng.shuffle(order)
            total = sum(cost(s) for s in range(m))
            since_best = 0
        i, j = rng.sample(range(m), 2)
        affected = {(i - t) % m for t in range(k)} | {(j - t) % m for t in range(k)}
        before = sum(cost(s) for s in affected)
        order[i], order[j] = order[j], order[i]
        after = sum(cost(s) for s in affected)
        if after <= before:  # sideways moves too, to walk across plateaus
            total += after - before
        else:
            order[i], order[j] = order[j], order[i]
        if total < best:
            best_order, best, since_best = list(order), total, 0
        else:
            since_best += 1
    return best_order


def _with_paper_violations(
    report: BalanceReport, rows: Sequence[ScheduleRow], by_position: Sequence[Sequence[int]]
) -> BalanceReport:
    """Fill ``paper_violations``: each §4.3 constraint that does not hold exactly."""
    if not report.paper_design:
        return replace(report, paper_violations=(VIOLATION_NOT_PAPER,))
    violations: list[str] = []
    if not rows:
        violations.append(VIOLATION_NO_ROWS)
    incomplete = sum(len(r.personalities) != 3 for r in rows)
    if incomplete:
        violations.append(VIOLATION_INCOMPLETE.format(count=incomplete))
    uncovered = len(rows) - report.pole_complete_rows
    if uncovered:
        violations.append(VIOLATION_POLES.format(count=uncovered))
    counts = list(report.personality_counts.values())
    if report.personality_spread:
        violations.append(VIOLATION_PERSONALITY_COUNTS.format(low=min(counts), high=max(counts)))
    poles = list(report.pole_counts.values())
    if report.pole_spread:
        violations.append(VIOLATION_POLE_COUNTS.format(low=min(poles), high=max(poles)))
    cells = [n for col in by_position for n in col]
    if cells and max(cells) != min(cells):
        violations.append(VIOLATION_POSITION_COUNTS.format(low=min(cells), high=max(cells)))
    return replace(report, paper_violations=tuple(violations))
