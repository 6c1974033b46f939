"""analysis.R (and analysis.sps) recompute the report's tables from the export folder alone."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from django.core.management import call_command

from studyapp.data.analysis.compute import compute_tables
from studyapp.data.analysis.export_io import write_input
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study
from studyapp.data.export.writers import SCRIPTS, write_sav, write_scripts
from tests.studyapp.data_helpers import collect

R_TABLES = ("table2_poles", "table3_conditions", "table4_anova", "table5_cross")
RSCRIPT = shutil.which("Rscript")
PSPP = shutil.which("pspp")
TOLERANCE = 1e-6


def run_r(export_dir: Path, *extra: str) -> Path:
    assert RSCRIPT, "Rscript is missing: `make` installs it (Debian package r-base-core)"
    out = export_dir / "R_tables"
    subprocess.run([RSCRIPT, str(export_dir / "analysis.R"), str(export_dir), str(out), *extra],
                   check=True, capture_output=True, timeout=300)
    return out


def run_pspp(export_dir: Path) -> Path:
    """analysis.sps in the export folder, as a researcher runs it there; its sps_*.csv files."""
    assert PSPP, "pspp is missing: `make` installs it (Debian package pspp)"
    run = subprocess.run([PSPP, "analysis.sps", "-o", "analysis_output.txt"], cwd=export_dir,
                         capture_output=True, timeout=300, text=True)
    log = (export_dir / "analysis_output.txt").read_text(encoding="utf-8")
    assert run.returncode == 0 and "error" not in log.lower(), log[:2000]
    assert not (export_dir / "sps_long.sav").exists()  # its scratch file is cleaned up
    return export_dir


def assert_same_table(report: pd.DataFrame, other: pd.DataFrame, name: str) -> None:
    """Same columns and rows; text equal; every number within TOLERANCE; NaN where NaN."""
    assert list(other.columns) == list(report.columns), name
    assert len(other) == len(report), name
    for col in report.columns:
        if pd.api.types.is_numeric_dtype(report[col]):
            expected = report[col].to_numpy(float)
            got = pd.to_numeric(other[col], errors="coerce").to_numpy(float)
            np.testing.assert_array_equal(np.isnan(got), np.isnan(expected), err_msg=f"{name}.{col}")
            finite = np.isfinite(expected)
            np.testing.assert_allclose(got[finite], expected[finite], rtol=0, atol=TOLERANCE,
                                       err_msg=f"{name}.{col}")
            assert (got[~finite & ~np.isnan(expected)] == expected[~finite & ~np.isnan(expected)]).all()
        else:
            assert list(other[col].astype(str)) == list(report[col].astype(str)), f"{name}.{col}"


def assert_r_reproduces(export_dir: Path, tables: dict[str, pd.DataFrame], *extra: str) -> None:
    out = run_r(export_dir, *extra)
    for stem in R_TABLES:
        assert_same_table(tables[stem], pd.read_csv(out / f"{stem}.csv", keep_default_na=False,
                                                    na_values=[""]), stem)


def assert_sps_reproduces(export_dir: Path, tables: dict[str, pd.DataFrame]) -> None:
    out = run_pspp(export_dir)
    for stem in R_TABLES:
        assert_same_table(tables[stem], read_sps(out, stem), f"sps {stem}")


def read_sps(export_dir: Path, stem: str) -> pd.DataFrame:
    """One sps_<table>.csv (PSPP writes a missing number as a blank and pads text)."""
    got = pd.read_csv(export_dir / f"sps_{stem}.csv", keep_default_na=False, na_values=["", " "],
                      skipinitialspace=True)
    for col in got.columns:
        if not pd.api.types.is_numeric_dtype(got[col]):
            got[col] = got[col].astype(str).str.strip()
    return got


def synthetic_export(data, directory: Path) -> Path:
    """A synthetic study in the export's layout: its CSVs, data.sav and the scripts."""
    write_input(data, directory)
    wide = pd.read_csv(directory / "scores_wide.csv", dtype=str, keep_default_na=False)
    pd.DataFrame({"participant": wide.participant, "session_index": wide.session_index,
                  "started_at": "", "ended_at": ""}).to_csv(directory / "sessions.csv", index=False)
    write_sav(directory / "data.sav", directory)
    write_scripts(directory)
    return directory


