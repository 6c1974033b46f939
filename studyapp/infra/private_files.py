"""``var/`` is private: the database, logs, exports, jobs and keys are readable by their owner only.

Every process PersonaLab starts creates files with umask 077 (``manage.py`` sets it before any
command runs; the stack passes it to Redis, the workers and daphne), so new files are 0600 and
new directories 0700; ``make_private`` tightens what an older version left readable.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import IO

PRIVATE_UMASK = 0o077
PRIVATE_FILE = 0o600


def use_private_umask() -> int:
    """From now on this process (and its children) create owner-only files; returns the previous umask."""
    return os.umask(PRIVATE_UMASK)


def open_private(path: Path, mode: str = "ab") -> IO[bytes]:
    """Open a file for writing that is created 0600 whatever the caller's umask."""
    flags = os.O_WRONLY | os.O_CREAT | (os.O_APPEND if "a" in mode else os.O_TRUNC)
    return os.fdopen(os.open(path, flags, PRIVATE_FILE), mode)


def make_private(root: Path) -> int:
    """Remove group and other permissions from ``root`` and everything under it; returns how many changed."""
    changed = 0
    for path in [root, *root.rglob("*")]:
        try:
            info = path.lstat()
        except FileNotFoundError:  # a socket or temp file that went away meanwhile
            continue
        if stat.S_ISLNK(info.st_mode) or info.st_uid != os.getuid() or not info.st_mode & 0o077:
            continue
        path.chmod(stat.S_IMODE(info.st_mode) & 0o700)
        changed += 1
    return changed
