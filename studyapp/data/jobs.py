"""Report and export jobs: the work behind the Celery tasks, the command and the dashboard.

A job is a directory ``var/jobs/<task id>/`` holding its output and a ``status.json`` the
dashboard polls. The file, not the Celery result backend, is the job's record: it is written
by whichever process runs the job (worker, eager test, command), survives restarts, and lets
the status view check the job belongs to the study before showing anything.
"""

from __future__ import annotations

import json
import logging
import os
import re
import shutil
import tempfile
import time
import uuid
import zipfile
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from django.conf import settings
from django.contrib.auth import get_user_model
from kombu import exceptions as kombu_exceptions

from studyapp.audit.services import audit_record
from studyapp.data.export.rows import ExportOptions
from studyapp.infra import queue
from studyapp.models import Study

if TYPE_CHECKING:  # the analysis stack (pandas, scipy, matplotlib) loads only when a job runs
    from studyapp.data.analysis import ReportResult

Kind = Literal["export", "report", "pilot", "power"]
Progress = Callable[[float, str], None]
State = Literal["PENDING", "PROGRESS", "SUCCESS", "FAILURE"]
STATUS_FILE = "status.json"
REPORT_DIR = "report"
EXPORT_DIR = "export"
EXPORT_ZIP = "export.zip"
REPORT_ZIP = "report.zip"
HTML_NAME = "report.html"
POWER_DIR = "power"
CURVE_NAME = "power_curve.png"
SAFE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,120}")

BAD_JOB_ID = "Not a job id: {job_id!r}."
QUEUE_UNREACHABLE = "The task queue is not reachable (is the worker stack running?): {error}"


def jobs_root() -> Path:
    """Where job directories live (``PERSONALAB_JOBS_DIR`` overrides ``var/jobs``, e.g. in tests)."""
    return Path(getattr(settings, "PERSONALAB_JOBS_DIR", None) or Path(settings.VAR_DIR) / "jobs")


def job_dir(job_id: str) -> Path:
    """The directory of a job; only UUIDs are accepted, so an id from a URL cannot leave the root."""
    try:
        canonical = str(uuid.UUID(str(job_id)))
    except ValueError as exc:
        raise ValueError(BAD_JOB_ID.format(job_id=job_id)) from exc
    return jobs_root() / canonical


@dataclass
class JobStatus:
    """What the dashboard polls: state, progress and, once done, what can be downloaded."""

    id: str
    kind: str
    study: str
    user_id: int | None
    params: dict[str, Any] = field(default_factory=dict)
    state: str = "PENDING"
    fraction: float = 0.0
    message: str = "queued"
    files: list[str] = field(default_factory=list)
    result: dict[str, Any] = field(default_factory=dict)
    error: str = ""
    updated_at: float = field(default_factory=time.time)

    @property
    def done(self) -> bool:
        """Finished either way: the page stops polling."""
        return self.state in ("SUCCESS", "FAILURE")

    def to_dict(self) -> dict[str, Any]:
        """JSON-safe, as stored in status.json and returned by the task."""
        return asdict(self)


def _write_status(status: JobStatus) -> None:
    """Atomic replace, so a poll never reads a half-written file."""
    directory = job_dir(status.id)
    directory.mkdir(parents=True, exist_ok=True)
    status.updated_at = time.time()
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".status-")
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        json.dump(status.to_dict(), fh)
    os.replace(tmp, directory / STATUS_FILE)


def job_status(*, job_id: str) -> JobStatus | None:
    """The job's status, or None for an unknown (or malformed) id."""
    try:
        path = job_dir(job_id) / STATUS_FILE
    except ValueError:
        return None
    if not path.exists():
        return None
    return JobStatus(**json.loads(path.read_text(encoding="utf-8")))


def jobs_prune(*, older_than_s: float, now: float | None = None) -> list[str]:
    """Delete jobs not touched for `older_than_s` (their files are copies: the database keeps the
    data and any report or export can be made again). A running job rewrites its status as it
    goes, so one silent that long died with its worker. Only job directories (UUID names) are
    considered, whatever else the folder holds; an unreadable status counts by the directory's
    modification time."""
    now = time.time() if now is None else now
    root, removed = jobs_root(), []
    if not root.is_dir():
        return removed
    for directory in root.iterdir():
        if not directory.is_dir() or not _is_job_id(directory.name):
            continue
        try:
            status = job_status(job_id=directory.name)
        except (OSError, ValueError, TypeError):  # half-written or foreign status.json
            status = None
        touched = status.updated_at if status is not None else directory.stat().st_mtime
        if now - touched > older_than_s:
            shutil.rmtree(directory, ignore_errors=True)
            removed.append(directory.name)
    return removed


