"""The manipulation check's contrasts on behaviour data with known differences, against hand computation."""

from __future__ import annotations

import html
import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from studyapp.data.analysis.compute import compute_tables
from studyapp.data.analysis.export_io import read_export, write_input
from studyapp.data.analysis.manipulation import (
    ALL,
    MANIPULATION_COLUMNS,
    behaviour_sessions,
    designed_outcomes,
    manipulation_table,
)
from studyapp.data.analysis.manipulation_text import NO_DATA, caption, contrast_sentence, manipulation_sentences
from studyapp.data.analysis.path_figure import PATH_FIGURE_NAME, path_figure
from studyapp.data.analysis.poles import with_poles
from studyapp.data.analysis.report import generate_report
from studyapp.data.analysis.schema import SESSION_KEY, ReportInput, SchemaError
from studyapp.data.analysis.stats import cohens_d
from studyapp.data.analysis.synthetic_behaviour import synthetic_behaviour, synthetic_paths

LOW, HIGH = [1.0, 2.0, 3.0, 4.0], [3.0, 5.0, 6.0, 7.0, 8.0]


def _sessions() -> pd.DataFrame:
    """Four LE and five HE sessions (no other pole), all Speaking."""
    n = len(LOW) + len(HIGH)
    return with_poles(pd.DataFrame({
        "participant": [f"p{i}" for i in range(n)], "session_index": [1] * n, "condition": ["speaking"] * n,
        "w_e": [-1.0] * len(LOW) + [1.0] * len(HIGH), "w_a": [0.0] * n, "w_c": [0.0] * n,
    }))


def _row(table: pd.DataFrame, trait: str, measure: str, condition: str) -> pd.Series:
    hit = table[(table.trait == trait) & (table.measure == measure) & (table.condition == condition)]
    assert len(hit) == 1, (trait, measure, condition)
    return hit.iloc[0]


def test_peak_speed_contrast_matches_a_hand_computation():
    sessions = _sessions()
    behaviour = sessions[list(SESSION_KEY)].assign(peak_speed=LOW + HIGH)
    table = manipulation_table(behaviour_sessions(behaviour, sessions))
    assert tuple(table.columns) == MANIPULATION_COLUMNS
    row = _row(table, "extraversion", "peak_speed", "speaking")
    assert (row.g1, row.g2, row.g1_n, row.g2_n) == ("LE", "HE", 4, 5)
    assert row.g1_mean == pytest.approx(2.5) and row.g2_mean == pytest.approx(5.8)
    # U of G1 by hand: 3 ties 3 (0.5), 4 beats 3 (1); the rest lose
    assert row.u == pytest.approx(1.5)
    assert row.rank_biserial == pytest.approx(1 - 2 * 1.5 / 20)  # = 0.85, > 0: HE higher
    pooled = (3 * np.var(LOW, ddof=1) + 4 * np.var(HIGH, ddof=1)) / 7
    assert row.cohens_d == pytest.approx((5.8 - 2.5) / math.sqrt(pooled)) == pytest.approx(1.9621, abs=1e-4)
    ref = sps.mannwhitneyu(LOW, HIGH, alternative="two-sided", method="asymptotic", use_continuity=True)
    assert row.u == ref.statistic and row.p == pytest.approx(ref.pvalue)
    assert row.expected == "HE > LE"
    # Holm over the designed contrasts: this one, speaking and pooled (the other traits have no sessions)
    assert row.p_holm == pytest.approx(min(1.0, 2 * ref.pvalue)) and row.p_holm >= 0.05
    assert row.expressed == "direction_only"  # the designed way, not significant after Holm
    pooled_row = _row(table, "extraversion", "peak_speed", ALL)  # one condition: pooled = the same sessions
    assert pooled_row.u == row.u and pooled_row.p == row.p
    assert _row(table, "agreeableness", "peak_speed", ALL).g1_n == 0  # no A pole: no test
    assert math.isnan(_row(table, "agreeableness", "peak_speed", ALL).p)


def test_cohens_d_sign_and_degenerate_groups():
    assert cohens_d(LOW, HIGH) > 0 > cohens_d(HIGH, LOW)
    assert math.isnan(cohens_d([1.0], HIGH)) and math.isnan(cohens_d([2.0, 2.0], [2.0, 2.0]))


@pytest.fixture(scope="module")
def known(study) -> ReportInput:
    """The synthetic study with behaviour that follows the design: HE faster, LA replaces, LC misplaces.

    Noise keeps ties away; the differences are large enough that Holm over the table still finds them.
    """
    sessions = with_poles(study.scores_wide)
    rng = np.random.default_rng(3)
    n = len(sessions)
    behaviour = sessions[list(SESSION_KEY)].assign(
        peak_speed=np.where(sessions.pole_E == "HE", 0.33, 0.26) + rng.normal(0, 0.01, n),
        straightness=np.where(sessions.pole_A == "LA", 1.3, 1.05) + rng.normal(0, 0.02, n),
        n_replacements=np.where(sessions.pole_A == "LA", 3, 0) + rng.integers(0, 2, n),
        n_wrong_placements=np.where(sessions.pole_C == "HC", 2, 0) + rng.integers(0, 2, n),  # against the design
        n_verbal=np.where(sessions.condition == "speaking", rng.integers(3, 9, n), 0),
    )
    return replace(study, behaviour=behaviour)


