"""Every report table against an independent computation on a generated study.

The independent side filters the raw frames by weight sign itself, counts U over all
pairs, applies the textbook normal approximation and sums of squares by hand, so a bug
in pole derivation, grouping, pairing or keying in the module cannot hide here.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from studyapp.data.analysis.tables import TABLE2_COLUMNS, TABLE3_COLUMNS, TABLE4_COLUMNS

WEIGHT = {"E": "w_e", "A": "w_a", "C": "w_c"}
SCORE = {"E": "extraversion", "A": "agreeableness", "C": "conscientiousness"}
ALL_SCORES = ("extraversion", "agreeableness", "conscientiousness", "emotional_stability",
              "openness")


def _analysed(study) -> pd.DataFrame:
    s = study.scores_wide
    return s[(~s["pilot"].astype(bool)) & (~s["excluded"].astype(bool))]


def _mwu_by_hand(x: np.ndarray, y: np.ndarray) -> dict[str, float]:
    x, y = np.asarray(x, float), np.asarray(y, float)
    n1, n2 = len(x), len(y)
    u1 = float((x[:, None] > y[None, :]).sum() + 0.5 * (x[:, None] == y[None, :]).sum())
    n = n1 + n2
    _, t = np.unique(np.concatenate([x, y]), return_counts=True)
    sigma = math.sqrt(n1 * n2 / 12 * ((n + 1) - (t**3 - t).sum() / (n * (n - 1))))
    mu = n1 * n2 / 2
    p = 2 * sps.norm.sf((abs(u1 - mu) - 0.5) / sigma)  # R's correct = TRUE
    if (t == 1).all() and n1 < 50 and n2 < 50:  # R: exact without ties
        p = sps.mannwhitneyu(x, y, method="exact").pvalue
    return {"u": u1, "p": min(p, 1.0), "r": abs(u1 - mu) / sigma / math.sqrt(n),
            "rank_biserial": 1 - 2 * u1 / (n1 * n2)}


def _holm_by_hand(p: list[float]) -> np.ndarray:
    p = np.asarray(p)
    order = np.argsort(p)
    m = len(p)
    adj = np.maximum.accumulate([(m - i) * p[j] for i, j in enumerate(order)])
    out = np.empty(m)
    out[order] = np.minimum(adj, 1)
    return out


def _pairs(frame: pd.DataFrame, trait: str, dv: str) -> tuple[np.ndarray, np.ndarray]:
    lows, highs = [], []
    for _, g in frame.groupby("participant"):
        lo = g.loc[g[WEIGHT[trait]] < -1 / 3, dv]
        hi = g.loc[g[WEIGHT[trait]] > 1 / 3, dv]
        if len(lo) and len(hi):
            lows.append(lo.mean())
            highs.append(hi.mean())
    return np.array(lows), np.array(highs)


def _check_pole_row(row: pd.Series, part: pd.DataFrame, trait: str, dv: str) -> None:
    x = part.loc[part[WEIGHT[trait]] < -1 / 3, dv].to_numpy(float)
    y = part.loc[part[WEIGHT[trait]] > 1 / 3, dv].to_numpy(float)
    assert (row.g1_n, row.g2_n) == (len(x), len(y))
    assert row.g1_mean == pytest.approx(x.mean())
    assert row.g2_median == pytest.approx(np.median(y))
    assert row.g1_sd == pytest.approx(x.std(ddof=1))
    hand = _mwu_by_hand(x, y)
    for key in ("u", "p", "r", "rank_biserial"):
        assert row[key] == pytest.approx(hand[key], rel=1e-9, abs=1e-12), key
    lo, hi = _pairs(part, trait, dv)
    d = hi - lo
    nz = d[d != 0]
    ranks = sps.rankdata(np.abs(nz))
    assert row.wilcoxon_n == len(d)
    assert row.wilcoxon_w == pytest.approx(ranks[nz > 0].sum())
    # R's wilcox.test(paired = TRUE) with ties/zeros: zeros dropped, normal approximation
    # with tie and continuity correction (stats:::wilcox.test.default).
    # Without ties or zeros and n < 50, R computes the exact p instead.
    n = len(nz)
    _, t = np.unique(np.abs(nz), return_counts=True)
    if n == len(d) and (t == 1).all() and n < 50:
        expected = sps.wilcoxon(hi, lo, method="exact").pvalue
    else:
        sigma = math.sqrt(n * (n + 1) * (2 * n + 1) / 24 - (t**3 - t).sum() / 48)
        z = ranks[nz > 0].sum() - n * (n + 1) / 4
        z = (z - 0.5 * np.sign(z)) / sigma  # R: CORRECTION <- sign(z) * 0.5
        expected = 2 * sps.norm.sf(abs(z))
    assert row.wilcoxon_p == pytest.approx(expected, rel=1e-9)


def test_table2_matches_independent_computation(study, tables):
    t2 = tables.table2
    assert tuple(t2.columns) == TABLE2_COLUMNS
    assert len(t2) == 6
    data = _analysed(study)
    for row in t2.itertuples(index=False):
        trait = row.g1[1]
        assert row.trait == SCORE[trait] and row.g1 == f"L{trait}" and row.g2 == f"H{trait}"
        part = data[data["condition"] == row.condition]
        _check_pole_row(pd.Series(row._asdict()), part, trait, SCORE[trait])
    assert t2["p_holm"].to_numpy() == pytest.approx(_holm_by_hand(t2["p"].tolist()))
    assert t2["wilcoxon_p_holm"].to_numpy() == pytest.approx(
        _holm_by_hand(t2["wilcoxon_p"].tolist()))


def test_table2_recovers_injected_effects(tables):
    # The generator makes every high pole rated higher; the effect must come out positive.
    assert (tables.table2["rank_biserial"] > 0).all()
    assert (tables.table2["g2_mean"] > tables.table2["g1_mean"]).all()


def test_table5_matches_independent_computation(study, tables):
    t5 = tables.table5
    assert list(t5.columns[:3]) == ["trait", "dependent", "condition"]
    assert len(t5) == 3 * 4 * 2
    data = _analysed(study)
    for row in t5.itertuples(index=False):
        trait = row.g1[1]
        assert row.dependent != SCORE[trait] and row.dependent in ALL_SCORES
        part = data[data["condition"] == row.condition]
        _check_pole_row(pd.Series(row._asdict()), part, trait, row.dependent)
    assert t5["p_holm"].to_numpy() == pytest.approx(_holm_by_hand(t5["p"].tolist()))


def test_table3_matches_independent_computation(study, tables):
    t3 = tables.table3
    assert tuple(t3.columns) == TABLE3_COLUMNS
    assert list(t3["pole"]) == ["HE", "LE", "HA", "LA", "HC", "LC"]
    data = _analysed(study)
    for row in t3.itertuples(index=False):
        sign, trait = row.pole[0], row.pole[1]
        w = data[WEIGHT[trait]]
        part = data[w > 1 / 3] if sign == "H" else data[w < -1 / 3]
        x = part.loc[part["condition"] == "not_speaking", SCORE[trait]].to_numpy(float)
        y = part.loc[part["condition"] == "speaking", SCORE[trait]].to_numpy(float)
        assert (row.g1, row.g2, row.g1_n, row.g2_n) == ("not_speaking", "speaking",
                                                        len(x), len(y))
        hand = _mwu_by_hand(x, y)
        assert row.u == pytest.approx(hand["u"])
        assert row.p == pytest.approx(hand["p"], rel=1e-9)
    assert t3["p_holm"].to_numpy() == pytest.approx(_holm_by_hand(t3["p"].tolist()))


def test_table4_matches_sums_of_squares(study, tables):
    t4 = tables.table4
    assert tuple(t4.columns) == TABLE4_COLUMNS
    assert len(t4) == 12
    data = _analysed(study)
    for row in t4.itertuples(index=False):
        sign, trait = row.pole[0], row.pole[1]
        w = data[WEIGHT[trait]]
        part = data[((w > 1 / 3) if sign == "H" else (w < -1 / 3))
                    & (data["condition"] == row.condition)]
        others = [t for t in ("C", "E", "A") if t != trait]
        combo = part[[WEIGHT[t] for t in others]].apply(tuple, axis=1)
        y = part[SCORE[trait]].to_numpy(float)
        groups = [y[(combo == c).to_numpy()] for c in combo.unique()]
        grand = y.mean()
        ssb = sum(len(g) * (g.mean() - grand) ** 2 for g in groups)
        ssw = sum(((g - g.mean()) ** 2).sum() for g in groups)
        dfb, dfw = len(groups) - 1, len(y) - len(groups)
        f = (ssb / dfb) / (ssw / dfw)
        assert (row.df_between, row.df_within) == (dfb, dfw)
        assert row.f == pytest.approx(f)
        assert row.p == pytest.approx(sps.f.sf(f, dfb, dfw))
        assert row.eta_sq == pytest.approx(ssb / (ssb + ssw))


def test_table4_paper_design_has_four_groups_of_six(tables):
    # With no exclusions in a pole's cells the paper's F(3, 20) results.
    full = tables.table4[tables.table4["df_within"] == 20]
    assert (full["df_between"] == 3).all() and len(full) > 0


def test_sample_table_counts_by_hand(study, tables):
    s = study.scores_wide
    sample = tables.sample.set_index("condition")
    for condition in ("not_speaking", "speaking"):
        part = s[(s["condition"] == condition) & ~s["pilot"]]
        row = sample.loc[condition]
        assert row.participants == part["participant"].nunique() == 24
        assert row.sessions == len(part) == 72
        assert row.excluded_sessions == part["excluded"].sum()
        assert row.excluded_attention_check == (part["exclusion_reason"] == "attention_check").sum()
        assert row.excluded_speed_flag == (part["exclusion_reason"] == "speed_flag").sum()
        assert row.analysed_sessions == (~part["excluded"]).sum()
        assert row.pilot_left_out == (s["pilot"] & (s["condition"] == condition)).sum() == 6
    total = sample.loc["total"]
    assert total.excluded_sessions == 6
    assert (total.excluded_attention_check, total.excluded_speed_flag,
            total.excluded_manual) == (3, 2, 1)


def test_reliability_matches_alpha_formula(study, tables):
    rel = tables.reliability
    resp = study.responses_long
    keep = _analysed(study)[["participant", "session_index"]]
    reverse = {"bfi10_1", "bfi10_3", "bfi10_5", "bfi10_7", "bfi10_9"}
    for row in rel[rel["condition"] == "all"].itertuples(index=False):
        a, b = row.items.split()
        wide = resp[resp["item"].isin([a, b])].pivot_table(
            index=["participant", "session_index"], columns="item", values="value")
        wide = wide.reset_index().merge(keep, on=["participant", "session_index"])
        for item in (a, b):
            if item in reverse:
                wide[item] = 6 - wide[item]
        items = wide[[a, b]].astype(float)
        alpha = 2 * (1 - items.var(ddof=1).sum() / items.sum(axis=1).var(ddof=1))
        r = np.corrcoef(items[a], items[b])[0, 1]
        assert row.n == len(keep)
        assert row.alpha == pytest.approx(alpha)
        assert row.inter_item_r == pytest.approx(r)
        assert row.spearman_brown == pytest.approx(2 * r / (1 + r))
        assert row.inter_item_r > 0  # keying is right: items of one scale agree


def test_scores_equal_keyed_item_means(study):
    # The generator's scores_wide agrees with its responses_long (the export's contract).
    resp = study.responses_long
    wide = resp.pivot_table(index=["participant", "session_index"], columns="item",
                            values="value").reset_index()
    merged = study.scores_wide.merge(wide, on=["participant", "session_index"])
    expected = ((6 - merged["bfi10_1"]) + merged["bfi10_6"]) / 2
    assert merged["extraversion"].to_numpy() == pytest.approx(expected.to_numpy())
    es = (merged["bfi10_4"] + (6 - merged["bfi10_9"])) / 2
    assert merged["emotional_stability"].to_numpy() == pytest.approx(es.to_numpy())


def test_include_pilot_adds_pilot_sessions(study):
    from dataclasses import replace

    from studyapp.data.analysis.compute import compute_tables

    with_pilot = compute_tables(replace(study, include_pilot=True))
    total = with_pilot.sample.set_index("condition").loc["total"]
    assert total.pilot_sessions == 12 and total.pilot_left_out == 0
    assert total.participants == 52


def test_table3_recovers_the_condition_effect(tables):
    # The generator lowers perceived agreeableness when the robot speaks: LA(S) < LA(NS).
    la = tables.table3.set_index("pole").loc["LA"]
    assert la.g2_mean < la.g1_mean and la.rank_biserial < 0 and la.p < 0.05
