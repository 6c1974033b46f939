"""The join bench part, at a small size: real daphne, real arrivals through consent."""

from __future__ import annotations

from studyapp.bench.join import run_bench
from studyapp.management.commands.bench import PARTS


def test_join_part_is_registered():
    assert PARTS["join"] == "studyapp.bench.join"


def test_quick_run_takes_every_arrival_through_consent():
    result = run_bench(quick=True)
    assert result["join_errors"] == 0 and result["join_arrivals"] == 10
    assert result["join_p95_ms_50_arrivals"] > 0 and result["join_trivial_p95_ms"] > 0
