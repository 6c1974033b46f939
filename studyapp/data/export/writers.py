"""Writers: CSV, SPSS (.sav via pyreadstat) and the zip bundle. They format; they never compute."""

from __future__ import annotations

import csv
import hashlib
import zipfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from studyapp.data.analysis.csv_cells import neutralise_row, restore_frame
from studyapp.data.export import codebook
from studyapp.data.export.rows import FILE_ROWS, ExportOptions
from studyapp.models import Study

Progress = Callable[[float, str], None]
BOOL_LABELS = {0: "no", 1: "yes"}


def write_csv(path: Path, columns: list[str], rows: Iterable[Mapping[str, Any]]) -> int:
    """One CSV with a header, formula-like text neutralised (``csv_cells``); returns the number of data rows."""
    n = 0
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns, extrasaction="raise")
        writer.writeheader()
        for row in rows:
            writer.writerow(neutralise_row(row))
            n += 1
    return n


def _with_behaviour(frame: pd.DataFrame, behaviour_csv: Path | None) -> tuple[pd.DataFrame, list[codebook.Column]]:
    """scores_wide plus each session's behaviour measures (the manipulation check beside the ratings)."""
    keys = ["participant", "session_index"]
    extra = [c for c in codebook.FILES["behaviour.csv"] if c.name not in codebook.columns("scores_wide.csv")]
    if behaviour_csv is None or not behaviour_csv.exists():
        return frame, []
    behaviour = pd.read_csv(behaviour_csv, dtype={"participant": str, "style_tags": str, "embodiment": str,
                                                  "pole_rule": str, "memory_persistence": str},
                            keep_default_na=False)
    merged = frame.merge(behaviour[keys + [c.name for c in extra]], on=keys, how="left")
    for c in extra:
        if c.type == "string":
            merged[c.name] = merged[c.name].fillna("").astype(str)
    return merged, extra


def write_sav(path: Path, scores_csv: Path, behaviour_csv: Path | None = None) -> None:
    """scores_wide (with the sessions' behaviour measures when given) as SPSS, with variable labels
    (from the codebook) and value labels."""
    import pyreadstat

    frame = pd.read_csv(scores_csv, dtype={"participant": str, "open_text": str, "exclusion_reason": str,
                                           "personality": str, "condition": str}, keep_default_na=False)
    frame, extra = _with_behaviour(frame, behaviour_csv)
    cols = [*codebook.FILES["scores_wide.csv"], *extra]
    frame = restore_frame(frame)  # SPSS gets the text as stored, not as neutralised for spreadsheets
    for name in ("pilot", "excluded", "speed_flag", "attention_ok"):
        frame[name] = frame[name].map({"True": 1, "False": 0, True: 1, False: 0, "": None}).astype("Float64")
    numeric = [c.name for c in cols if c.type in ("float", "integer")]
    for name in numeric:
        frame[name] = pd.to_numeric(frame[name].replace("", None), errors="coerce")
    conditions = sorted(frame["condition"].unique()) if len(frame) else []
    frame["condition_code"] = frame["condition"].map({c: i + 1 for i, c in enumerate(conditions)}).astype("Float64")
    labels = {c.name: c.meaning[:250] for c in cols}
    labels["condition_code"] = "Condition as a number (see value labels)"
    value_labels = {n: BOOL_LABELS for n in ("pilot", "excluded", "speed_flag", "attention_ok")}
    value_labels["condition_code"] = {i + 1: c for i, c in enumerate(conditions)}
    frame = frame.astype({c: "float64" for c in frame.columns if str(frame[c].dtype) == "Float64"})
    pyreadstat.write_sav(frame, str(path), column_labels=labels, variable_value_labels=value_labels)


def export_study(*, study: Study, out_dir: Path, options: ExportOptions, progress: Progress | None = None
                 ) -> dict[str, int]:
    """Write every file, the codebook and data.sav into ``out_dir``; returns rows per file."""
    out_dir.mkdir(parents=True, exist_ok=True)
    counts: dict[str, int] = {}
    steps = len(FILE_ROWS) + 2
    for i, (name, rows) in enumerate(FILE_ROWS.items()):
        if progress:
            progress(i / steps, f"writing {name}")
        counts[name] = write_csv(out_dir / name, codebook.columns(name), rows(study, options))
    if progress:
        progress((steps - 2) / steps, "writing codebook.csv")
    counts["codebook.csv"] = write_csv(out_dir / "codebook.csv", ["file", "column", "type", "allowed", "meaning"],
                                       codebook.codebook_rows())
    if progress:
        progress((steps - 1) / steps, "writing data.sav")
    write_sav(out_dir / "data.sav", out_dir / "scores_wide.csv", out_dir / "behaviour.csv")
    if progress:
        progress(1.0, "done")
    return counts


def zip_directory(directory: Path, zip_path: Path) -> str:
    """Bundle an export for download; returns the sha256 of the zip (for the audit log)."""
    with zipfile.ZipFile(zip_path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for f in sorted(directory.iterdir()):
            if f.is_file() and f != zip_path:
                zf.write(f, arcname=f.name)
    return hashlib.sha256(zip_path.read_bytes()).hexdigest()


def directory_hash(directory: Path) -> str:
    """sha256 over the exported files' names and bytes."""
    h = hashlib.sha256()
    for f in sorted(directory.iterdir()):
        if f.is_file() and f.suffix in (".csv", ".sav"):
            h.update(f.name.encode())
            h.update(f.read_bytes())
    return h.hexdigest()
