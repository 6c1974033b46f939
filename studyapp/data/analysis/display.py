"""The printed form of a report table, shared by the HTML/PDF and the LaTeX renderers.

Built from any DataFrame by rules, not per table: human headings (``columns.heading``),
grouped columns under a spanning heading (``g1_mean`` -> "Mean" under "G1"), the two group
labels in one "G1 – G2" cell in the first column as in the paper's Table 2, labels instead of ids
(``not_speaking`` -> "Not-Speaking"), APA numbers (``apa``). So a table added to the report
gets all of this without code of its own.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from studyapp.data.analysis.apa import FORMATTERS, Kind, column_kind
from studyapp.data.analysis.columns import split_group
from studyapp.data.analysis.schema import CONDITION_LABELS, SCORE_LABELS

GROUP_PAIR = ("g1", "g2")
GROUPS_COLUMN = "groups"
EN_DASH = "–"
# Rough width of a printed column in points at the report's 8 pt table font: per character of
# its longest word or cell, plus the cell padding. Wider tables than PORTRAIT_POINTS go on a
# landscape page in the PDF (A4 portrait less margins is about 500 pt).
POINTS_PER_CHAR = 4.7
CELL_PADDING_POINTS = 8.0
PORTRAIT_POINTS = 580.0
ROW_LABELS = {"total": "Total", "all": "All"}  # summary rows of the sample and reliability tables


@dataclass(frozen=True)
class Column:
    """One printed column: its machine name, spanning heading ("" if none), own heading."""

    name: str
    group: str
    heading: str
    numeric: bool


@dataclass(frozen=True)
class DisplayTable:
    """Headings and cells as strings, ready to be set in any markup."""

    columns: list[Column]
    rows: list[list[str]]

    def spans(self) -> list[tuple[str, int]]:
        """The spanning-heading row as (heading, number of columns), "" for ungrouped runs."""
        out: list[tuple[str, int]] = []
        for col in self.columns:
            if out and out[-1][0] == col.group:
                out[-1] = (col.group, out[-1][1] + 1)
            else:
                out.append((col.group, 1))
        return out

    @property
    def grouped(self) -> bool:
        """Whether a row of spanning headings is printed above the column headings."""
        return any(c.group for c in self.columns)

    def points(self) -> float:
        """Estimated printed width: each column as wide as its longest heading word or cell."""
        total = 0.0
        for i, col in enumerate(self.columns):
            chars = max([len(w) for w in col.heading.split()] + [len(r[i]) for r in self.rows]
                        + [0])
            total += chars * POINTS_PER_CHAR + CELL_PADDING_POINTS
        return total

    @property
    def wide(self) -> bool:
        """Too wide for a portrait page."""
        return self.points() > PORTRAIT_POINTS


def label(value: object) -> str:
    """A cell of a text column as a reader knows it: condition and scale labels for ids."""
    text = "" if value is None or (isinstance(value, float) and value != value) else str(value)
    return CONDITION_LABELS.get(text) or SCORE_LABELS.get(text) or ROW_LABELS.get(text) or text


def _merge_groups(frame: pd.DataFrame) -> pd.DataFrame:
    """g1 and g2 as one "LE – HE" column, first: the paper's "Independent variables G1, G2"."""
    if not set(GROUP_PAIR) <= set(frame.columns):
        return frame
    merged = frame.copy()
    pair = [merged[c].map(label) for c in GROUP_PAIR]
    merged.insert(0, GROUPS_COLUMN,
                  pair[0].str.cat(pair[1], sep=f" {EN_DASH} "))
    return merged.drop(columns=list(GROUP_PAIR))


def display_table(frame: pd.DataFrame) -> DisplayTable:
    """The printed form of ``frame`` (columns in the frame's order)."""
    shown = _merge_groups(frame)
    columns: list[Column] = []
    cells: list[list[str]] = []
    for name in shown.columns:
        kind = column_kind(str(name), shown[name])
        group, own = split_group(str(name))
        columns.append(Column(str(name), group, own, kind is not Kind.TEXT))
        fmt = FORMATTERS.get(kind, label)
        cells.append([fmt(v) for v in shown[name].tolist()])
    rows = [list(r) for r in zip(*cells, strict=True)] if cells else []
    return DisplayTable(columns=columns, rows=rows)
