"""The Personality Generator's first training, in the background: one at a time, with its progress.

``make run`` serves the dashboard at once and queues this training as a job (``jobs`` queue); the
dashboard banner and the waiting sessions read its status file ``var/models/generator-training.json``.
An exclusive ``flock`` on ``generator-training.lock`` (released by the kernel even on ``kill -9``)
means two trainings never run at once, whichever processes ask; a status left ``training`` by a
process that died stops being refreshed and reads as failed, so a restart or the dashboard's retry
trains again. Progress comes from the trainer's own progress bar on stderr: the generator is only
called through its public ``train_generator``. No Django import.
"""

from __future__ import annotations

import fcntl
import json
import logging
import os
import re
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TextIO

from studyapp.infra.config import var_dir

STATUS_FILE = "generator-training.json"
LOCK_FILE = "generator-training.lock"
#: A running training rewrites its status at least this often; older means its process died.
BEAT_S = 5.0
STALE_S = 60.0
#: A queued training nobody refreshes: the jobs worker may be busy with an export for a while.
QUEUED_STALE_S = 900.0
#: Share of the bar for the steps before (data, base model) and after (evaluation, saving) the loop.
SETUP_SHARE, FIT_SHARE = 0.05, 0.85

ERR_DIED = "the training stopped before it finished (the stack was stopped or its worker died)"
#: tqdm's line: "train_generator:  40%|####  | 12/30 [00:03<00:04, 3.01step/s]".
BAR = re.compile(r"(\d+)/(\d+) \[(?:[\d:]+)<([\d:]+|\?)")

log = logging.getLogger(__name__)


@dataclass
class TrainingStatus:
    """What the dashboard banner and a waiting session read."""

    state: str = "queued"          # queued | training | done | failed
    fraction: float = 0.0
    eta_s: float | None = None
    message: str = "waiting for a worker"
    error: str = ""
    started_at: float = 0.0
    updated_at: float = 0.0

    @property
    def active(self) -> bool:
        """Queued or training, and still refreshed by whoever holds it."""
        return self.state in ("queued", "training")


def status_path(env: Mapping[str, str] | None = None) -> Path:
    """Beside the model it announces (var/models/)."""
    return var_dir(env) / "models" / STATUS_FILE


def quick_training(env: Mapping[str, str] | None = None) -> bool:
    """``PERSONALAB_TRAIN_QUICK=1``: the seconds-long smoke training (tests, benches), not the real one."""
    return (os.environ if env is None else env).get("PERSONALAB_TRAIN_QUICK", "") == "1"


def write_status(status: TrainingStatus, env: Mapping[str, str] | None = None) -> None:
    """Atomic replace, so a poll never reads half a file."""
    path = status_path(env)
    path.parent.mkdir(parents=True, exist_ok=True)
    status.updated_at = time.time()
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".training-")
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        json.dump(asdict(status), fh)
    os.replace(tmp, path)


def training_status(env: Mapping[str, str] | None = None, now: float | None = None) -> TrainingStatus | None:
    """The last recorded training, None if none was ever asked for; a dead one reads as failed."""
    try:
        status = TrainingStatus(**json.loads(status_path(env).read_text(encoding="utf-8")))
    except (OSError, ValueError, TypeError):
        return None
    now = time.time() if now is None else now
    limit = QUEUED_STALE_S if status.state == "queued" else STALE_S
    dead = status.state == "training" and not _lock_held(env)  # its process is gone (kill -9, restart)
    if status.active and (dead or now - status.updated_at > limit):
        status.state, status.error, status.message = "failed", ERR_DIED, "stopped"
    return status


def training_queued(env: Mapping[str, str] | None = None) -> tuple[TrainingStatus, bool]:
    """Record that a training was asked for (before the job is published), unless one is already
    queued or running; the flag says whether this call queued it."""
    current = training_status(env)
    if current is not None and current.active:
        return current, False
    status = TrainingStatus(started_at=time.time())
    write_status(status, env)
    return status, True


@contextmanager
def _exclusive(env: Mapping[str, str] | None) -> Iterator[bool]:
    """Hold the training lock if nobody else does (yields False when another training holds it)."""
    path = status_path(env).with_name(LOCK_FILE)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            yield False
            return
        try:
            yield True
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _lock_held(env: Mapping[str, str] | None) -> bool:
    """Whether a training process holds the lock right now (the kernel drops it when one dies)."""
    with _exclusive(env) as free:
        return not free


def _seconds(text: str) -> float | None:
    if text == "?":
        return None
    total = 0.0
    for part in text.split(":"):
        total = total * 60 + float(part)
    return total


class _ProgressTee:
    """Stands in for stderr while training: passes everything on and turns the bar into status."""

    def __init__(self, status: TrainingStatus, out: TextIO, env: Mapping[str, str] | None) -> None:
        self.status, self.out, self.env, self.last = status, out, env, 0.0

    def write(self, text: str) -> int:
        self.out.write(text)
        found = BAR.findall(text)
        if found and time.monotonic() - self.last > 0.5:
            done, total, left = found[-1]
            self.status.fraction = round(SETUP_SHARE + FIT_SHARE * int(done) / max(1, int(total)), 4)
            self.status.eta_s = _seconds(left)
            self.status.message = "training"
            write_status(self.status, self.env)
            self.last = time.monotonic()
        return len(text)

    def flush(self) -> None:
        self.out.flush()

    def isatty(self) -> bool:
        return False


def _beat(status: TrainingStatus, env: Mapping[str, str] | None, stop: threading.Event) -> None:
    """Keep the status fresh through the steps that print no bar (data, base model, evaluation)."""
    while not stop.wait(BEAT_S):
        write_status(status, env)


def train_once(env: Mapping[str, str] | None = None) -> TrainingStatus:
    """Train the generator unless it exists or another training holds the lock; record how it went."""
    from cognition.generator.cli import train_generator
    from cognition.generator.store import model_available

    with _exclusive(env) as mine:
        if not mine:
            return training_status(env) or TrainingStatus()
        if model_available():
            status = TrainingStatus(state="done", fraction=1.0, message="ready", started_at=time.time())
            write_status(status, env)
            return status
        status = TrainingStatus(state="training", message="preparing the data and the base model",
                                started_at=time.time())
        write_status(status, env)
        stop, real = threading.Event(), sys.stderr
        beat = threading.Thread(target=_beat, args=(status, env, stop), daemon=True)
        beat.start()
        sys.stderr = _ProgressTee(status, real, env)  # type: ignore[assignment]
        try:
            result = train_generator(quick=quick_training(env), progress=True)
        except Exception as exc:
            status.state, status.error, status.message = "failed", f"{type(exc).__name__}: {exc}", "failed"
            log.exception("training the Personality Generator failed")
        else:
            status.state, status.fraction, status.eta_s, status.message = "done", 1.0, 0.0, "ready"
            log.info("Personality Generator trained in %s s", result.get("train_s"))
        finally:
            sys.stderr = real
            stop.set()
            beat.join()
        write_status(status, env)
        return status


def model_readiness(env: Mapping[str, str] | None = None) -> tuple[str, TrainingStatus | None]:
    """``ready`` (a trained model), ``training`` (queued or running), ``failed`` or ``absent``."""
    from cognition.generator.store import model_available

    if model_available():
        return "ready", training_status(env)
    status = training_status(env)
    if status is None:
        return "absent", None
    if status.active:
        return "training", status
    return ("failed" if status.state == "failed" else "absent"), status
