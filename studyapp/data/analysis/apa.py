"""Numbers as an APA-style manuscript prints them: the one place the report rounds a value.

Two decimals; counts as integers; p as ``< .001`` or ``.034`` and statistics that cannot
exceed 1 (correlations, alpha, eta squared) without the leading zero; a real minus sign.
The CSVs keep full precision: this is for the HTML, the PDF and the .tex tables only.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from enum import Enum

import pandas as pd

MINUS = "−"  # U+2212, the typographic minus (a hyphen reads as a dash in print)
# Statistics bounded by 1 in absolute value: APA drops their leading zero.
BOUNDED: frozenset[str] = frozenset({
    "r", "rank_biserial", "rbc", "eta_sq", "alpha", "alpha_ci_low", "alpha_ci_high",
    "inter_item_r", "spearman_brown",
})
# Whole numbers that a float column may hold (degrees of freedom of the classic ANOVA).
INTEGERS: frozenset[str] = frozenset({"n", "df_between", "df_within"})


class Kind(Enum):
    """How a column's values are printed."""

    TEXT = "text"
    INTEGER = "integer"
    NUMBER = "number"
    BOUNDED = "bounded"
    P = "p"


def _missing(x: object) -> bool:
    return x is None or (isinstance(x, float) and math.isnan(x)) or x is pd.NA


def _signed(text: str, negative: bool) -> str:
    return f"{MINUS}{text}" if negative else text


def fmt_number(x: float, decimals: int = 2) -> str:
    """``3.17``, ``−0.45``; NaN as an empty cell."""
    if _missing(x):
        return ""
    text = f"{abs(float(x)):.{decimals}f}"
    return _signed(text, float(x) < 0 and float(text) != 0)


def fmt_bounded(x: float, decimals: int = 2) -> str:
    """A statistic in [-1, 1] without its leading zero: ``.45``, ``−.08``, ``1.00``."""
    text = fmt_number(x, decimals)
    return text.replace("0.", ".", 1) if text.lstrip(MINUS).startswith("0.") else text


def fmt_p(x: float) -> str:
    """``< .001`` below .001 (a printed .000 reads as an impossible p = 0), else three
    decimals without the leading zero: ``.034``."""
    if _missing(x):
        return ""
    if float(x) < 0.001:
        return "< .001"
    return f"{float(x):.3f}".replace("0.", ".", 1)


def fmt_integer(x: float) -> str:
    """A count: ``24``."""
    return "" if _missing(x) else str(int(round(float(x))))


def is_p_column(column: str) -> bool:
    """p values: ``p``, ``p_holm``, ``wilcoxon_p``, ``wilcoxon_p_holm``, ``p_anything``."""
    parts = column.split("_")
    return parts[0] == "p" or "p" in parts[1:2] or column.endswith("_p")


def column_kind(column: str, values: pd.Series) -> Kind:
    """The kind of a column from its name (last part after a group prefix) and dtype, so a
    column added to any report table is printed right without registering it."""
    base = column.split("_", 1)[1] if column.startswith(("g1_", "g2_", "wilcoxon_")) else column
    if is_p_column(column):
        return Kind.P
    if base in BOUNDED:
        return Kind.BOUNDED
    if base in INTEGERS or pd.api.types.is_integer_dtype(values) or pd.api.types.is_bool_dtype(
            values):
        return Kind.INTEGER
    if pd.api.types.is_numeric_dtype(values):
        return Kind.NUMBER
    return Kind.TEXT


FORMATTERS: dict[Kind, Callable[[float], str]] = {
    Kind.INTEGER: fmt_integer, Kind.NUMBER: fmt_number, Kind.BOUNDED: fmt_bounded,
    Kind.P: fmt_p,
}