def jobs_keep_days() -> float:
    """How long jobs' files are kept (PERSONALAB_JOBS_KEEP_DAYS, default 30; the data stay in the database)."""
    raw = os.environ.get("PERSONALAB_JOBS_KEEP_DAYS", "30")
    try:
        return max(1.0, float(raw))
    except ValueError:
        logging.getLogger(__name__).warning(
            "PERSONALAB_JOBS_KEEP_DAYS=%r is not a number of days; keeping jobs 30 days", raw)
        return 30.0


def _is_job_id(name: str) -> bool:
    try:
        return str(uuid.UUID(name)) == name
    except ValueError:
        return False


def job_create(*, kind: Kind, study: Study, user: Any, params: dict[str, Any]) -> JobStatus:
    """A new job directory with a PENDING status; its id is also the Celery task id."""
    status = JobStatus(id=str(uuid.uuid4()), kind=kind, study=study.slug,
                       user_id=getattr(user, "pk", None), params=params)
    _write_status(status)
    return status


def job_file(*, status: JobStatus, name: str) -> Path | None:
    """A finished job's output file by name (only names the job listed; never a path)."""
    if status.state != "SUCCESS" or name not in status.files or not SAFE_NAME.fullmatch(name):
        return None
    base = job_dir(status.id)
    for candidate in (base / name, base / REPORT_DIR / name, base / POWER_DIR / name):
        if candidate.is_file():
            return candidate
    return None


def _actor(user_id: int | None, fallback: str) -> Any:
    if user_id is None:
        return fallback
    return get_user_model().objects.filter(pk=user_id).first() or fallback


def report_build(*, study: Study, out_dir: Path, include_pilot: bool, actor: Any,
                 progress: Progress | None = None, include_dropouts: bool = False) -> ReportResult:
    """The study report from stored rows, written into ``out_dir``, and the audit line that says so."""
    from studyapp.data.analysis import generate_report
    from studyapp.data.report_input import report_input

    say = progress or (lambda fraction, message: None)
    say(0.0, "reading stored data")
    start = time.perf_counter()
    data = report_input(study=study, include_pilot=include_pilot, include_dropouts=include_dropouts)
    read_s = time.perf_counter() - start
    say(0.1, "computing the report")
    result = generate_report(data, out_dir, progress=lambda f, m: say(0.1 + 0.85 * f, m))
    result.timings["read_stored_data"] = read_s
    result.timings["wall"] = time.perf_counter() - start
    audit_record(actor=actor, action="report", study=study, target=str(out_dir),
                 details={"include_pilot": include_pilot, "include_dropouts": include_dropouts,
                          "data_sha256": result.data_hash,
                          "sessions": len(data.scores_wide), "files": [p.name for p in result.files],
                          "seconds": round(result.timings["wall"], 3)},
                 data=result.data_hash)
    say(1.0, "done")
    return result


def export_build(*, study: Study, out_dir: Path, options: ExportOptions, actor: Any,
                 progress: Progress | None = None) -> tuple[dict[str, int], str]:
    """Every export file into ``out_dir`` and the audit line; returns rows per file and the data hash."""
    from studyapp.data.export.writers import directory_hash, export_study

    counts = export_study(study=study, out_dir=out_dir, options=options, progress=progress)
    digest = directory_hash(out_dir)
    audit_record(actor=actor, action="export", study=study, target=str(out_dir),
                 details={"include_pilot": options.include_pilot, "include_excluded": options.include_excluded,
                          "rows": counts, "data_sha256": digest}, data=digest)
    return counts, digest


def _tracked(status: JobStatus, forward: Progress | None) -> Progress:
    def report(fraction: float, message: str) -> None:
        status.state, status.fraction, status.message = "PROGRESS", round(float(fraction), 4), message
        _write_status(status)
        if forward is not None:
            forward(status.fraction, message)

    return report


Work = Callable[[JobStatus, Progress, Study, Path], None]


