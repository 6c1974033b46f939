"""Text cells a spreadsheet would run as a formula, neutralised in every CSV the project writes.

A text cell starting with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return gets a leading
``'`` (Excel, LibreOffice and Google Sheets then show it as text; OWASP's advice for CSV
injection). Numbers are never touched, neither as numbers nor as text that is one number
(``-0.5``): a number is not a formula. The rule is reversible (``restore``), so the project's own
readers of its CSVs (the report from an export folder, SPSS) see exactly what was stored.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
QUOTE = "'"
CODEBOOK_NOTE = (
    "Text cells that start with =, +, -, @, a tab or a carriage return are written with one leading ' so that "
    "spreadsheets show them as text instead of running them as formulas (a text cell that already starts with ' "
    "followed by such a character gets one more). Numbers are written as they are. To recover the text, remove "
    "one leading ' from cells where it is followed by one of those characters or by another '."
)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _needs_quote(text: str) -> bool:
    """True when a spreadsheet would run the text, or ``restore`` would otherwise strip a quote of its own."""
    bare = text.lstrip(QUOTE)
    return bool(bare) and bare[0] in FORMULA_STARTS and not _is_number(bare)


def neutralise(value: Any) -> Any:
    """The cell as written: formula-like text quoted, everything else unchanged."""
    if isinstance(value, str) and _needs_quote(value):
        return QUOTE + value
    return value


def restore(value: Any) -> Any:
    """The inverse of ``neutralise`` (for the project's own readers of its CSVs)."""
    if isinstance(value, str) and value.startswith(QUOTE) and _needs_quote(value[1:]):
        return value[1:]
    return value


def neutralise_row(row: Mapping[str, Any]) -> dict[str, Any]:
    """One CSV row as written."""
    return {key: neutralise(value) for key, value in row.items()}


def _text_columns(frame: pd.DataFrame) -> list[str]:
    return [c for c in frame.columns if frame[c].dtype == object or pd.api.types.is_string_dtype(frame[c])]


def neutralise_frame(frame: pd.DataFrame) -> pd.DataFrame:
    """A copy of the frame with its text cells neutralised (numeric columns untouched)."""
    out = frame.copy()
    for column in _text_columns(out):
        out[column] = out[column].map(neutralise)
    return out


def restore_frame(frame: pd.DataFrame) -> pd.DataFrame:
    """The frame as it was before ``neutralise_frame`` (for reading an export back)."""
    for column in _text_columns(frame):
        frame[column] = frame[column].map(restore)
    return frame
