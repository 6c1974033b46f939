"""Bench hook: seconds to generate the whole report for the paper's design (144 sessions).

The sessions carry behaviour measures and recorded paths (``synthetic_behaviour``), so the time
includes the manipulation check and its path figure, as a real study's report does.

Imports and one warm-up run are excluded (a Celery worker has them loaded already).
The best of the timed runs is reported (as ``timeit`` does: slower runs measure the
neighbours, not the code), and CPU time beside it because the bench machine is shared.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import replace
from pathlib import Path

from studyapp.data.analysis.report import generate_report
from studyapp.data.analysis.synthetic import make_synthetic_study
from studyapp.data.analysis.synthetic_behaviour import synthetic_behaviour, synthetic_paths

BENCH_SEED = 2024


def run_bench(quick: bool = False) -> dict[str, float]:
    """{"report_144_sessions_s": best wall seconds, "report_144_sessions_cpu_s": its CPU s}."""
    data = make_synthetic_study(seed=BENCH_SEED)
    behaviour = synthetic_behaviour(data.scores_wide, seed=BENCH_SEED)
    data = replace(data, behaviour=behaviour, paths=synthetic_paths(behaviour, seed=BENCH_SEED))
    runs = 1 if quick else 3
    walls: list[float] = []
    cpus: list[float] = []
    with tempfile.TemporaryDirectory(prefix="personalab-report-bench-") as tmp:
        generate_report(data, Path(tmp) / "warmup")
        for i in range(runs):
            wall, cpu = time.perf_counter(), time.process_time()
            generate_report(data, Path(tmp) / f"run{i}")
            walls.append(time.perf_counter() - wall)
            cpus.append(time.process_time() - cpu)
    return {
        "report_144_sessions_s": min(walls),
        "report_144_sessions_cpu_s": min(cpus),
    }


if __name__ == "__main__":
    print(run_bench())