def _run(job_id: str, study_id: int, output: str, work: Work, forward: Progress | None) -> dict[str, Any]:
    """Run ``work`` once per job (a redelivered task returns the recorded status) into a fresh
    ``<job>/<output>/``, recording progress, success or the failure in the job's status file."""
    status = job_status(job_id=job_id)
    if status is None:
        raise ValueError(BAD_JOB_ID.format(job_id=job_id))
    if status.done:  # a redelivered task: the job already ran
        return status.to_dict()
    try:
        out = job_dir(job_id) / output
        if out.exists():  # a retried attempt's leftovers
            shutil.rmtree(out)
        work(status, _tracked(status, forward), Study.objects.get(pk=study_id), out)
    except Exception as exc:
        status.state, status.error, status.message = "FAILURE", f"{type(exc).__name__}: {exc}", "failed"
        _write_status(status)
        raise
    status.state, status.fraction, status.message = "SUCCESS", 1.0, "done"
    _write_status(status)
    return status.to_dict()


def report_job_run(*, job_id: str, study_id: int, include_pilot: bool, user_id: int | None,
                   progress: Progress | None = None, include_dropouts: bool = False) -> dict[str, Any]:
    """Run a report job: report files in ``<job>/report/``, zipped too; idempotent per job."""

    from studyapp.data.export.writers import zip_directory

    def work(status: JobStatus, say: Progress, study: Study, out: Path) -> None:
        result = report_build(study=study, out_dir=out, include_pilot=include_pilot,
                              include_dropouts=include_dropouts,
                              actor=_actor(user_id, "task:build_report"), progress=say)
        zip_directory(out, job_dir(job_id) / REPORT_ZIP)
        status.files = [p.name for p in result.files] + [REPORT_ZIP]
        status.result = {"data_sha256": result.data_hash, "seconds": round(result.timings["wall"], 3)}

    return _run(job_id, study_id, REPORT_DIR, work, progress)


def export_job_run(*, job_id: str, study_id: int, include_pilot: bool, include_excluded: bool,
                   user_id: int | None, progress: Progress | None = None) -> dict[str, Any]:
    """Run an export job: the files in ``<job>/export/`` and ``export.zip`` to download."""

    from studyapp.data.export.writers import zip_directory

    def work(status: JobStatus, say: Progress, study: Study, out: Path) -> None:
        options = ExportOptions(include_pilot=include_pilot, include_excluded=include_excluded)
        counts, digest = export_build(study=study, out_dir=out, options=options,
                                      actor=_actor(user_id, "task:build_export"),
                                      progress=lambda f, m: say(0.9 * f, m))
        say(0.95, "zipping")
        zip_sha = zip_directory(out, job_dir(job_id) / EXPORT_ZIP)
        status.files = [EXPORT_ZIP]
        status.result = {"rows": counts, "data_sha256": digest, "zip_sha256": zip_sha}

    return _run(job_id, study_id, EXPORT_DIR, work, progress)


def pilot_job_run(*, job_id: str, study_id: int, participants: int, seed: int, user_id: int | None,
                  progress: Progress | None = None) -> dict[str, Any]:
    """Run a pilot job: simulated participants through the real pipeline, then the report (pilot included)."""

    from studyapp.data.export.writers import zip_directory
    from studyapp.pilot.simulate import simulate_study

    def work(status: JobStatus, say: Progress, study: Study, out: Path) -> None:
        result = simulate_study(study=study, participants=participants, seed=seed, report_dir=out, progress=say)
        zip_directory(out, job_dir(job_id) / REPORT_ZIP)
        status.files = sorted(p.name for p in out.iterdir() if p.is_file()) + [REPORT_ZIP]
        status.result = result.summary()
        audit_record(actor=_actor(user_id, "task:run_pilot"), action="pilot", study=study,
                     target=study.slug, details=result.summary())

    return _run(job_id, study_id, REPORT_DIR, work, progress)


def power_job_run(*, job_id: str, study_id: int, effects: str, participants: list[int], simulations: int,
                  alpha: float, target: float, seed: int, user_id: int | None,
                  progress: Progress | None = None) -> dict[str, Any]:
    """Run a power analysis job: power.csv, power.json and the curve in ``<job>/power/``."""
    from studyapp.data.analysis.power_output import write_power
    from studyapp.data.power_input import power_run

    def work(status: JobStatus, say: Progress, study: Study, out: Path) -> None:
        say(0.0, "simulating studies")
        result = power_run(study=study, effects=effects, participants=participants, simulations=simulations,
                           alpha=alpha, target=target, within_r=None, seed=seed,
                           progress=lambda f, m: say(0.98 * f, m))
        files = write_power(result, out)
        status.files = [p.name for p in files]
        status.result = {"source": result.model.source, "target": target,
                         "smallest_n_table2": result.smallest_n}
        audit_record(actor=_actor(user_id, "task:run_power"), action="power", study=study, target=study.slug,
                     details={"effects": effects, "participants": participants, "simulations": simulations,
                              "alpha": alpha, "target": target, "seed": seed})

    return _run(job_id, study_id, POWER_DIR, work, progress)


