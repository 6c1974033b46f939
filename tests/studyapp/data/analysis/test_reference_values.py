"""The statistics wrappers reproduce published reference values (mostly R's own examples).

Each reference names its source so a reviewer can re-run it in R.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pingouin as pg
import pytest

from studyapp.data.analysis import stats

# R datasets::mtcars, columns mpg and am (0 = automatic, 1 = manual), rows in R's order.
MTCARS_MPG = [21.0, 21.0, 22.8, 21.4, 18.7, 18.1, 14.3, 24.4, 22.8, 19.2, 17.8, 16.4, 17.3,
              15.2, 10.4, 10.4, 14.7, 32.4, 30.4, 33.9, 21.5, 15.5, 15.2, 13.3, 19.2, 27.3,
              26.0, 30.4, 15.8, 19.7, 15.0, 21.4]
MTCARS_AM = [1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 1, 1,
             1, 1, 1, 1, 1]


def _mtcars() -> tuple[list[float], list[float]]:
    auto = [m for m, a in zip(MTCARS_MPG, MTCARS_AM, strict=True) if a == 0]
    manual = [m for m, a in zip(MTCARS_MPG, MTCARS_AM, strict=True) if a == 1]
    return auto, manual


def test_mann_whitney_mtcars_matches_r():
    # R: wilcox.test(mpg ~ am, data = mtcars) -> W = 42, p-value = 0.001871
    # (ties: normal approximation with continuity correction).
    auto, manual = _mtcars()
    res = stats.mann_whitney(auto, manual)
    assert res["u"] == 42
    assert res["p"] == pytest.approx(0.001871, abs=5e-7)
    # Effect sizes, computed by their textbook definitions.
    assert res["rank_biserial"] == pytest.approx(1 - 2 * 42 / (19 * 13))
    values = np.array(auto + manual)
    _, counts = np.unique(values, return_counts=True)
    n1, n2, n = 19, 13, 32
    var = n1 * n2 / 12 * ((n + 1) - (counts**3 - counts).sum() / (n * (n - 1)))
    z = (42 - n1 * n2 / 2) / math.sqrt(var)
    assert res["r"] == pytest.approx(abs(z) / math.sqrt(n), rel=1e-9)


def test_mann_whitney_exact_hollander_wolfe_matches_r():
    # R ?wilcox.test, "Two-sample test. Hollander & Wolfe (1973), 69f." (chorioamnion
    # permeability): wilcox.test(x, y, alternative = "g") -> W = 35, p-value = 0.1272;
    # the exact null distribution is symmetric, so two-sided p = 2 * 0.1272 = 0.2544.
    x = [0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46]
    y = [1.15, 0.88, 0.90, 0.74, 1.21]
    res = stats.mann_whitney(x, y)
    assert res["u"] == 35
    assert res["p"] == pytest.approx(0.2544, abs=1e-4)


def test_wilcoxon_signed_rank_hollander_wolfe_matches_r():
    # R ?wilcox.test, "One-sample test. Hollander & Wolfe (1973), 29f." (Hamilton depression
    # scale, first visit x vs second visit y):
    # wilcox.test(x, y, paired = TRUE, alternative = "greater") -> V = 40, p-value = 0.01953
    # two-sided: p-value = 0.03906 (exact, n = 9, no ties).
    x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30]
    y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29]
    res = stats.wilcoxon_paired(y, x)  # g1 = second visit, g2 = first visit: V of x - y
    assert res["w"] == 40
    assert res["p"] == pytest.approx(0.03906, abs=1e-5)
    assert res["n"] == 9
    assert res["rbc"] == pytest.approx((40 - 5) / 45)  # matched-pairs rank-biserial


def test_one_way_anova_plantgrowth_matches_r():
    # R: summary(aov(weight ~ group, data = PlantGrowth))
    #   group 2 3.766 1.8832 4.846 0.0159; Residuals 27 10.492 0.3886
    # (printed e.g. in rstudio-pubs-static.s3.amazonaws.com/174031_1f6a0e206f234256b171fc2e384c8768)
    ctrl = [4.17, 5.58, 5.18, 6.11, 4.50, 4.61, 5.17, 4.53, 5.33, 5.14]
    trt1 = [4.81, 4.17, 4.41, 3.59, 5.87, 3.83, 6.03, 4.89, 4.32, 4.69]
    trt2 = [6.31, 5.12, 5.54, 5.50, 5.37, 5.29, 4.92, 6.15, 5.80, 5.26]
    frame = pd.DataFrame({"weight": ctrl + trt1 + trt2,
                          "group": ["ctrl"] * 10 + ["trt1"] * 10 + ["trt2"] * 10})
    res = stats.one_way_anova(frame, "weight", "group")
    assert res["f"] == pytest.approx(4.846, abs=5e-4)
    assert res["p"] == pytest.approx(0.0159, abs=5e-5)
    assert (res["df_between"], res["df_within"]) == (2, 27)
    assert res["eta_sq"] == pytest.approx(3.76634 / (3.76634 + 10.49209), abs=1e-4)


def test_cronbach_alpha_matches_psych():
    # pingouin's documented example, checked there against R psych::alpha(data,
    # use = "complete.obs"): 0.8016949152542373 on the bundled "cronbach_wide_missing".
    data = pg.read_dataset("cronbach_wide_missing")
    alpha, low, high = stats.cronbach_alpha(data)
    assert alpha == pytest.approx(0.8016949152542373, abs=1e-9)
    assert low < alpha < high


def test_cronbach_alpha_agrees_with_its_definition():
    rng = np.random.default_rng(3)
    latent = rng.normal(size=200)
    items = pd.DataFrame({f"i{k}": latent + rng.normal(scale=0.8, size=200) for k in range(4)})
    k = items.shape[1]
    expected = k / (k - 1) * (1 - items.var(ddof=1).sum() / items.sum(axis=1).var(ddof=1))
    assert stats.cronbach_alpha(items)[0] == pytest.approx(expected, rel=1e-12)


def test_spearman_brown_is_two_r_over_one_plus_r():
    rng = np.random.default_rng(5)
    latent = rng.normal(size=150)
    items = pd.DataFrame({"a": latent + rng.normal(size=150),
                          "b": 2 * latent + rng.normal(size=150) + 1})
    r = np.corrcoef(items["a"], items["b"])[0, 1]
    assert stats.pearson_r(items["a"], items["b"]) == pytest.approx(r)
    assert stats.spearman_brown(items) == pytest.approx(2 * r / (1 + r), rel=1e-10)


def test_holm_by_hand_and_nan_passthrough():
    # Holm (1979): sorted p_(i) * (m - i + 1), made monotone, capped at 1.
    p = [0.01, 0.04, 0.03, 0.005, float("nan")]
    out = stats.holm(p)
    assert out[:4] == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert math.isnan(out[4])


def test_small_or_degenerate_groups_give_nan_not_errors():
    assert math.isnan(stats.mann_whitney([], [1, 2])["p"])
    same = stats.wilcoxon_paired([3, 3, 3], [3, 3, 3])
    assert math.isnan(same["p"]) and same["n"] == 3
    one = pd.DataFrame({"v": [1.0, 2.0], "g": ["a", "a"]})
    assert math.isnan(stats.one_way_anova(one, "v", "g")["f"])
    assert math.isnan(stats.describe([2.0])["sd"])
