"""How many worker processes each queue gets on this machine (``make run`` and ``make worker``).

A running game holds one ``live`` process for its whole duration, but it is wall-paced: it needs
only a fraction of a core (``bench --only live`` measures ``sessions_per_worker``, simulated
seconds per CPU second, i.e. games one core carries). So the live slots are cores × that figure,
capped because each slot is a whole process (PyBullet, the generator, the planner in memory).
Jobs are CPU-bound: about half the cores, so games keep theirs. Maintenance is one process.
Pure: the environment and the core count come in as arguments.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass

from studyapp.infra.routing import JOBS, LIVE, MAINTENANCE

#: ``sessions_per_worker`` as measured by ``bench --only live`` (17.93 on the 2-core development
#: machine shared with other test runs, 2026-12-18), rounded down.
SESSIONS_PER_CORE = 17
#: The 50-session live load (README, Tests) was measured with 8 live processes.
LIVE_SLOTS_CAP = 8

BAD_NUMBER = "{name} must be a whole number of at least 1, not {value!r}."


@dataclass(frozen=True)
class WorkerPlan:
    """Processes per queue."""

    live: int
    jobs: int
    maintenance: int

    def for_queue(self, name: str) -> int:
        """The concurrency of the worker serving ``name``."""
        return {LIVE: self.live, JOBS: self.jobs, MAINTENANCE: self.maintenance}[name]


def _positive(env: Mapping[str, str], name: str, default: int) -> int:
    raw = env.get(name)
    if raw is None or raw == "":
        return default
    try:
        value = int(raw)
    except ValueError:
        raise ValueError(BAD_NUMBER.format(name=name, value=raw)) from None
    if value < 1:
        raise ValueError(BAD_NUMBER.format(name=name, value=raw))
    return value


def worker_plan(env: Mapping[str, str] | None = None, cores: int | None = None) -> WorkerPlan:
    """The plan for this machine; ``PERSONALAB_LIVE_SLOTS`` / ``_JOB_WORKERS`` override each part."""
    env = os.environ if env is None else env
    cores = max(1, cores if cores is not None else (os.cpu_count() or 1))
    per_core = _positive(env, "PERSONALAB_SESSIONS_PER_CORE", SESSIONS_PER_CORE)
    live = _positive(env, "PERSONALAB_LIVE_SLOTS", min(cores * per_core, LIVE_SLOTS_CAP))
    jobs = _positive(env, "PERSONALAB_JOB_WORKERS", max(1, cores // 2))
    return WorkerPlan(live=live, jobs=jobs, maintenance=1)


#: daphne processes at most: past the cores they only add memory and contention for the write lock
WEB_PROCESSES_CAP = 8


def web_processes(env: Mapping[str, str] | None = None, cores: int | None = None) -> int:
    """How many daphne processes ``make run`` starts (``WEB_CONCURRENCY`` overrides): one per core,
    because a process runs Python on one core at a time (its requests do run side by side, each in
    its own thread, but share that core); at least two, so one slow process never holds every page."""
    env = os.environ if env is None else env
    cores = max(1, cores if cores is not None else (os.cpu_count() or 1))
    return _positive(env, "WEB_CONCURRENCY", max(2, min(cores, WEB_PROCESSES_CAP)))
