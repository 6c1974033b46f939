"""Table 6: counting per pole, one-for-one cancellation of opposites, the ≥ 5 threshold."""

from __future__ import annotations

import pandas as pd
import pytest

from studyapp.data.analysis.sample import analysed, in_scope
from studyapp.data.analysis.schema import (
    RESPONSES_LONG_COLUMNS,
    SCORES_WIDE_COLUMNS,
    ReportInput,
    SchemaError,
)
from studyapp.data.analysis.themes import (
    CONFLICTING_OPPOSITES,
    TABLE6_COLUMNS,
    cancel_opposites,
    opposite_map,
    table6_themes,
)


def _scores(n: int, *, excluded: tuple[int, ...] = ()) -> pd.DataFrame:
    rows = []
    for i in range(n):
        rows.append({c: None for c in SCORES_WIDE_COLUMNS} | {
            "participant": f"P{i:02d}", "condition": "not_speaking", "session_index": 1,
            "personality": "HC+HE", "w_c": 1.0, "w_e": 1.0 if i % 2 else -1.0, "w_a": 0.0,
            "pilot": False, "attention_ok": True, "excluded": i in excluded,
            "exclusion_reason": "manual" if i in excluded else "", "speed_flag": False,
            "extraversion": 3.0, "agreeableness": 3.0, "conscientiousness": 4.0,
            "emotional_stability": 3.0, "openness": 3.0, "open_text": "",
        })
    return pd.DataFrame(rows)


def _codes(spec: dict[str, tuple[range, str]]) -> pd.DataFrame:
    rows = [{"participant": f"P{i:02d}", "session_index": 1, "code": code, "opposite": opp,
             "category": "Robot perception"}
            for code, (sessions, opp) in spec.items() for i in sessions]
    return pd.DataFrame(rows)


def _frame(scores: pd.DataFrame, codes: pd.DataFrame | None) -> tuple[pd.DataFrame, ReportInput]:
    data = ReportInput(scores_wide=scores, responses_long=pd.DataFrame(
        columns=list(RESPONSES_LONG_COLUMNS)), codes=codes)
    return analysed(in_scope(data)), data


def test_opposites_cancel_one_for_one_and_threshold_applies():
    codes = _codes({
        "accurate": (range(0, 8), "distracted"),   # 8 HC sessions
        "distracted": (range(8, 11), ""),           # 3; opposite named only on one side
        "slow": (range(0, 6), "fast"),              # 6 - 2 = 4 < 5: dropped
        "fast": (range(6, 8), "slow"),
        "makes_mistakes": (range(0, 5), ""),        # no opposite: 5, kept
    })
    codes = pd.concat([codes, codes.iloc[[0]]])     # same code twice in one answer: once
    frame, data = _frame(_scores(12), codes)
    table = table6_themes(frame, data.codes, min_count=5)
    assert tuple(table.columns) == TABLE6_COLUMNS
    hc = table[table["pole"] == "HC"].set_index("code")
    assert set(hc.index) == {"accurate", "makes_mistakes"}
    assert (hc.loc["accurate", "n"], hc.loc["accurate", "n_opposite"],
            hc.loc["accurate", "n_net"]) == (8, 3, 5)
    assert hc.loc["accurate", "opposite"] == "distracted"
    assert hc.loc["makes_mistakes", "n_net"] == 5
    assert hc.loc["accurate", "category"] == "Robot perception"


def test_excluded_sessions_do_not_count():
    codes = _codes({"accurate": (range(0, 5), "")})
    frame, data = _frame(_scores(6, excluded=(0,)), codes)
    table = table6_themes(frame, data.codes, min_count=5)
    assert table[table["pole"] == "HC"].empty          # only 4 analysed sessions remain
    assert table6_themes(frame, data.codes, min_count=4)["n"].iloc[0] == 4


def test_counts_split_by_pole_of_each_trait():
    # Odd participants are HE, even LE; the same codes also count for HC (all sessions).
    codes = _codes({"fast": (range(1, 12, 2), "slow"), "slow": (range(0, 12, 2), "fast")})
    frame, data = _frame(_scores(12), codes)
    table = table6_themes(frame, data.codes, min_count=5)
    by = {(r.pole, r.code): r.n_net for r in table.itertuples()}
    assert by[("HE", "fast")] == 6 and by[("LE", "slow")] == 6
    assert ("HC", "fast") not in by and ("HC", "slow") not in by   # 6 vs 6 cancel to 0


def test_cancel_opposites_is_symmetric():
    assert cancel_opposites({"a": 7, "b": 3, "c": 2}, {"a": "b", "b": "a"}) == {
        "a": 4, "b": 0, "c": 2}


def test_conflicting_opposites_are_rejected():
    codes = pd.DataFrame({"participant": ["P1", "P1"], "session_index": [1, 1],
                          "code": ["fast", "fast"], "opposite": ["slow", "lazy"]})
    with pytest.raises(SchemaError) as err:
        opposite_map(codes)
    assert str(err.value) == CONFLICTING_OPPOSITES.format(code="fast",
                                                          opposites=["lazy", "slow"])


def test_no_codes_gives_empty_table_with_columns():
    frame, _ = _frame(_scores(3), None)
    assert tuple(table6_themes(frame, None).columns) == TABLE6_COLUMNS
