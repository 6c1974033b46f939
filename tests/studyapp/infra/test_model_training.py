"""The first training's status file and lock: one training at a time, a dead one reads as failed,
the trainer's progress bar becomes a fraction and the time left. No Django, no torch (the training
itself runs in tests/studyapp/infra/test_first_start.py)."""

from __future__ import annotations

import io
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from studyapp.infra import model_training as mt


@contextmanager
def holding_lock(lock: Path) -> Iterator[None]:
    """Another process holds the training lock, as a running training does (released when it dies)."""
    lock.parent.mkdir(parents=True, exist_ok=True)
    holder = subprocess.Popen([sys.executable, "-c", (
        "import fcntl, sys, time; f = open(sys.argv[1], 'a'); fcntl.flock(f, fcntl.LOCK_EX); "
        "print('held', flush=True); time.sleep(60)"), str(lock)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "held"
        yield
    finally:
        holder.kill()
        holder.wait()


def _env(tmp_path) -> dict[str, str]:
    return {"PERSONALAB_VAR_DIR": str(tmp_path)}


def test_nothing_asked_for_reads_as_no_status(tmp_path):
    assert mt.training_status(_env(tmp_path)) is None


def test_queuing_twice_queues_once(tmp_path):
    env = _env(tmp_path)
    first, new = mt.training_queued(env)
    again, new_again = mt.training_queued(env)
    assert new and not new_again and first.state == again.state == "queued"


def test_a_training_whose_process_died_reads_as_failed_and_can_be_queued_again(tmp_path):
    env = _env(tmp_path)
    mt.write_status(mt.TrainingStatus(state="training", fraction=0.4), env)  # nobody holds the lock
    status = mt.training_status(env)
    assert status is not None and status.state == "failed" and status.error == mt.ERR_DIED
    _, new = mt.training_queued(env)
    assert new


def test_a_queued_training_goes_stale_only_after_the_long_bound(tmp_path):
    env = _env(tmp_path)
    mt.training_queued(env)
    now = time.time()
    assert mt.training_status(env, now=now + mt.STALE_S + 1).state == "queued"
    assert mt.training_status(env, now=now + mt.QUEUED_STALE_S + 1).state == "failed"


def test_a_training_held_by_another_process_is_not_started_twice(tmp_path):
    """Another process holds the lock (as a running training does): train_once returns at once."""
    env = _env(tmp_path)
    with holding_lock(mt.status_path(env).with_name(mt.LOCK_FILE)):
        mt.write_status(mt.TrainingStatus(state="training", fraction=0.3), env)
        started = time.monotonic()
        status = mt.train_once(env)
        assert time.monotonic() - started < 5  # it did not train
        assert status.state == "training" and status.fraction == 0.3  # the other one's status, still alive
    assert mt.training_status(env).state == "failed"  # its holder is gone


def test_the_progress_bar_becomes_a_fraction_and_the_time_left(tmp_path):
    env = _env(tmp_path)
    status, out = mt.TrainingStatus(state="training"), io.StringIO()
    tee = mt._ProgressTee(status, out, env)
    tee.write("\rtrain_generator:  40%|####      | 12/30 [00:03<01:04,  3.01step/s, loss=0.123]")
    assert out.getvalue().startswith("\rtrain_generator")  # the log still gets the bar
    recorded = mt.training_status(env)
    assert recorded.fraction == round(mt.SETUP_SHARE + mt.FIT_SHARE * 12 / 30, 4)
    assert recorded.eta_s == 64.0


def test_quick_training_is_asked_for_by_the_environment():
    assert mt.quick_training({"PERSONALAB_TRAIN_QUICK": "1"})
    assert not mt.quick_training({})