def _send(status: JobStatus, send: Callable[[], object]) -> JobStatus:
    """Publish the task; a broker that is down becomes a failed job the page can show, not a 500."""
    try:
        send()
    except (OSError, ConnectionError, kombu_exceptions.OperationalError) as exc:
        current = job_status(job_id=status.id) or status
        if not current.done:
            current.state, current.message = "FAILURE", "not queued"
            current.error = QUEUE_UNREACHABLE.format(error=exc)
            _write_status(current)
        return current
    return job_status(job_id=status.id) or status


def report_enqueue(*, study: Study, include_pilot: bool, user: Any, include_dropouts: bool = False) -> JobStatus:
    """Queue a report job for the worker; the job directory exists before the task runs."""
    status = job_create(kind="report", study=study, user=user,
                        params={"include_pilot": include_pilot, "include_dropouts": include_dropouts})
    return _send(status, lambda: queue.task(queue.BUILD_REPORT).apply_async(
        args=(study.pk, include_pilot, status.user_id, include_dropouts), task_id=status.id))


def export_enqueue(*, study: Study, include_pilot: bool, include_excluded: bool, user: Any) -> JobStatus:
    """Queue an export job for the worker."""
    status = job_create(kind="export", study=study, user=user,
                        params={"include_pilot": include_pilot, "include_excluded": include_excluded})
    return _send(status, lambda: queue.task(queue.BUILD_EXPORT).apply_async(
        args=(study.pk, include_pilot, include_excluded, status.user_id), task_id=status.id))


def pilot_enqueue(*, study: Study, participants: int, seed: int, user: Any) -> JobStatus:
    """Queue a pilot for the worker (progress per simulated participant)."""
    status = job_create(kind="pilot", study=study, user=user, params={"participants": participants, "seed": seed})
    return _send(status, lambda: queue.task(queue.RUN_PILOT).apply_async(
        args=(study.pk, participants, seed, status.user_id), task_id=status.id))


def power_enqueue(*, study: Study, effects: str, participants: list[int], simulations: int, alpha: float,
                  target: float, seed: int, user: Any) -> JobStatus:
    """Queue a power analysis for the worker (progress per simulated batch)."""
    params = {"effects": effects, "participants": participants, "simulations": simulations, "alpha": alpha,
              "target": target, "seed": seed}
    status = job_create(kind="power", study=study, user=user, params=params)
    return _send(status, lambda: queue.task(queue.RUN_POWER).apply_async(
        args=(study.pk, effects, participants, simulations, alpha, target, seed, status.user_id),
        task_id=status.id))


def study_jobs(*, study: Study, limit: int = 10) -> list[JobStatus]:
    """The study's most recent jobs, newest first (for the Data page)."""
    root = jobs_root()
    if not root.exists():
        return []
    found = []
    for path in root.glob(f"*/{STATUS_FILE}"):
        try:
            status = JobStatus(**json.loads(path.read_text(encoding="utf-8")))
        except (OSError, ValueError, TypeError):
            continue
        if status.study == study.slug:
            found.append(status)
    return sorted(found, key=lambda s: s.updated_at, reverse=True)[:limit]


def _mentions(path: Path, pattern: re.Pattern[bytes]) -> bool:
    """Whether a job file holds the pattern (zip members are read too)."""
    if zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as archive:
            return any(pattern.search(archive.read(name)) for name in archive.namelist())
    return bool(pattern.search(path.read_bytes()))


def jobs_delete_mentioning(*, study: Study, code: str) -> list[str]:
    """Delete the study's job directories whose files name the participant code (erasure: old
    exports and reports are copies; a new job makes them again without the participant)."""
    pattern = re.compile(rb"(?<![A-Za-z0-9_-])" + re.escape(code.encode()) + rb"(?![A-Za-z0-9_-])")
    removed = []
    for status in study_jobs(study=study, limit=10**9):
        directory = job_dir(status.id)
        files = [p for p in directory.rglob("*") if p.is_file() and p.name != STATUS_FILE]
        if any(_mentions(p, pattern) for p in files):
            shutil.rmtree(directory, ignore_errors=True)
            removed.append(status.id)
    return removed
