"""Every task runs on a named queue; periodic messages expire; a mistyped queue is refused in words."""

from __future__ import annotations

import pytest

from studyapp.infra import routing


def test_every_registered_task_has_a_queue():
    from studyapp import tasks  # noqa: F401 - registers the tasks
    from studyapp.celery import app

    ours = {name for name in app.tasks if name.startswith("studyapp.")}
    assert ours == set(routing.TASK_QUEUES)
    assert app.conf.task_routes == routing.TASK_ROUTES
    assert set(routing.TASK_QUEUES.values()) == set(routing.QUEUES)


def test_games_jobs_and_checks_are_apart():
    q = routing.TASK_QUEUES
    assert q[routing.RUN_SESSION] == routing.LIVE
    assert {q[routing.BUILD_EXPORT], q[routing.BUILD_REPORT], q[routing.RUN_PILOT]} == {routing.JOBS}
    assert {q[routing.CHECK_INTERRUPTED], q[routing.PRUNE_JOBS]} == {routing.MAINTENANCE}


def test_periodic_messages_expire_before_the_next_is_due():
    from studyapp import tasks
    from studyapp.celery import app

    for entry in app.conf.beat_schedule.values():
        assert entry["options"]["queue"] == routing.MAINTENANCE
        assert 0 < entry["options"]["expires"] <= entry["schedule"]
    assert tasks.check_interrupted.expires and tasks.prune_jobs.expires


def test_queue_names_are_parsed_and_checked():
    assert routing.parse_queues("") == routing.QUEUES
    assert routing.parse_queues(" live, jobs,live ") == ("live", "jobs")
    with pytest.raises(ValueError) as err:
        routing.parse_queues("live,jbos")
    assert str(err.value) == routing.UNKNOWN_QUEUE.format(name="jbos", choices="live, jobs, maintenance")


def test_make_worker_refuses_an_unknown_queue_before_starting_anything():
    from django.core.management import CommandError, call_command

    with pytest.raises(CommandError) as err:
        call_command("run_workers", queues="live,maintenace")
    assert str(err.value) == routing.UNKNOWN_QUEUE.format(name="maintenace", choices="live, jobs, maintenance")
