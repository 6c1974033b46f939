"""Read an export directory (the export's CSVs) back into a ReportInput.

So a report can be regenerated from the exported files alone — by a reviewer without
the database, or by ``python -m studyapp.data.analysis EXPORT_DIR``.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from studyapp.data.analysis.csv_cells import neutralise_frame, restore_frame
from studyapp.data.analysis.schema import ReportInput

SCORES_FILE = "scores_wide.csv"
RESPONSES_FILE = "responses_long.csv"
CODES_FILE = "codes.csv"
BEHAVIOUR_FILE = "behaviour.csv"
PATHS_FILE = "paths.csv"
DESIGN_COLUMNS = ("pole_rule", "memory_persistence", "self_correction", "dominance_rule")
MISSING_FILE = "export directory {directory} has no {name}"

# Text columns must stay text even when every value looks numeric (participant "001").
_TEXT = {"participant": str, "condition": str, "personality": str, "exclusion_reason": str,
         "open_text": str, "instrument": str, "item": str, "code": str, "opposite": str,
         "category": str, "action": str, "pole": str, "phase": str, "status": str, "embodiment": str,
         "pole_rule": str, "memory_persistence": str, "style_tags": str}


def _read(path: Path) -> pd.DataFrame:
    head = pd.read_csv(path, nrows=0)
    dtypes = {c: t for c, t in _TEXT.items() if c in head.columns}
    frame = pd.read_csv(path, dtype=dtypes, keep_default_na=False, na_values=[""])
    for col in dtypes:
        frame[col] = frame[col].astype(object).where(frame[col].notna(), "")
    return restore_frame(frame)  # the text as stored, not as neutralised for spreadsheets


def read_export(directory: Path, *, study: str = "study", seed: int = 0,
                include_pilot: bool = False, include_dropouts: bool = False) -> ReportInput:
    """ReportInput from ``scores_wide.csv``, ``responses_long.csv`` and the optional ``codes.csv``,
    ``behaviour.csv`` and ``paths.csv`` (an older export without them gives a report without the check)."""
    directory = Path(directory)
    for name in (SCORES_FILE, RESPONSES_FILE):
        if not (directory / name).exists():
            raise FileNotFoundError(MISSING_FILE.format(directory=directory, name=name))
    codes_path, behaviour_path, paths_path = (directory / n for n in (CODES_FILE, BEHAVIOUR_FILE, PATHS_FILE))
    return ReportInput(
        scores_wide=_read(directory / SCORES_FILE),
        responses_long=_read(directory / RESPONSES_FILE),
        codes=_read(codes_path) if codes_path.exists() else None,
        behaviour=_read(behaviour_path) if behaviour_path.exists() else None,
        paths=_read(paths_path) if paths_path.exists() else None,
        study=study, seed=seed, include_pilot=include_pilot, include_dropouts=include_dropouts,
        design=_design(directory / BEHAVIOUR_FILE),
    )


def _design(behaviour_csv: Path) -> dict[str, str]:
    """The design choices the sessions recorded, when every played session agrees on each."""
    if not behaviour_csv.exists():
        return {}
    frame = pd.read_csv(behaviour_csv, dtype=str, keep_default_na=False)
    out = {}
    for column in DESIGN_COLUMNS:
        values = set(frame[column]) - {""} if column in frame else set()
        if len(values) == 1:
            out[column] = values.pop()
    return out


def write_input(data: ReportInput, directory: Path) -> list[Path]:
    """Write the input frames as the export's CSVs (used by tests and the synthetic CLI)."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    out = []
    for name, frame in ((SCORES_FILE, data.scores_wide), (RESPONSES_FILE, data.responses_long),
                        (CODES_FILE, data.codes), (BEHAVIOUR_FILE, data.behaviour), (PATHS_FILE, data.paths)):
        if frame is not None:
            neutralise_frame(frame).to_csv(directory / name, index=False, lineterminator="\n")
            out.append(directory / name)
    return out
