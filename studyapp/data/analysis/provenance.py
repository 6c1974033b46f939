"""What a reviewer needs to reproduce the report: a hash of the data and the versions.

The hash is over a canonical CSV form (schema columns first, then extras sorted; rows
sorted by session and item), so it identifies the *data*, not the order a query happened
to return rows in.
"""

from __future__ import annotations

import hashlib
import platform
from importlib import metadata

import pandas as pd

from studyapp.data.analysis.schema import (
    CODES_COLUMNS,
    RESPONSES_LONG_COLUMNS,
    SCORES_WIDE_COLUMNS,
    ReportInput,
)

PACKAGES: tuple[str, ...] = ("numpy", "pandas", "scipy", "pingouin", "statsmodels", "matplotlib",
                             "weasyprint")


def _canonical_csv(frame: pd.DataFrame | None, columns: tuple[str, ...]) -> bytes:
    if frame is None:
        return b""
    ordered = [c for c in columns if c in frame] + sorted(
        str(c) for c in frame.columns if c not in columns
    )
    text = frame[ordered].astype(str)
    text = text.sort_values(ordered, kind="mergesort").reset_index(drop=True)
    return text.to_csv(index=False, lineterminator="\n").encode("utf-8")


def data_hash(data: ReportInput) -> str:
    """sha256 of the three input frames in canonical CSV form."""
    digest = hashlib.sha256()
    for name, frame, cols in (
        ("scores_wide", data.scores_wide, SCORES_WIDE_COLUMNS),
        ("responses_long", data.responses_long, RESPONSES_LONG_COLUMNS),
        ("codes", data.codes, CODES_COLUMNS),
    ):
        digest.update(f"--{name}--\n".encode())
        digest.update(_canonical_csv(frame, cols))
    return digest.hexdigest()


def software_versions() -> dict[str, str]:
    """Python and the versions of the packages that computed and drew the report."""
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions
