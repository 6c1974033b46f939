"""Selectors: the analysis package's ReportInput built from stored rows only.

The frames come from the very export row generators (so the report and the exported CSVs can
never disagree), typed column by column from the export codebook. Excluded sessions are always
included (flagged) so the report can count exclusions by reason; pilots only when asked.
Dropouts' sessions are always read (flagged); ``include_dropouts`` tells the report to analyse them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import Any

import pandas as pd

from studyapp.data.analysis import ReportInput
from studyapp.data.export import codebook
from studyapp.data.export.rows import (
    ExportOptions,
    behaviour_rows,
    codes_rows,
    paths_rows,
    responses_long_rows,
    scores_wide_rows,
)
from studyapp.models import Study

Rows = Callable[[Study, ExportOptions], Iterable[Mapping[str, Any]]]
BOOLEAN_TEXT = {True: True, False: False, "True": True, "False": False, "": None, None: None}


def _typed(frame: pd.DataFrame, file: str) -> pd.DataFrame:
    """Column types from the codebook: '' becomes missing in numeric and boolean columns."""
    for col in codebook.FILES[file]:
        if col.name not in frame:
            continue
        values = frame[col.name]
        if col.type == "float":
            frame[col.name] = pd.to_numeric(values, errors="coerce").astype(float)
        elif col.type == "integer":
            numbers = pd.to_numeric(values, errors="coerce")
            frame[col.name] = numbers.astype("int64") if numbers.notna().all() else numbers.astype("Int64")
        elif col.type == "boolean":
            flags = values.map(BOOLEAN_TEXT)
            frame[col.name] = flags.astype(bool) if flags.notna().all() else flags.astype("boolean")
        else:
            frame[col.name] = values.astype(object).where(values.notna(), "").astype(str)
    return frame


def frame_of(rows: Rows, file: str, study: Study, options: ExportOptions) -> pd.DataFrame:
    """One export file's rows as a typed DataFrame with the file's columns in order."""
    return _typed(pd.DataFrame(list(rows(study, options)), columns=codebook.columns(file)), file)


def report_options(*, include_pilot: bool) -> ExportOptions:
    """What the report reads: excluded sessions always (flagged), pilots when asked."""
    return ExportOptions(include_pilot=include_pilot, include_excluded=True)


def report_input(*, study: Study, include_pilot: bool = False, include_dropouts: bool = False,
                 min_theme_count: int = 5) -> ReportInput:
    """scores_wide, responses_long, codes, behaviour and paths of a study, in the schema of
    studyapp.data.analysis.schema."""
    options = report_options(include_pilot=include_pilot)
    codes = frame_of(codes_rows, "codes.csv", study, options)
    return ReportInput(
        scores_wide=frame_of(scores_wide_rows, "scores_wide.csv", study, options),
        responses_long=frame_of(responses_long_rows, "responses_long.csv", study, options),
        codes=codes,
        study=study.name,
        seed=int(study.seed),
        include_pilot=include_pilot,
        include_dropouts=include_dropouts,
        min_theme_count=min_theme_count,
        design={"pole_rule": study.pole_rule, "memory_persistence": study.memory_persistence,
                "self_correction": study.self_correction, "dominance_rule": study.dominance_rule},
        behaviour=frame_of(behaviour_rows, "behaviour.csv", study, options),
        paths=frame_of(paths_rows, "paths.csv", study, options),
    )
