"""All report tables from one ReportInput: the pure half of the report (no files)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import pandas as pd

from studyapp.data.analysis.manipulation import behaviour_sessions, manipulation_table
from studyapp.data.analysis.reliability import reliability_table
from studyapp.data.analysis.sample import analysed, in_scope, sample_table
from studyapp.data.analysis.schema import ReportInput
from studyapp.data.analysis.tables import (
    table2_poles,
    table3_conditions,
    table4_anova,
    table5_cross,
)
from studyapp.data.analysis.themes import table6_themes

# Output file stem for each table, in report order.
TABLE_FILES: tuple[tuple[str, str], ...] = (
    ("sample", "sample"),
    ("reliability", "reliability"),
    ("table2", "table2_poles"),
    ("table3", "table3_conditions"),
    ("table4", "table4_anova"),
    ("table5", "table5_cross"),
    ("table6", "table6_themes"),
    ("manipulation", "manipulation_check"),
)


@dataclass(frozen=True)
class ReportTables:
    """The computed tables plus the analysed-session frame the figures draw from."""

    sample: pd.DataFrame
    reliability: pd.DataFrame
    table2: pd.DataFrame
    table3: pd.DataFrame
    table4: pd.DataFrame
    table5: pd.DataFrame
    table6: pd.DataFrame
    manipulation: pd.DataFrame
    sessions: pd.DataFrame

    def named(self) -> Iterator[tuple[str, pd.DataFrame]]:
        """(file stem, table) pairs in report order."""
        for attr, stem in TABLE_FILES:
            yield stem, getattr(self, attr)


def compute_tables(data: ReportInput) -> ReportTables:
    """Compute every table of the report; deterministic for a given input."""
    sessions = analysed(in_scope(data))
    return ReportTables(
        sample=sample_table(data),
        reliability=reliability_table(data.responses_long, sessions, data.scales),
        table2=table2_poles(sessions),
        table3=table3_conditions(sessions),
        table4=table4_anova(sessions),
        table5=table5_cross(sessions),
        table6=table6_themes(sessions, data.codes, min_count=data.min_theme_count),
        manipulation=manipulation_table(behaviour_sessions(data.behaviour, sessions)),
        sessions=sessions,
    )
