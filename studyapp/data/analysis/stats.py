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
* Cohen's d via pingouin (pooled SD, n − 1), positive when G2 tends to be higher.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
import pandas as pd
import pingouin as pg
from scipy import stats as sps

NAN = float("nan")


def _clean(values: Sequence[float] | np.ndarray | pd.Series) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    return arr[~np.isnan(arr)]


R_EXACT_LIMIT = 50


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


def rank_rows(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Average ranks within each row, NaNs left out (they get NaN), per-row tie term and count.

    The tie term is sum(t^3 - t) over the groups of equal values, the quantity both rank
    tests' variance corrections need. One sort per call for all rows: the power analysis
    ranks thousands of simulated studies at once through this function.
    """
    v = np.atleast_2d(np.asarray(values, dtype=float))
    m, n = v.shape
    if n == 0:
        return np.full(v.shape, NAN), np.zeros(m), np.zeros(m)
    order = np.argsort(v, axis=1, kind="stable")  # NaNs last
    s = np.take_along_axis(v, order, axis=1)
    new = np.ones(s.shape, dtype=bool)
    new[:, 1:] = s[:, 1:] != s[:, :-1]  # NaN != NaN: every NaN is a group of one
    group = (np.cumsum(new, axis=1) - 1 + (np.arange(m) * n)[:, None]).ravel()
    counts = np.bincount(group, minlength=m * n)
    position = np.tile(np.arange(1, n + 1, dtype=float), m)
    mean_rank = np.bincount(group, weights=position, minlength=m * n)[group] / counts[group]
    ties = (counts[group].astype(float) ** 2 - 1.0).reshape(m, n).sum(axis=1)
    ranks = np.empty_like(s)
    np.put_along_axis(ranks, order, mean_rank.reshape(m, n), axis=1)
    missing = np.isnan(v)
    ranks[missing] = NAN
    return ranks, ties, (~missing).sum(axis=1).astype(float)


def mann_whitney_rows(x: np.ndarray, y: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`mann_whitney` on every row of two (rows × values) arrays; NaNs are left out."""
    x, y = np.atleast_2d(np.asarray(x, dtype=float)), np.atleast_2d(np.asarray(y, dtype=float))
    ranks, ties, _ = rank_rows(np.concatenate([x, y], axis=1))
    n1 = (~np.isnan(x)).sum(axis=1).astype(float)
    n2 = (~np.isnan(y)).sum(axis=1).astype(float)
    n = n1 + n2
    u1 = np.nansum(ranks[:, : x.shape[1]], axis=1) - n1 * (n1 + 1) / 2
    mu = n1 * n2 / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.sqrt(n1 * n2 / 12 * ((n + 1) - ties / (n * (n - 1))))
        big = np.maximum(u1, n1 * n2 - u1)
        p = np.clip(2 * sps.norm.sf((big - mu - 0.5) / s), 0, 1)  # R's continuity correction
        p_plain = np.clip(2 * sps.norm.sf((big - mu) / s), 0, 1)
        r = sps.norm.isf(p_plain / 2) / np.sqrt(n)
        rank_biserial = 1 - 2 * u1 / (n1 * n2)
    for i in np.flatnonzero((n1 < R_EXACT_LIMIT) & (n2 < R_EXACT_LIMIT) & (ties == 0) & (n1 > 0)
                            & (n2 > 0)):
        p[i] = sps.mannwhitneyu(_clean(x[i]), _clean(y[i]), alternative="two-sided",
                                method="exact").pvalue
    empty = (n1 == 0) | (n2 == 0)
    out = {"u": u1, "p": p, "r": r, "rank_biserial": rank_biserial}
    for values in out.values():
        values[empty] = NAN
    return out


def mann_whitney(
    g1: Sequence[float] | np.ndarray | pd.Series, g2: Sequence[float] | np.ndarray | pd.Series
) -> dict[str, float]:
    """Two-sided Mann–Whitney U with r and rank-biserial (see module conventions)."""
    res = mann_whitney_rows(_clean(g1)[None, :], _clean(g2)[None, :])
    return {key: float(values[0]) for key, values in res.items()}


def wilcoxon_paired_rows(g1: np.ndarray, g2: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`wilcoxon_paired` on every row of two aligned (rows × pairs) arrays."""
    a = np.atleast_2d(np.asarray(g1, dtype=float))
    b = np.atleast_2d(np.asarray(g2, dtype=float))
    complete = ~(np.isnan(a) | np.isnan(b))
    pairs = complete.sum(axis=1).astype(float)
    d = np.where(complete, b - a, NAN)
    d[d == 0] = NAN  # zero differences dropped, as R
    ranks, ties, count = rank_rows(np.abs(d))
    r_plus = np.nansum(np.where(d > 0, ranks, 0.0), axis=1)
    r_minus = np.nansum(np.where(d < 0, ranks, 0.0), axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        se = np.sqrt((count * (count + 1) * (2 * count + 1) - ties / 2) / 24)
        z = (r_plus - count * (count + 1) / 4) / se
        z = z - np.sign(z) * 0.5 / se  # R's continuity correction
        p = np.clip(2 * sps.norm.sf(np.abs(z)), 0, 1)
        rbc = (r_plus - r_minus) / (r_plus + r_minus)
    for i in np.flatnonzero((count < R_EXACT_LIMIT) & (ties == 0) & (count > 0)
                            & (count == pairs)):
        keep = complete[i]
        p[i] = sps.wilcoxon(b[i, keep], a[i, keep], alternative="two-sided",
                            method="exact").pvalue
    none = count == 0
    out = {"w": r_plus, "p": p, "n": pairs, "rbc": rbc}
    for key in ("w", "p", "rbc"):
        out[key][none] = NAN
    return out


def wilcoxon_paired(
    g1: Sequence[float] | np.ndarray | pd.Series, g2: Sequence[float] | np.ndarray | pd.Series
) -> dict[str, float]:
    """Two-sided Wilcoxon signed-rank on complete pairs; NaN when no pair differs."""
    res = wilcoxon_paired_rows(np.asarray(g1, dtype=float)[None, :],
                               np.asarray(g2, dtype=float)[None, :])
    return {key: float(values[0]) for key, values in res.items()}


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


def holm_rows(pvalues: np.ndarray) -> np.ndarray:
    """Holm-adjusted p values within each row (one family per row); NaNs stay NaN, do not count."""
    p = np.atleast_2d(np.asarray(pvalues, dtype=float))
    order = np.argsort(p, axis=1, kind="stable")  # NaNs last
    s = np.take_along_axis(p, order, axis=1)
    tests = (~np.isnan(p)).sum(axis=1, keepdims=True)
    adjusted = np.minimum(np.fmax.accumulate((tests - np.arange(p.shape[1])) * s, axis=1), 1.0)
    adjusted[np.isnan(s)] = NAN
    out = np.empty_like(adjusted)
    np.put_along_axis(out, order, adjusted, axis=1)
    return out


def holm(pvalues: Sequence[float] | np.ndarray | pd.Series) -> np.ndarray:
    """Holm-adjusted p values over one family; NaNs stay NaN and do not count."""
    return holm_rows(np.asarray(pvalues, dtype=float)[None, :])[0]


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


def cohens_d(g1: Sequence[float] | np.ndarray | pd.Series,
             g2: Sequence[float] | np.ndarray | pd.Series) -> float:
    """Cohen's d with the pooled SD (n − 1), positive when G2 is higher; NaN when it cannot be formed.

    Reported beside the rank-biserial correlation (which equals Cliff's delta) so a reader
    can compare behaviour differences with the parametric effect sizes of other studies.
    """
    a, b = _clean(g1), _clean(g2)
    if a.size < 2 or b.size < 2 or (np.var(a) == 0 and np.var(b) == 0):
        return NAN
    return float(pg.compute_effsize(b, a, paired=False, eftype="cohen"))
