"""Thin, typed wrappers over scipy / pingouin / statsmodels: the only place tests are run.

Each wrapper fixes one convention (documented below) so every table uses the same one,
and returns NaN instead of raising when a group is too small, because a half-filled
pilot must still produce a report.

Conventions
-----------
* Exact or approximate p follows R's ``wilcox.test`` rule, not scipy's "auto" (which
  switches to slow permutation tests for small tied samples): exact when there are no
  ties (and no zero differences) and n < 50, else the normal approximation with tie and
  continuity correction. So every p here is the one R prints.
* Mann–Whitney U: ``u`` is U of G1 (R's ``W`` of ``wilcox.test(g1, g2)``); p two-sided.
* ``r = |Z| / sqrt(N)`` (Rosenthal; Fritz, Morris & Richler 2012) with Z of the
  tie-corrected normal approximation without continuity correction, N = n1 + n2.
* ``rank_biserial`` (Wendt 1972, via pingouin) is positive when G2 tends to be higher.
* Wilcoxon signed-rank on pairs (g1_i, g2_i): ``w`` is R's ``V`` of
  ``wilcox.test(g2, g1, paired=TRUE)`` (sum of positive ranks of g2 − g1), p two-sided,
  zero differences dropped and, in the normal approximation, continuity correction (both
  R's defaults); ``rbc`` is the matched-pairs
  rank-biserial correlation (pingouin), positive when G2 tends to be higher.
* One-way ANOVA via pingouin; for one factor eta² equals partial eta².
"""

from __future__ import annotations

import gc
import warnings
from collections.abc import Sequence

import numpy as np
import pandas as pd
import pingouin as pg
from scipy import stats as sps
from statsmodels.stats.multitest import multipletests

NAN = float("nan")


def _clean(values: Sequence[float] | np.ndarray | pd.Series) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    return arr[~np.isnan(arr)]


R_EXACT_LIMIT = 50


def _has_ties(values: np.ndarray) -> bool:
    return np.unique(values).size < values.size


def describe(values: Sequence[float] | np.ndarray | pd.Series) -> dict[str, float]:
    """Mean, median, SD (n − 1) and n — the paper's "Mean, Median, STD, N"."""
    x = _clean(values)
    n = x.size
    return {
        "mean": float(np.mean(x)) if n else NAN,
        "median": float(np.median(x)) if n else NAN,
        "sd": float(np.std(x, ddof=1)) if n > 1 else NAN,
        "n": float(n),
    }


def mann_whitney(
    g1: Sequence[float] | np.ndarray | pd.Series, g2: Sequence[float] | np.ndarray | pd.Series
) -> dict[str, float]:
    """Two-sided Mann–Whitney U with r and rank-biserial (see module conventions)."""
    x, y = _clean(g1), _clean(g2)
    if x.size == 0 or y.size == 0:
        return {"u": NAN, "p": NAN, "r": NAN, "rank_biserial": NAN}
    exact = (x.size < R_EXACT_LIMIT and y.size < R_EXACT_LIMIT
             and not _has_ties(np.concatenate([x, y])))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        res = pg.mwu(x, y, alternative="two-sided", method="exact" if exact else "asymptotic",
                     use_continuity=True)
        approx = sps.mannwhitneyu(
            x, y, alternative="two-sided", method="asymptotic", use_continuity=False
        )
    p_approx = float(approx.pvalue)
    z = float(sps.norm.isf(p_approx / 2.0)) if np.isfinite(p_approx) else NAN
    return {
        "u": float(res["U_val"].iloc[0]),
        "p": float(res["p_val"].iloc[0]),
        "r": abs(z) / np.sqrt(x.size + y.size),
        "rank_biserial": -float(res["RBC"].iloc[0]),
    }


