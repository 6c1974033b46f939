"""Shared, expensive-once fixtures for the report tests: one study, one report."""

from __future__ import annotations

import pytest

from studyapp.data.analysis.compute import compute_tables
from studyapp.data.analysis.report import generate_report
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study

DESIGN = SyntheticDesign(attention_failures=3, speed_flags=2, manual_exclusions=1,
                         pilot_participants=2)


@pytest.fixture(scope="session")
def study():
    """The paper's design with a few exclusions and two pilot participants per condition."""
    return make_synthetic_study(seed=7, design=DESIGN)


@pytest.fixture(scope="session")
def tables(study):
    return compute_tables(study)


@pytest.fixture(scope="session")
def report(study, tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    calls: list[tuple[float, str]] = []
    result = generate_report(study, out, progress=lambda f, m: calls.append((f, m)))
    return out, result, calls
