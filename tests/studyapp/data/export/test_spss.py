"""data.sav's dictionary as SPSS users expect it, read back by PSPP itself (DISPLAY DICTIONARY)."""

from __future__ import annotations

import csv
import shutil
import subprocess

import pyreadstat
import pytest
from django.core.management import call_command

from studyapp.data.export import spss
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db
PSPP = shutil.which("pspp")


@pytest.fixture
def exported(paper_study, tmp_path):
    collect(paper_study, participants=4, pilots=0)
    call_command("export_study", "paper", "--out", str(tmp_path), "--include-excluded")
    return tmp_path


def _dictionary(sav) -> dict[str, dict[str, str]]:
    """PSPP's DISPLAY DICTIONARY as {variable: {column: value}} (its CSV output)."""
    assert PSPP, "pspp is missing: `make` installs it (Debian package pspp)"
    syntax = sav.parent / "dictionary.sps"
    syntax.write_text(f"GET FILE='{sav}'.\nDISPLAY DICTIONARY.\n", encoding="utf-8")
    out = sav.parent / "dictionary.csv"
    subprocess.run([PSPP, "-O", "format=csv", "-o", str(out), str(syntax)], check=True,
                   capture_output=True, timeout=120)
    lines = out.read_text(encoding="utf-8").splitlines()
    header_at = next(i for i, line in enumerate(lines) if line.startswith("Name,"))
    rows = list(csv.reader(lines[header_at:]))
    head = rows[0]
    table = {}
    for row in rows[1:]:
        if len(row) != len(head) or not row[0]:
            break
        table[row[0]] = dict(zip(head, row, strict=True))
    return table


def test_pspp_shows_scale_ordinal_and_nominal_measures(exported):
    variables = _dictionary(exported / "data.sav")
    for name in ("extraversion", "agreeableness", "conscientiousness", "emotional_stability", "openness",
                 "w_c", "session_s", "questionnaire_s"):
        assert variables[name]["Measurement Level"] == "Scale", name
    for name in ("bfi10_1", "bfi10_10", "bfi10_attention", "session_index"):
        assert variables[name]["Measurement Level"] == "Ordinal", name
    for name in ("participant", "condition", "condition_code", "excluded", "attention_ok", "exclusion_reason"):
        assert variables[name]["Measurement Level"] == "Nominal", name
    assert variables["extraversion"]["Label"].startswith("BFI-10 Extraversion")
    assert variables["bfi10_1"]["Label"].startswith("bfi10_1: ")
    assert variables["extraversion"]["Missing Values"] == "-9"
    assert variables["extraversion"]["Print Format"] == "F8.2"
    assert variables["bfi10_1"]["Print Format"] == variables["excluded"]["Print Format"] == "F8.0"


def test_value_labels_and_missing_values_are_declared(exported):
    frame, meta = pyreadstat.read_sav(str(exported / "data.sav"), user_missing=True)
    assert meta.variable_value_labels["bfi10_1"][1.0] == "Disagree strongly"
    assert meta.variable_value_labels["bfi10_1"][5.0] == "Agree strongly"
    assert meta.variable_value_labels["bfi10_1"][float(spss.MISSING_CODE)] == spss.MISSING_LABEL
    assert meta.missing_ranges["extraversion"] == [{"lo": -9.0, "hi": -9.0}]
    assert meta.variable_measure["extraversion"] == "scale"
    assert meta.variable_measure["bfi10_3"] == "ordinal"
    assert meta.variable_measure["condition_code"] == "nominal"
    assert len(frame) == 12
    assert frame["bfi10_attention"].isin([3.0, 5.0]).all()  # P002 failed it once
    assert (frame["session_s"] >= 0).all() and (frame["questionnaire_s"] > 0).all()
    answers = frame[[f"bfi10_{i}" for i in range(1, 11)]]
    assert answers.isin([1.0, 2.0, 3.0, 4.0, 5.0]).all().all()
