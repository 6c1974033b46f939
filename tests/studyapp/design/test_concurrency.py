"""Simultaneous enrollments never share a schedule row — on PostgreSQL and on the SQLite default."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = Path(__file__).with_name("enroll_race.py")
N = 12


def _race(env_extra: dict[str, str], tmp_path: Path) -> list[dict[str, str]]:
    env = dict(os.environ, PERSONALAB_VAR_DIR=str(tmp_path / "var"), PYTHONPATH=str(ROOT), **env_extra)
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), str(N)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _assert_distinct_balanced(results: list[dict[str, str]]) -> None:
    assert not [r for r in results if "crash" in r or "error" in r], results
    rows = [r["row"] for r in results]
    assert len(rows) == N and len(set(rows)) == N
    assert len({r["code"] for r in results}) == N
    assert Counter(r["condition"] for r in results) == {"not_speaking": N // 2, "speaking": N // 2}


def test_concurrent_enrollment_postgresql(pg_database, tmp_path):
    _assert_distinct_balanced(_race({"DATABASE_URL": pg_database}, tmp_path))


def test_concurrent_enrollment_sqlite_default(tmp_path):
    _assert_distinct_balanced(_race({}, tmp_path))
