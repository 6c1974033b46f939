"""Old finished jobs' files are pruned; running jobs and recent ones are never touched."""

from __future__ import annotations

import json
import os
import time
import uuid
from pathlib import Path

import pytest

from studyapp import tasks
from studyapp.data import jobs

DAY = 86400.0


def _job(root: Path, state: str, age_days: float, now: float) -> str:
    status = jobs.JobStatus(id=str(uuid.uuid4()), kind="report", study="s", user_id=None, state=state)
    directory = root / status.id
    directory.mkdir(parents=True)
    (directory / "report.html").write_text("<html></html>")
    (directory / jobs.STATUS_FILE).write_text(json.dumps({**status.to_dict(), "updated_at": now - age_days * DAY}))
    return status.id


def test_only_old_jobs_go_and_nothing_else_in_the_folder(settings, tmp_path: Path):
    settings.PERSONALAB_JOBS_DIR = str(tmp_path)
    now = time.time()
    old_done = _job(tmp_path, "SUCCESS", 40, now)
    old_failed = _job(tmp_path, "FAILURE", 31, now)
    dead = _job(tmp_path, "PROGRESS", 90, now)  # its worker died 90 days ago: a live job writes as it goes
    recent = _job(tmp_path, "SUCCESS", 2, now)
    running = _job(tmp_path, "PROGRESS", 0.01, now)
    corrupt = _job(tmp_path, "SUCCESS", 40, now)
    (tmp_path / corrupt / jobs.STATUS_FILE).write_text("{half-writ")
    os.utime(tmp_path / corrupt, (now - 40 * DAY, now - 40 * DAY))
    foreign = tmp_path / "models"  # not a job: never touched, however old
    foreign.mkdir()
    os.utime(foreign, (now - 400 * DAY, now - 400 * DAY))
    assert sorted(jobs.jobs_prune(older_than_s=30 * DAY, now=now)) == sorted([old_done, old_failed, dead, corrupt])
    assert {p.name for p in tmp_path.iterdir()} == {recent, running, "models"}
    assert jobs.jobs_prune(older_than_s=30 * DAY, now=now) == []


def test_no_jobs_dir_is_nothing_to_do(settings, tmp_path: Path):
    settings.PERSONALAB_JOBS_DIR = str(tmp_path / "never-created")
    assert jobs.jobs_prune(older_than_s=DAY) == []


@pytest.mark.parametrize(("raw", "days"), [("30", 30.0), ("7", 7.0), ("0", 1.0), ("soon", 30.0)])
def test_keep_days_from_the_environment(monkeypatch, raw: str, days: float):
    monkeypatch.setenv("PERSONALAB_JOBS_KEEP_DAYS", raw)
    assert jobs.jobs_keep_days() == days


def test_pruning_is_on_the_beat_schedule():
    from studyapp.celery import app

    entry = app.conf.beat_schedule["prune-old-jobs"]
    assert entry["task"] == "studyapp.prune_jobs" == tasks.prune_jobs.name
    assert app.conf.beat_schedule["check-interrupted-sessions"]["task"] == tasks.check_interrupted.name
