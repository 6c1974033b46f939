"""Power by simulation: same p values as the report's tables, a closed form, type I error, inputs."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from studyapp.data import power_input
from studyapp.data.analysis import power, stats
from studyapp.data.analysis.sample import analysed, in_scope
from studyapp.data.analysis.synthetic import SyntheticDesign, make_synthetic_study
from studyapp.data.analysis.tables import table2_poles, table3_conditions

CONDITIONS = ("not_speaking", "speaking")


def paper_design(participants: int) -> power.PowerDesign:
    return power_input.paper_design(participants=participants, seed=1)


def null_model(r: float = 0.3, exclusion_rate: float = 0.0) -> power.EffectModel:
    cells = {(c, p): power.Cell(mean=3.0, sd=0.8) for c in CONDITIONS
             for p in ("HE", "LE", "HA", "LA", "HC", "LC")}
    return power.EffectModel(cells=cells, within_r=r, exclusion_rate=exclusion_rate, source="null")


def test_the_reports_tables_give_the_p_values_power_counts():
    """Simulated studies turned into the report's input: Table 2 and 3 p (raw and Holm) equal the
    arrays the power analysis counts, exclusions included."""
    model = power.paper_effects()
    model = power.EffectModel(cells=model.cells, within_r=0.4, exclusion_rate=0.12, source="test")
    sim = power.simulate(model, paper_design(12), participants=12, studies=4,
                         rng=np.random.default_rng(5))
    counted = power.analyse(sim, list(CONDITIONS))
    for i in range(4):
        data = power.as_report_input(sim, i)
        sessions = analysed(in_scope(data))
        assert len(sessions) == int((~sim.excluded["speaking"][i]).sum()
                                    + (~sim.excluded["not_speaking"][i]).sum())
        t2, t3 = table2_poles(sessions), table3_conditions(sessions)
        np.testing.assert_allclose(t2["p"], counted["table2"][i], rtol=1e-12)
        np.testing.assert_allclose(t2["p_holm"], counted["table2_holm"][i], rtol=1e-12)
        np.testing.assert_allclose(t2["wilcoxon_p_holm"], counted["table2_paired_holm"][i], rtol=1e-12)
        np.testing.assert_allclose(t3["p_holm"], counted["table3_holm"][i], rtol=1e-12)


def _mwu_power_closed_form(n: int, delta: float, alpha: float) -> float:
    """Power of the two-sided Mann-Whitney test for N(0,1) vs N(delta,1), n per group: U is
    asymptotically normal with Lehmann's variance under the alternative (Lehmann 1975, 2.3)."""
    p1 = sps.norm.cdf(delta / np.sqrt(2))
    cov = [[1.0, 0.5], [0.5, 1.0]]
    p2 = sps.multivariate_normal(mean=[delta / np.sqrt(2)] * 2, cov=cov).cdf([np.inf, np.inf]) \
        - 2 * (1 - p1) + sps.multivariate_normal(mean=[0, 0], cov=cov).cdf(
            [-delta / np.sqrt(2), -delta / np.sqrt(2)])
    var1 = n * n * (p1 * (1 - p1) + 2 * (n - 1) * (p2 - p1**2))
    sd0 = np.sqrt(n * n * (2 * n + 1) / 12)
    z = sps.norm.isf(alpha / 2)
    shift = n * n * (p1 - 0.5)
    return float(sps.norm.sf((z * sd0 - shift) / np.sqrt(var1))
                 + sps.norm.cdf((-z * sd0 - shift) / np.sqrt(var1)))


def test_mann_whitney_power_on_normal_data_matches_the_closed_form():
    """The rows implementation on 4,000 normal two-sample studies: its rejection rate lies in the
    Wilson interval around the asymptotic power, and a t-test's noncentral-t power is above it by
    about the rank test's 3/pi efficiency loss."""
    rng = np.random.default_rng(11)
    n, delta, alpha, trials = 50, 0.45, 0.05, 4000  # n >= 50: the normal approximation, as R
    x = rng.standard_normal((trials, n))
    y = rng.standard_normal((trials, n)) + delta
    k = int(np.sum(stats.mann_whitney_rows(x, y)["p"] < alpha))
    low, high = power.wilson_interval(np.array(k), trials, z=sps.norm.isf(0.0005))
    expected = _mwu_power_closed_form(n, delta, alpha)
    assert low <= expected <= high, (k / trials, expected)
    df, nc = 2 * n - 2, delta * np.sqrt(n / 2)
    t_crit = sps.t.isf(alpha / 2, df)
    t_power = sps.nct.sf(t_crit, df, nc) + sps.nct.cdf(-t_crit, df, nc)
    assert k / trials < t_power < k / trials + 0.06


