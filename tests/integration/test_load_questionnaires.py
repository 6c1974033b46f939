"""Many participants answering at once through the real server: nothing lost, nothing duplicated."""

from __future__ import annotations

import asyncio
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from studyapp.bench.load import run_users

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.integration
USERS = int(os.environ.get("PERSONALAB_LOAD_USERS", "50"))


def _script(live_stack, *args: str) -> object:
    out = subprocess.run([sys.executable, "-m", "studyapp.bench.load", *args], cwd=ROOT, env=live_stack.env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_concurrent_participants_lose_and_duplicate_nothing(live_stack):
    tokens = _script(live_stack, "prepare", str(USERS))
    result = asyncio.run(run_users(live_stack.base_url, tokens, seed=5))
    summary = result.summary()
    print(f"\n{USERS} participants at once: {summary}")
    assert result.errors == []
    assert result.finished == USERS
    stored = _script(live_stack, "verify")
    assert stored["submitted"] == 2 * USERS  # BFI-10 and the open question
    assert stored["drafts"] == 0 and stored["duplicate_answers"] == 0
    assert stored["answers"] == USERS * (11 + 1)
