"""The power bench hook returns the DESIGN.md key as seconds."""

from __future__ import annotations

from studyapp.bench.power import run_bench


def test_run_bench_quick_reports_seconds():
    result = run_bench(quick=True)
    assert set(result) == {"power_1000x4_s", "power_1000x4_cpu_s"}
    assert all(isinstance(v, float) and v > 0 for v in result.values())