def test_designed_differences_come_out_right_with_holm(known):
    table = compute_tables(known).manipulation
    assert set(table.condition) == {"not_speaking", "speaking", ALL}
    for family in (table.expected != "", table.expected == ""):  # Holm: designed contrasts, and the rest
        tested = table[family].dropna(subset=["p"])
        smallest = tested.loc[tested.p.idxmin()]
        assert smallest.p_holm == pytest.approx(min(1.0, len(tested) * smallest.p))
        assert (tested.p_holm >= tested.p).all()
    assert table[table.p.isna()].p_holm.isna().all()
    for condition in ("not_speaking", "speaking", ALL):
        peak = _row(table, "extraversion", "peak_speed", condition)
        assert peak.g2_mean > peak.g1_mean and peak.rank_biserial > 0.9 and peak.expressed == "yes"
        straight = _row(table, "agreeableness", "straightness", condition)
        assert straight.rank_biserial < -0.9 and straight.expected == "LA > HA" and straight.expressed == "yes"
        wrong = _row(table, "conscientiousness", "n_wrong_placements", condition)
        assert wrong.cohens_d > 0 and wrong.expressed == "opposite"
    assert _row(table, "extraversion", "n_verbal", ALL).expected == ""  # no designed difference
    outcomes = designed_outcomes(table)
    assert "HE > LE peak_speed" in outcomes["yes"] and "LC > HC n_wrong_placements" in outcomes["opposite"]
    assert "HE > LE mean_speed" not in sum(outcomes.values(), [])  # a measure the data lack is no row


def test_the_section_says_what_was_expressed(known):
    table = compute_tables(known).manipulation
    words = manipulation_sentences(table)
    assert words[0].startswith("All sessions — designed differences expressed: ")
    assert "HE > LE peak_speed" in words[0] and "the opposite of the design: LC > HC n_wrong_placements" in words[0]
    peak = contrast_sentence(_row(table, "extraversion", "peak_speed", ALL))
    assert peak.startswith("HE robots' placements peaked at 0.33 m/s vs 0.26 m/s for LE (means;")
    assert "r = ." in peak and "p < .001" in peak
    assert caption(table).endswith(words[-1])


def test_no_behaviour_data_gives_an_empty_section_that_says_so(study):
    table = compute_tables(study).manipulation
    assert table.empty and tuple(table.columns) == MANIPULATION_COLUMNS
    assert manipulation_sentences(table) == [NO_DATA] and caption(table) == NO_DATA
    assert path_figure(None, compute_tables(study).sessions).axes  # a figure that says "no recorded paths"


def test_an_old_export_folder_without_behaviour_gives_a_report_that_says_so(study, tmp_path):
    write_input(study, tmp_path / "old")
    assert not (tmp_path / "old" / "behaviour.csv").exists() and not (tmp_path / "old" / "paths.csv").exists()
    data = read_export(tmp_path / "old")
    assert data.behaviour is None and data.paths is None
    generate_report(data, tmp_path / "report")
    page = html.unescape((tmp_path / "report" / "report.html").read_text(encoding="utf-8"))
    assert NO_DATA in page and "Manipulation check:" in page and "Manipulation check. " not in page


def test_behaviour_goes_round_an_export_folder(known, tmp_path):
    write_input(known, tmp_path)
    again = read_export(tmp_path)
    pd.testing.assert_frame_equal(compute_tables(again).manipulation, compute_tables(known).manipulation)


def test_bad_behaviour_frames_are_refused_in_words(study):
    with pytest.raises(SchemaError, match="behaviour is missing required columns: session_index"):
        replace(study, behaviour=pd.DataFrame({"participant": ["p1"]}))
    with pytest.raises(SchemaError, match="paths is missing required columns"):
        replace(study, paths=pd.DataFrame({"participant": ["p1"]}))


def test_a_paper_sized_study_that_follows_the_design_expresses_every_designed_difference(study, tmp_path):
    """144 sessions with behaviour and paths generated as designed: each designed contrast comes out "yes"."""
    behaviour = synthetic_behaviour(study.scores_wide, seed=1)
    data = replace(study, behaviour=behaviour, paths=synthetic_paths(behaviour, seed=1))
    result = generate_report(data, tmp_path)
    outcomes = designed_outcomes(result.tables.manipulation)
    assert len(outcomes["yes"]) == 16 and not outcomes["no"] and not outcomes["opposite"], outcomes
    assert (tmp_path / PATH_FIGURE_NAME).stat().st_size > 20_000
    assert "16 of 16 designed behaviour differences expressed" in (tmp_path / "report.html").read_text()
