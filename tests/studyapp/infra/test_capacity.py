"""Worker processes per queue from the cores and the measured capacity, overridable in words."""

from __future__ import annotations

import pytest

from studyapp.infra.capacity import BAD_NUMBER, LIVE_SLOTS_CAP, SESSIONS_PER_CORE, worker_plan


def test_plan_follows_the_cores():
    one = worker_plan({}, cores=1)
    assert one.live == min(SESSIONS_PER_CORE, LIVE_SLOTS_CAP) and one.jobs == 1 and one.maintenance == 1
    assert worker_plan({}, cores=8).jobs == 4
    assert worker_plan({"PERSONALAB_SESSIONS_PER_CORE": "1"}, cores=3).live == 3


def test_plan_overrides():
    plan = worker_plan({"PERSONALAB_LIVE_SLOTS": "2", "PERSONALAB_JOB_WORKERS": "3"}, cores=2)
    assert (plan.live, plan.jobs, plan.for_queue("maintenance")) == (2, 3, 1)


@pytest.mark.parametrize("raw", ["0", "two", "-1"])
def test_bad_sizes_are_refused_in_words(raw: str):
    with pytest.raises(ValueError) as err:
        worker_plan({"PERSONALAB_LIVE_SLOTS": raw}, cores=2)
    assert str(err.value) == BAD_NUMBER.format(name="PERSONALAB_LIVE_SLOTS", value=raw)


def test_web_processes_one_per_core_at_least_two_overridable_in_words():
    from studyapp.infra.capacity import WEB_PROCESSES_CAP, web_processes

    assert web_processes({}, cores=1) == 2 and web_processes({}, cores=4) == 4
    assert web_processes({}, cores=64) == WEB_PROCESSES_CAP
    assert web_processes({"WEB_CONCURRENCY": "3"}, cores=2) == 3
    with pytest.raises(ValueError, match="WEB_CONCURRENCY must be a whole number"):
        web_processes({"WEB_CONCURRENCY": "many"})
