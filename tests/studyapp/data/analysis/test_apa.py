"""APA numbers, human headings and the printed form of any table (also one the report adds later)."""

from __future__ import annotations

import math

import pandas as pd

from studyapp.data.analysis.apa import (
    Kind,
    column_kind,
    fmt_bounded,
    fmt_integer,
    fmt_number,
    fmt_p,
    is_p_column,
)
from studyapp.data.analysis.columns import COLUMN_DOCS, COLUMN_HEADINGS, heading, split_group
from studyapp.data.analysis.display import display_table


def test_p_values_as_apa_prints_them():
    assert fmt_p(0.0342) == ".034"
    assert fmt_p(0.0004) == "< .001" and fmt_p(0.0) == "< .001"
    assert fmt_p(0.001) == ".001" and fmt_p(0.0495) == ".050"
    assert fmt_p(1.0) == "1.000"
    assert fmt_p(math.nan) == ""


def test_numbers_two_decimals_bounded_without_leading_zero_counts_as_integers():
    assert fmt_number(2.6) == "2.60" and fmt_number(172.0) == "172.00"
    assert fmt_number(-0.456) == "−0.46" and fmt_number(-0.001) == "0.00"  # no "−0.00"
    assert fmt_bounded(0.453) == ".45" and fmt_bounded(-0.083) == "−.08"
    assert fmt_bounded(1.0) == "1.00"
    assert fmt_integer(24.0) == "24" and fmt_integer(math.nan) == ""


def test_column_kinds_from_name_and_dtype():
    floats, ints, text = pd.Series([0.5]), pd.Series([3]), pd.Series(["x"])
    assert [is_p_column(c) for c in ("p", "p_holm", "wilcoxon_p", "wilcoxon_p_holm", "pole",
                                     "pilot_sessions")] == [True] * 4 + [False] * 2
    assert column_kind("wilcoxon_rbc", floats) is Kind.BOUNDED
    assert column_kind("df_within", floats) is Kind.INTEGER
    assert column_kind("g1_n", ints) is Kind.INTEGER
    assert column_kind("g1_mean", floats) is Kind.NUMBER
    assert column_kind("condition", text) is Kind.TEXT


def test_every_documented_column_has_a_human_heading():
    assert set(COLUMN_DOCS) - {"g1_mean", "g1_median", "g1_sd", "g1_n", "g2_mean", "g2_median",
                               "g2_sd", "g2_n", "wilcoxon_w", "wilcoxon_p", "wilcoxon_n",
                               "wilcoxon_rbc", "wilcoxon_p_holm"} <= set(COLUMN_HEADINGS)
    assert split_group("g2_sd") == ("G2", "SD")
    assert split_group("wilcoxon_p_holm") == ("Paired Wilcoxon signed-rank", "p\u00a0(Holm)")
    assert heading("mean_rating_diff") == "Mean rating diff"  # a new column never prints raw


def test_a_table_added_later_gets_headings_groups_and_apa_numbers():
    # e.g. a manipulation check the report does not know about yet
    frame = pd.DataFrame({
        "condition": ["not_speaking", "speaking"], "g1": ["LE", "LE"], "g2": ["HE", "HE"],
        "g1_mean": [2.6, 3.0], "g1_n": [24, 24], "g2_mean": [3.1666, 3.94], "g2_n": [24, 24],
        "designed_score_delta": [0.5, -0.25], "p": [0.013, 0.00002], "r": [0.36, -0.5],
    })
    table = display_table(frame)
    assert [c.heading for c in table.columns] == [
        "G1\u00a0–\u00a0G2", "Condition", "Mean", "N", "Mean", "N", "Designed score delta", "p", "r"]
    assert table.spans() == [("", 2), ("G1", 2), ("G2", 2), ("", 3)]
    assert table.rows[0] == ["LE – HE", "Not-Speaking", "2.60", "24", "3.17", "24", "0.50",
                             ".013", ".36"]
    assert table.rows[1][-3:] == ["−0.25", "< .001", "−.50"]
    assert not table.wide


def test_empty_table_keeps_its_headings():
    table = display_table(pd.DataFrame(columns=["pole", "f", "p"]))
    assert [c.heading for c in table.columns] == ["Pole", "F", "p"] and table.rows == []
