"""The report's sample: completers by default, dropouts' sessions counted and left out."""

from __future__ import annotations

from dataclasses import replace

import pandas as pd

from studyapp.data.analysis.compute import compute_tables
from studyapp.data.analysis.methods import dropout_sentence
from studyapp.data.analysis.sample import TOTAL, analysed, in_scope, sample_table
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study

DESIGN = SyntheticDesign(participants_per_condition=6, dropout_participants=2, pilot_participants=1)


def _study(**changes: object):
    return replace(make_synthetic_study(seed=3, design=DESIGN), **changes)


def _dropout_sessions(data) -> pd.DataFrame:
    s = data.scores_wide
    return s[s["dropped_out"] & ~s["pilot"]]


def test_dropouts_sessions_are_left_out_by_default_and_counted():
    data = _study()
    dropouts = _dropout_sessions(data)
    assert len(dropouts) == 2 * 2 * 3  # two per condition, three sessions each
    scope = in_scope(data)
    assert not scope["dropped_out"].any()
    assert set(dropouts["participant"]).isdisjoint(analysed(scope)["participant"])
    total = sample_table(data).set_index("condition").loc[TOTAL]
    assert total.dropouts_left_out == len(dropouts)
    assert total.sessions == len(data.scores_wide) - len(dropouts) - int(data.scores_wide["pilot"].sum())


def test_include_dropouts_analyses_them_and_counts_none_left_out():
    data = _study(include_dropouts=True)
    scope = in_scope(data)
    assert set(_dropout_sessions(data)["participant"]) <= set(scope["participant"])
    sample = sample_table(data).set_index("condition")
    assert (sample["dropouts_left_out"] == 0).all()


def test_per_condition_counts_add_up_to_the_total():
    sample = sample_table(_study()).set_index("condition")
    assert sample.drop(TOTAL)["dropouts_left_out"].sum() == sample.loc[TOTAL, "dropouts_left_out"] == 12


def test_a_dropout_changes_the_tables():
    """Leaving the dropouts out is not cosmetic: the tables are computed without them."""
    left_out, included = compute_tables(_study()), compute_tables(_study(include_dropouts=True))
    assert not left_out.table2["g1_n"].equals(included.table2["g1_n"])


def test_data_without_the_column_has_no_dropouts():
    data = _study()
    old = replace(data, scores_wide=data.scores_wide.drop(columns=["dropped_out"]))
    assert sample_table(old).set_index("condition").loc[TOTAL, "dropouts_left_out"] == 0


def test_the_methods_sentence_says_how_many_were_left_out_or_that_they_are_included():
    total = sample_table(_study()).set_index("condition").loc[TOTAL]
    assert dropout_sentence(total, include_dropouts=False) == (
        "12 sessions of participants who dropped out were left out (completers only).")
    assert "were included" in dropout_sentence(total, include_dropouts=True)