def test_without_effects_holm_keeps_the_familywise_error_at_alpha():
    """No effect anywhere: the share of studies with any Holm-significant Table 2 test is <= alpha."""
    model, design = null_model(r=0.3, exclusion_rate=0.1), paper_design(12)
    sim = power.simulate(model, design, participants=12, studies=2000, rng=np.random.default_rng(2))
    counted = power.analyse(sim, list(CONDITIONS))
    any_hit = int(np.any(counted["table2_holm"] < 0.05, axis=1).sum())
    low, _ = power.wilson_interval(np.array(any_hit), 2000, z=sps.norm.isf(0.0005))
    assert low <= 0.05
    assert 0.005 < any_hit / 2000  # the tests do reject sometimes: not vacuous


def test_simulated_scores_have_the_cited_means_and_sds():
    model = power.paper_effects()
    sim = power.simulate(model, paper_design(24), participants=24, studies=2000,
                         rng=np.random.default_rng(3))
    for (condition, pole), cell in model.cells.items():
        trait = pole[1]
        j = ("E", "A", "C").index(trait)
        mask = power._poles(sim.rows[condition], trait) == pole
        values = sim.scores(condition)[..., j][:, mask]
        se = cell.sd / np.sqrt(values.size)  # sessions of a cell come from different participants
        assert values.mean() == pytest.approx(cell.mean, abs=5 * se), (condition, pole)
        assert values.std(ddof=1) == pytest.approx(cell.sd, abs=5 * se), (condition, pole)


def test_paper_effects_are_the_cited_table2_cells():
    model = power.paper_effects()
    assert len(model.cells) == 12
    he = model.cells[("speaking", "HE")]
    assert (he.mean, he.sd, he.n) == (3.94, 0.740, 24)
    assert he.cited == "Table 2, row LE-HE Speaking, G2"
    assert model.exclusion_rate == 0.0


def test_power_rises_with_n_and_the_smallest_n_is_read_off():
    result = power.power_analysis(power.paper_effects(), paper_design(36), participants=[12, 36],
                                  simulations=200, seed=4)
    t2 = result.table[result.table["family"] == "table2"]
    by_n = t2.pivot(index="test", columns="participants", values="power")
    assert (by_n[36] >= by_n[12] - 0.05).all()
    assert ((result.table["power_low"] <= result.table["power"])
            & (result.table["power"] <= result.table["power_high"])).all()
    assert set(result.smallest_n) == {f"{f}: {t}" for f in ("table2", "table2_paired")
                                      for t in t2["test"].unique()}
    for key, n in result.smallest_n.items():
        family, test = key.split(": ", 1)
        rows = result.table[(result.table["family"] == family) & (result.table["test"] == test)]
        reached = rows[rows["power"] >= 0.8]["participants"]
        assert n == (int(reached.min()) if len(reached) else None)
    again = power.power_analysis(power.paper_effects(), paper_design(36), participants=[12, 36],
                                 simulations=200, seed=4)
    pd.testing.assert_frame_equal(result.table, again.table)


def test_effects_estimated_from_a_study_recover_its_cells():
    data = make_synthetic_study(seed=9, design=SyntheticDesign(attention_failures=6))
    model = power.estimate_effects(data, source="collected")
    sessions = analysed(in_scope(data))
    he = sessions.loc[(sessions["condition"] == "speaking") & (sessions["pole_E"] == "HE"),
                      "extraversion"]
    cell = model.cells[("speaking", "HE")]
    assert (cell.mean, cell.n) == (pytest.approx(he.mean()), len(he))
    assert model.exclusion_rate == pytest.approx(6 / 144)
    assert 0.0 < model.within_r < 0.95


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"participants": [1]}, power.BAD_PARTICIPANTS.format(value=1)),
    ({"simulations": 0}, power.BAD_SIMULATIONS.format(value=0)),
    ({"alpha": 1.5}, power.BAD_ALPHA.format(value=1.5)),
    ({"target": 0}, power.BAD_TARGET.format(value=0)),
])
def test_bad_inputs_are_refused_in_words(kwargs, message):
    args = {"participants": [24], "simulations": 10, "alpha": 0.05, "target": 0.8, **kwargs}
    with pytest.raises(power.PowerError) as err:
        power.power_analysis(power.paper_effects(), paper_design(24), **args)
    assert str(err.value) == message


def test_no_sessions_to_estimate_from_is_a_clear_error():
    data = make_synthetic_study(seed=1, design=SyntheticDesign(participants_per_condition=1))
    empty = data.scores_wide.iloc[0:0]
    with pytest.raises(power.PowerError) as err:
        power.estimate_effects(type(data)(scores_wide=empty, responses_long=data.responses_long),
                               source="pilot")
    assert str(err.value) == power.NO_DATA.format(source="pilot",
                                                  detail=power.NONE_COMPLETED)
    with pytest.raises(power.PowerError) as err:
        power.estimate_effects(data, source="pilot")
    assert "fewer than 2 analysed" in str(err.value)
