"""Benchmark of the pilot: the paper's full design played by simulated participants, for real.

``pilot_full_design_s`` is the wall time of ``simulate_study`` on the paper's design (48 pilot
participants × 3 sessions: real Dispatcher, planner, generator and PyBullet arm, the
questionnaires through their services, then the report), with 2 worker processes, as a
researcher would run it (Django start-up and the embedded Redis included). It runs in a child
process on a private temporary var dir (its own SQLite database and Redis socket), so the
researcher's database is never touched. The machine's load average is reported with it because
the machine is shared: other processes inflate the figure.

``pilot_time_<phase>_s`` are the seconds spent per phase summed over the participants (so the
game phases add up across both workers, the report is serial); ``pilot_time_<name>_s`` keys
such as ``physics`` or ``planning`` break the games down further when the pilot reports them.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from studyapp.infra.config import BASE_DIR

FULL_PARTICIPANTS = 48
QUICK_PARTICIPANTS = 4
WORKERS = 2
SEED = 7
STUDY = "kinova-personality"
CHILD_TIMEOUT_S = 1800.0
ERR_CHILD = "pilot bench step {step!r} failed (exit {code}): {tail}"
_LINE = re.compile(r"^(?P<key>[a-z_]+): (?P<value>-?[0-9.]+)$")


def _manage(args: list[str], env: dict[str, str], step: str) -> str:
    """Run one management command in the private environment; its stdout, or a clear error."""
    proc = subprocess.run(  # noqa: S603 - our own interpreter and manage.py
        [sys.executable, str(BASE_DIR / "manage.py"), *args], cwd=BASE_DIR, env=env,
        capture_output=True, text=True, timeout=CHILD_TIMEOUT_S, check=False)
    if proc.returncode != 0:
        tail = (proc.stderr or proc.stdout).strip().splitlines()[-5:]
        raise RuntimeError(ERR_CHILD.format(step=step, code=proc.returncode, tail=" | ".join(tail)))
    return proc.stdout


def _give_model(var_dir: Path, env: dict[str, str]) -> None:
    """The private var dir gets the researcher's trained generator (linked, read-only use), or a
    quick one trained into it: a pilot without the model would silently measure the rules."""
    from cognition.generator.store import DEFAULT_MODEL_DIR, model_available

    target = var_dir / "models" / "generator"
    target.parent.mkdir(parents=True, exist_ok=True)
    if model_available(DEFAULT_MODEL_DIR):
        target.symlink_to(DEFAULT_MODEL_DIR.resolve(), target_is_directory=True)
    else:
        _manage(["train_generator", "--quick", "--out", str(target)], env, "train_generator")


def _private_env(var_dir: Path) -> dict[str, str]:
    """The child's environment: its own var dir; never the researcher's database or Redis."""
    env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "REDIS_URL")}
    env.update(PERSONALAB_VAR_DIR=str(var_dir), DJANGO_SETTINGS_MODULE="studyapp.settings",
               PYTHONPATH=str(BASE_DIR) + os.pathsep + env.get("PYTHONPATH", ""))
    return env


def parse_summary(stdout: str) -> dict[str, float]:
    """The numeric ``key: value`` lines simulate_study prints at the end."""
    out: dict[str, float] = {}
    for line in stdout.splitlines():
        match = _LINE.match(line.strip())
        if match:
            out[match["key"]] = float(match["value"])
    return out


def run_bench(quick: bool = False) -> dict[str, float]:
    """Pilot the paper's design (quick: 4 participants) on a private var dir; figures by phase."""
    participants = QUICK_PARTICIPANTS if quick else FULL_PARTICIPANTS
    var_dir = Path(tempfile.mkdtemp(prefix="personalab-pilot-bench-"))
    try:
        env = _private_env(var_dir)
        _manage(["migrate", "-v", "0"], env, "migrate")
        _manage(["seed_demo"], env, "seed_demo")
        _give_model(var_dir, env)
        load_start = os.getloadavg()[0]
        t0 = time.perf_counter()
        stdout = _manage(["simulate_study", STUDY, "--participants", str(participants), "--seed", str(SEED),
                          "--workers", str(WORKERS), "--report-dir", str(var_dir / "report")],
                         env, "simulate_study")
        wall = time.perf_counter() - t0
        load_end = os.getloadavg()[0]
        summary = parse_summary(stdout)
        if "generator: model:" not in stdout:
            raise RuntimeError(ERR_CHILD.format(step="generator", code=0, tail="the pilot ran without the model"))
        if not (var_dir / "report" / "report.html").is_file():
            raise RuntimeError(ERR_CHILD.format(step="report", code=0, tail="no report.html written"))
    finally:
        shutil.rmtree(var_dir, ignore_errors=True)
    sessions = summary.get("sessions", 0.0)
    figures: dict[str, float] = {
        "pilot_full_design_s" if not quick else "pilot_quick_design_s": round(wall, 2),
        "pilot_participants": float(participants),
        "pilot_sessions": sessions,
        "pilot_valid_boards": summary.get("valid_boards", 0.0),
        "pilot_sessions_per_s": round(sessions / wall, 3) if wall else 0.0,
        "pilot_inner_wall_s": summary.get("wall_s", 0.0),
        "pilot_workers": float(WORKERS),
        "pilot_cpu_count": float(os.cpu_count() or 0),
        "pilot_loadavg_1m_start": round(load_start, 2),
        "pilot_loadavg_1m_end": round(load_end, 2),
    }
    for key, value in summary.items():
        if key.startswith("time_") and key.endswith("_s"):
            figures[f"pilot_{key}"] = value
    return figures