@pytest.mark.parametrize(("seed", "design"), [
    (7, SyntheticDesign(attention_failures=3, speed_flags=2, manual_exclusions=1, pilot_participants=2)),
    (1, SyntheticDesign(participants_per_condition=3, attention_failures=2)),  # empty cells, tiny groups
])
def test_r_script_reproduces_tables_2_to_5_of_a_synthetic_study(tmp_path, seed, design):
    data = make_synthetic_study(seed=seed, design=design)
    assert_r_reproduces(synthetic_export(data, tmp_path), dict(compute_tables(data).named()))


def test_spss_syntax_reproduces_tables_2_to_5_of_a_synthetic_study(tmp_path):
    """The paper's design with exclusions and pilots (ties everywhere: the report's p is the
    normal approximation, the one the syntax computes)."""
    data = make_synthetic_study(seed=7, design=SyntheticDesign(
        attention_failures=3, speed_flags=2, manual_exclusions=1, pilot_participants=2))
    assert_sps_reproduces(synthetic_export(data, tmp_path), dict(compute_tables(data).named()))


DROPOUTS = SyntheticDesign(participants_per_condition=6, dropout_participants=2, pilot_participants=1)


def test_r_script_leaves_dropouts_out_by_default_as_the_report_does(tmp_path):
    data = make_synthetic_study(seed=5, design=DROPOUTS)
    assert_r_reproduces(synthetic_export(data, tmp_path), dict(compute_tables(data).named()))


def test_r_script_includes_dropouts_with_the_reports_option(tmp_path):
    data = replace(make_synthetic_study(seed=5, design=DROPOUTS), include_dropouts=True)
    assert_r_reproduces(synthetic_export(data, tmp_path), dict(compute_tables(data).named()),
                        "--include-dropouts")


def test_spss_syntax_leaves_dropouts_out_as_the_report_does(tmp_path):
    data = make_synthetic_study(seed=7, design=replace(DROPOUTS, participants_per_condition=24))
    assert_sps_reproduces(synthetic_export(data, tmp_path), dict(compute_tables(data).named()))


@pytest.mark.django_db
def test_every_export_carries_scripts_that_reproduce_the_report(paper_study, tmp_path):
    collect(paper_study, participants=8, pilots=2)
    export, report = tmp_path / "export", tmp_path / "report"
    call_command("export_study", "paper", "--out", str(export), "--include-pilot")
    call_command("study_report", "paper", "--out", str(report), "--include-pilot")
    assert all((export / name).is_file() for name in SCRIPTS)
    tables = {stem: pd.read_csv(report / f"{stem}.csv", keep_default_na=False, na_values=[""])
              for stem in R_TABLES}
    assert_r_reproduces(export, tables, "--include-pilot")


@pytest.mark.django_db
def test_spss_syntax_runs_on_a_real_export_and_agrees_with_the_report(paper_study, tmp_path):
    """On collected data (random answers, few participants) some comparisons have no ties, where
    the report's p is exact and the syntax's is not: there every statistic but p is compared."""
    collect(paper_study, participants=8, pilots=1)
    export, report = tmp_path / "export", tmp_path / "report"
    call_command("export_study", "paper", "--out", str(export))
    call_command("study_report", "paper", "--out", str(report))
    run_pspp(export)
    for stem in R_TABLES:
        expected = pd.read_csv(report / f"{stem}.csv", keep_default_na=False, na_values=[""])
        got = read_sps(export, stem)
        keep = [c for c in expected.columns if stem == "table4_anova" or not c.endswith(("p", "p_holm"))]
        assert_same_table(expected[keep], got[keep], f"sps {stem}")
