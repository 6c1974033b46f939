"""Files PersonaLab's processes create under var/ are the owner's only (0600 files, 0700 directories)."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from studyapp.infra.config import var_dir
from studyapp.infra.private_files import make_private
from studyapp.infra.stack import Stack

ROOT = Path(__file__).resolve().parents[3]


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.fixture
def open_umask():
    """The caller's usual umask (022): the code, not the shell, must make the files private."""
    previous = os.umask(0o022)
    yield
    os.umask(previous)


def test_a_new_var_dir_is_private(tmp_path, open_umask):
    made = var_dir({"PERSONALAB_VAR_DIR": str(tmp_path / "fresh" / "var")})
    assert _mode(made) == 0o700


def test_stack_children_and_their_logs_are_private(tmp_path, open_umask):
    """What Redis, a worker or daphne would write (a child of the stack) and the log the stack opens."""
    stack = Stack(env={**os.environ, "PERSONALAB_VAR_DIR": str(tmp_path / "var")})
    var = tmp_path / "var"
    child = stack._spawn("probe", [sys.executable, "-c", "import os; v = os.environ['PERSONALAB_VAR_DIR']; "
                                   "open(v + '/probe.out', 'w').write('x'); os.makedirs(v + '/probe.dir'); "
                                   "print('done')"])
    child.wait(timeout=60)
    stack.stop()
    assert _mode(stack.log_dir / "probe.log") == 0o600 and _mode(stack.log_dir) == 0o700
    assert (stack.log_dir / "probe.log").read_text().strip() == "done"
    assert _mode(var / "probe.out") == 0o600 and _mode(var / "probe.dir") == 0o700


def test_manage_py_creates_database_keys_and_exports_private(tmp_path, open_umask):
    env = {**os.environ, "PERSONALAB_VAR_DIR": str(tmp_path / "var"), "PYTHONPATH": str(ROOT)}
    env.pop("DJANGO_SECRET_KEY", None)
    manage = [sys.executable, str(ROOT / "manage.py")]
    out = tmp_path / "var" / "exports"
    for argv in (["migrate", "-v0"], ["seed_demo"], ["export_study", "kinova-personality", "--out", str(out)]):
        subprocess.run(manage + argv, cwd=ROOT, env=env, check=True, capture_output=True, timeout=300)
    var = tmp_path / "var"
    assert _mode(var / "personalab.sqlite3") == 0o600 and _mode(var / "secret_key") == 0o600
    files = [p for p in out.rglob("*") if p.is_file()]
    assert files and {_mode(p) for p in files} == {0o600} and _mode(out) == 0o700


def test_make_private_tightens_what_an_older_version_left_open(tmp_path):
    (tmp_path / "logs").mkdir(mode=0o755)
    old = tmp_path / "logs" / "daphne.log"
    old.write_text("x")
    old.chmod(0o644)
    assert make_private(tmp_path) >= 2
    assert _mode(old) == 0o600 and _mode(tmp_path / "logs") == 0o700
