"""Writers: CSV, SPSS (.sav via pyreadstat) and the zip bundle. They format; they never compute."""

from __future__ import annotations

import csv
import hashlib
import shutil
import zipfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from studyapp.data.analysis.csv_cells import neutralise_row, restore_frame
from studyapp.data.export import codebook, spss
from studyapp.data.export.rows import FILE_ROWS, ExportOptions
from studyapp.models import Study

Progress = Callable[[float, str], None]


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


def write_sav(path: Path, out_dir: Path) -> None:
    """data.sav from the exported scores_wide, responses_long, sessions (and behaviour) CSVs, with the SPSS
    dictionary of ``export.spss`` (measures, value labels, missing values, variable labels)."""
    import pyreadstat

    def read(name: str) -> pd.DataFrame:  # the text as stored, not as neutralised for spreadsheets
        return restore_frame(pd.read_csv(out_dir / name, dtype=str, keep_default_na=False))

    behaviour = read("behaviour.csv") if (out_dir / "behaviour.csv").exists() else None
    sav = spss.spss_file(read("scores_wide.csv"), read("responses_long.csv"), read("sessions.csv"), behaviour)
    pyreadstat.write_sav(sav.frame, str(path), column_labels=sav.labels,
                         variable_value_labels=sav.value_labels, variable_measure=sav.measure,
                         missing_ranges=sav.missing, variable_format=sav.formats)


SCRIPTS_DIR = Path(__file__).with_name("scripts")
SCRIPTS: tuple[str, ...] = ("analysis.R", "analysis.sps")


def write_scripts(out_dir: Path) -> list[Path]:
    """The R and SPSS scripts that recompute the report's tables from the export folder alone."""
    paths = [out_dir / name for name in SCRIPTS]
    for path in paths:
        shutil.copyfile(SCRIPTS_DIR / path.name, path)
    return paths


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
    write_sav(out_dir / "data.sav", out_dir)
    write_scripts(out_dir)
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
