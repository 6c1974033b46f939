"""The generated study follows the paper's design and is a pure function of its seed."""

from __future__ import annotations

from collections import Counter

import pandas as pd

from studyapp.data.analysis.provenance import data_hash
from studyapp.data.analysis.schema import (
    RESPONSES_LONG_COLUMNS,
    SCORE_COLUMNS,
    SCORES_WIDE_COLUMNS,
)
from studyapp.data.analysis.synthetic import ITEM_IDS, make_synthetic_study


def _poles(row: pd.Series) -> set[str]:
    out = set()
    for trait, col in (("C", "w_c"), ("E", "w_e"), ("A", "w_a")):
        if row[col] > 0:
            out.add("H" + trait)
        elif row[col] < 0:
            out.add("L" + trait)
    return out


def test_paper_design_is_balanced():
    data = make_synthetic_study(seed=1)
    s = data.scores_wide
    assert tuple(s.columns) == (*SCORES_WIDE_COLUMNS, "dropped_out")  # as the export writes it
    assert tuple(data.responses_long.columns) == RESPONSES_LONG_COLUMNS
    assert len(s) == 144
    for condition in ("not_speaking", "speaking"):
        part = s[s["condition"] == condition]
        assert part["participant"].nunique() == 24 and len(part) == 72
        personalities = Counter(part["personality"])
        assert len(personalities) == 12 and set(personalities.values()) == {6}
        poles = Counter(p for _, row in part.iterrows() for p in _poles(row))
        assert len(poles) == 6 and set(poles.values()) == {24}
        for _, sessions in part.groupby("participant"):
            assert sorted(sessions["session_index"]) == [1, 2, 3]
            covered = set().union(*(_poles(r) for _, r in sessions.iterrows()))
            assert covered == {"HC", "LC", "HE", "LE", "HA", "LA"}
    # Every personality has exactly two non-neutral traits at +-1.
    weights = s[["w_c", "w_e", "w_a"]].abs()
    assert (weights.sum(axis=1) == 2).all()


def test_item_level_responses_are_complete_and_on_the_scale():
    data = make_synthetic_study(seed=1)
    r = data.responses_long
    per_session = r.groupby(["participant", "session_index"])
    assert (per_session.size() == len(ITEM_IDS)).all()
    assert (per_session["position"].apply(sorted).map(tuple) == tuple(range(1, 12))).all()
    assert r["value"].between(1, 5).all()
    assert (r.loc[r["item"] == "bfi10_attention", "value"] == 5).all()
    assert data.scores_wide[list(SCORE_COLUMNS)].stack().between(1, 5).all()


def test_same_seed_same_study_other_seed_other_study():
    a, b, c = make_synthetic_study(seed=4), make_synthetic_study(seed=4), make_synthetic_study(9)
    assert data_hash(a) == data_hash(b)
    assert data_hash(a) != data_hash(c)


def test_codes_name_their_opposites_and_sessions(study):
    codes, scores = study.codes, study.scores_wide
    keys = set(zip(scores["participant"], scores["session_index"], strict=True))
    assert set(zip(codes["participant"], codes["session_index"], strict=True)) <= keys
    pairs = codes[codes["opposite"] != ""].drop_duplicates("code")
    mapping = dict(zip(pairs["code"], pairs["opposite"], strict=True))
    assert all(mapping.get(opp) == code for code, opp in mapping.items())
