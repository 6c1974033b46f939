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


def _race(env_extra: dict[str, str], tmp_path: Path, *args: str, n: int = N) -> list[dict[str, str]]:
    env = dict(os.environ, PERSONALAB_VAR_DIR=str(tmp_path / "var"), PYTHONPATH=str(ROOT), **env_extra)
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), str(n), *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600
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


JOIN_N = 50      # arrivals at the same instant on the public link
JOIN_ROWS = 20   # rows per condition: 40 slots, so 10 arrivals find the study full


def _assert_joins_never_share_or_overfill(results: list[dict[str, str]]) -> None:
    assert not [r for r in results if "crash" in r], results
    joined = [r for r in results if "row" in r]
    assert len(joined) == 2 * JOIN_ROWS and len({r["row"] for r in joined}) == 2 * JOIN_ROWS
    assert len({r["panel_id"] for r in joined}) == len(joined)
    assert Counter(r["condition"] for r in joined) == {"not_speaking": JOIN_ROWS, "speaking": JOIN_ROWS}
    full = [r for r in results if "error" in r]
    assert len(full) == JOIN_N - 2 * JOIN_ROWS and all("is full" in r["error"] for r in full)


def test_fifty_public_arrivals_postgresql(pg_database, tmp_path):
    _assert_joins_never_share_or_overfill(
        _race({"DATABASE_URL": pg_database}, tmp_path, "join", str(JOIN_ROWS), n=JOIN_N))


def test_fifty_public_arrivals_sqlite_default(tmp_path):
    _assert_joins_never_share_or_overfill(_race({}, tmp_path, "join", str(JOIN_ROWS), n=JOIN_N))


def test_one_panel_id_arriving_many_times_at_once_gets_one_slot(tmp_path):
    results = _race({}, tmp_path, "join-same-id", str(JOIN_ROWS), n=8)
    assert not [r for r in results if "crash" in r or "error" in r], results
    assert len({r["row"] for r in results}) == 1 and {r["panel_id"] for r in results} == {"SAME"}