def wilcoxon_paired(
    g1: Sequence[float] | np.ndarray | pd.Series, g2: Sequence[float] | np.ndarray | pd.Series
) -> dict[str, float]:
    """Two-sided Wilcoxon signed-rank on complete pairs; NaN when no pair differs."""
    a = np.asarray(g1, dtype=float)
    b = np.asarray(g2, dtype=float)
    keep = ~(np.isnan(a) | np.isnan(b))
    a, b = a[keep], b[keep]
    out = {"w": NAN, "p": NAN, "n": float(a.size), "rbc": NAN}
    if a.size == 0 or np.all(a == b):
        return out
    d = b - a
    exact = d.size < R_EXACT_LIMIT and not (np.any(d == 0) or _has_ties(np.abs(d)))
    method = "exact" if exact else "approx"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        two = pg.wilcoxon(b, a, alternative="two-sided", method=method, correction=True)
        v = sps.wilcoxon(b, a, alternative="greater", method=method).statistic
    out.update(w=float(v), p=float(two["p_val"].iloc[0]), rbc=float(two["RBC"].iloc[0]))
    return out


def one_way_anova(frame: pd.DataFrame, dv: str, between: str) -> dict[str, float]:
    """One-way between-groups ANOVA of ``dv`` across the levels of ``between``."""
    data = frame[[dv, between]].dropna()
    sizes = data.groupby(between)[dv].size()
    if (sizes > 0).sum() < 2 or len(data) <= (sizes > 0).sum():
        return {"f": NAN, "df_between": NAN, "df_within": NAN, "p": NAN, "eta_sq": NAN}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pingouin's own pandas deprecations, not ours
        aov = pg.anova(data=data, dv=dv, between=between, detailed=False, effsize="np2")
    row = aov.iloc[0]
    return {
        "f": float(row["F"]),
        "df_between": float(row["ddof1"]),
        "df_within": float(row["ddof2"]),
        "p": float(row["p_unc"]),
        "eta_sq": float(row["np2"]),
    }


def holm(pvalues: Sequence[float] | np.ndarray | pd.Series) -> np.ndarray:
    """Holm-adjusted p values over one family; NaNs stay NaN and do not count."""
    p = np.asarray(pvalues, dtype=float)
    out = np.full(p.shape, NAN)
    ok = ~np.isnan(p)
    if ok.any():
        # statsmodels' Holm branch calls gc.collect(); with pandas/matplotlib loaded a full
        # collection costs ~50 ms. Freezing the heap first makes it scan only new objects.
        gc.freeze()
        try:
            out[ok] = multipletests(p[ok], method="holm")[1]
        finally:
            gc.unfreeze()
    return out


def cronbach_alpha(items: pd.DataFrame) -> tuple[float, float, float]:
    """Cronbach's alpha with Feldt 95 % CI (pingouin), listwise complete sessions."""
    data = items.dropna()
    if len(data) < 2 or data.shape[1] < 2:
        return NAN, NAN, NAN
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        alpha, ci = pg.cronbach_alpha(data=data, nan_policy="listwise")
    return float(alpha), float(ci[0]), float(ci[1])


def pearson_r(x: Sequence[float] | np.ndarray, y: Sequence[float] | np.ndarray) -> float:
    """Pearson correlation (scipy); NaN when a variable is constant or too short."""
    a, b = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if a.size < 3 or np.std(a) == 0 or np.std(b) == 0:
        return NAN
    return float(sps.pearsonr(a, b).statistic)


def spearman_brown(items: pd.DataFrame) -> float:
    """Spearman–Brown reliability of a two-item scale, 2r/(1 + r).

    Computed as standardized alpha (pingouin's alpha of z-scored items), which equals
    the Spearman–Brown coefficient for two items and the recommended figure for them.
    """
    data = items.dropna()
    if len(data) < 3 or (data.std(ddof=1) == 0).any():
        return NAN
    z = data.apply(lambda col: sps.zscore(col, ddof=1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        alpha, _ = pg.cronbach_alpha(data=z, nan_policy="listwise")
    return float(alpha)
