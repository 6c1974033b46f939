"""The bench hook returns the DESIGN.md key as a number of seconds."""

from __future__ import annotations

import pytest

from studyapp.bench.report import run_bench


@pytest.mark.slow
def test_run_bench_quick_reports_seconds():
    result = run_bench(quick=True)
    assert set(result) == {"report_144_sessions_s", "report_144_sessions_cpu_s"}
    assert all(isinstance(v, float) and v > 0 for v in result.values())
