"""The input contract: clear errors for broken frames; CSV round trips give the same tables."""

from __future__ import annotations

import json
from dataclasses import replace

import pandas as pd
import pytest

from studyapp.data.analysis import SchemaError, compute_tables
from studyapp.data.analysis.__main__ import main
from studyapp.data.analysis.export_io import MISSING_FILE, read_export, write_input
from studyapp.data.analysis.provenance import data_hash
from studyapp.data.analysis.schema import (
    BAD_WEIGHTS,
    DUPLICATE_SESSIONS,
    MISSING_COLUMNS,
    SCORES_WIDE_COLUMNS,
)
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study


def test_missing_column_is_named(study):
    broken = study.scores_wide.drop(columns=["w_e", "speed_flag"])
    with pytest.raises(SchemaError) as err:
        replace(study, scores_wide=broken)
    assert str(err.value) == MISSING_COLUMNS.format(frame="scores_wide",
                                                    columns="w_e, speed_flag")


def test_missing_response_column_is_named(study):
    with pytest.raises(SchemaError, match="responses_long is missing required columns: value"):
        replace(study, responses_long=study.responses_long.drop(columns=["value"]))


def test_duplicate_sessions_rejected(study):
    doubled = pd.concat([study.scores_wide, study.scores_wide.head(1)])
    with pytest.raises(SchemaError) as err:
        replace(study, scores_wide=doubled)
    assert str(err.value).startswith(DUPLICATE_SESSIONS.split("{")[0])


def test_weights_out_of_range_rejected(study):
    bad = study.scores_wide.copy()
    bad.loc[0, "w_c"] = 2.0
    with pytest.raises(SchemaError) as err:
        replace(study, scores_wide=bad)
    assert str(err.value).startswith(BAD_WEIGHTS.split("{")[0])


def test_extra_columns_are_allowed(study):
    extra = study.scores_wide.assign(godspeed_likeability=3.0)
    assert tuple(replace(study, scores_wide=extra).scores_wide.columns[:18]) == \
        SCORES_WIDE_COLUMNS


def test_csv_round_trip_gives_identical_tables(tmp_path):
    # What the export writes and a researcher reads back must analyse the same.
    data = make_synthetic_study(seed=5, design=SyntheticDesign(attention_failures=2))
    write_input(data, tmp_path)
    again = read_export(tmp_path, seed=data.seed)
    assert again.scores_wide["exclusion_reason"].tolist() == \
        data.scores_wide["exclusion_reason"].tolist()
    assert data_hash(again) == data_hash(data)  # the footer hash identifies the export too
    a, b = compute_tables(data), compute_tables(again)
    for (stem, ta), (_, tb) in zip(a.named(), b.named(), strict=True):
        pd.testing.assert_frame_equal(ta.reset_index(drop=True), tb.reset_index(drop=True),
                                      check_dtype=False, obj=stem)


def test_missing_export_file_is_named(tmp_path):
    with pytest.raises(FileNotFoundError) as err:
        read_export(tmp_path)
    assert str(err.value) == MISSING_FILE.format(directory=tmp_path, name="scores_wide.csv")


def test_cli_reports_an_export_directory(tmp_path, capsys):
    small = make_synthetic_study(seed=2, design=SyntheticDesign(participants_per_condition=8))
    write_input(small, tmp_path / "export")
    assert main([str(tmp_path / "export"), "--out", str(tmp_path / "report"), "--seed", "2"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert (tmp_path / "report" / "report.html").exists()
    assert printed["data_hash"] == data_hash(read_export(tmp_path / "export"))
    assert str(tmp_path / "report" / "table2_poles.csv") in printed["files"]
