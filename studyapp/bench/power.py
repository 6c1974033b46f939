"""Bench hook: seconds for the power analysis of the paper's design, 1,000 studies × 4 sizes.

The paper's effects (Table 2 cells) and schedule (seed_demo's rows), 24/36/48/72 participants per
condition, through ``studyapp.data.analysis.power`` as ``power_analysis`` runs it. Imports are
excluded; wall and CPU seconds of the best run are reported (the machine is shared).
"""

from __future__ import annotations

import time

from studyapp.data.analysis.power import paper_effects, power_analysis
from studyapp.data.power_input import paper_design

SIZES = (24, 36, 48, 72)
SIMULATIONS = 1000
BENCH_SEED = 2024


def run_bench(quick: bool = False) -> dict[str, float]:
    """{"power_1000x4_s": best wall seconds, "power_1000x4_cpu_s": its CPU seconds}."""
    design = paper_design(participants=max(SIZES), seed=BENCH_SEED)
    model = paper_effects()
    walls, cpus = [], []
    for _ in range(1 if quick else 3):
        wall, cpu = time.perf_counter(), time.process_time()
        power_analysis(model, design, participants=SIZES, simulations=SIMULATIONS, seed=BENCH_SEED)
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return {"power_1000x4_s": min(walls), "power_1000x4_cpu_s": min(cpus)}


if __name__ == "__main__":
    print(run_bench())
