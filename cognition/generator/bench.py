"""Bench hook: generator latency (uncached batch 1, cached) and training time.

Uses the trained model in var/models/generator/ when there is one (its recorded training
time); otherwise trains a quick model into a temporary directory and times that.
"""

from __future__ import annotations

import random
import statistics
import tempfile
import time
from pathlib import Path

from cognition.actions import CATALOGUE
from cognition.generator.store import DEFAULT_MODEL_DIR, MANIFEST_FILE, model_available
from cognition.percentile import percentile
from cognition.personality import Personality


def measure_latency(model_dir: Path, *, samples: int, seed: int = 0) -> dict[str, float]:
    """p50/p95 of uncached batch-1 calls over varied requests, and p95 of cached calls.

    Wall-clock figures include time spent waiting for a core on a shared machine; the `_cpu`
    figure is the calling thread's CPU time (the model runs on one thread), i.e. the latency
    on an idle core.
    """
    from cognition.generator.inference import PersonalityGenerator

    rng = random.Random(seed)
    generator = PersonalityGenerator(model_dir)
    generator.setup()
    texts = [a.description for a in CATALOGUE.values()]
    requests = [
        (Personality(*(round(rng.uniform(-1, 1), 2) for _ in range(3))), rng.choice(texts))
        for _ in range(samples)
    ]
    for personality, text in requests[:10]:  # warm-up: allocator, kernels, tokenizer
        generator.predict_uncached(personality, text)
    uncached: list[float] = []
    uncached_cpu: list[float] = []  # this thread's CPU time: what the call costs without waiting
    for personality, text in requests:
        started, cpu_started = time.perf_counter(), time.thread_time()
        generator.predict_uncached(personality, text)
        uncached.append((time.perf_counter() - started) * 1000)
        uncached_cpu.append((time.thread_time() - cpu_started) * 1000)
    generator.parameters(*requests[0])
    cached = []
    for _ in range(samples):
        started = time.perf_counter()
        generator.parameters(*requests[0])
        cached.append((time.perf_counter() - started) * 1000)
    return {
        "generator_p50_ms_uncached": round(statistics.median(uncached), 3),
        "generator_p95_ms_uncached": round(percentile(uncached, 0.95), 3),
        "generator_p95_ms_uncached_cpu": round(percentile(uncached_cpu, 0.95), 3),
        "generator_p95_ms_cached": round(percentile(cached, 0.95), 4),
    }


def run_bench(quick: bool = False) -> dict[str, float]:
    """DESIGN.md keys: generator_p95_ms_uncached, generator_p95_ms_cached, generator_train_s."""
    import json

    samples = 60 if quick else 300
    if model_available(DEFAULT_MODEL_DIR) and not quick:
        manifest = json.loads((DEFAULT_MODEL_DIR / MANIFEST_FILE).read_text())
        figures = measure_latency(DEFAULT_MODEL_DIR, samples=samples)
        figures["generator_train_s"] = float(manifest["train_s"])
        return figures
    from cognition.generator.train import train

    with tempfile.TemporaryDirectory(prefix="generator-bench-") as tmp:
        directory = Path(tmp) / "model"
        train_s = float(train(directory, quick=True, progress=False)["train_s"])  # type: ignore[arg-type]
        figures = measure_latency(directory, samples=samples)
    figures["generator_train_s"] = round(train_s, 2)
    return figures
