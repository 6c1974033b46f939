"""The paper's Tables 2–5 (plus Holm, effect sizes and the paired test), pure pandas.

Input is the frame of analysed sessions (``sample.analysed``); each function returns a
DataFrame whose columns are exactly the module constants, so CSV headers never drift.
Holm's family is the whole table, the set of tests a reader scans together.
"""

from __future__ import annotations

import pandas as pd

from studyapp.data.analysis import stats
from studyapp.data.analysis.poles import (
    POLE_ORDER,
    TRAIT_SCORE,
    TRAITS,
    combination_column,
    low_high,
    pole_column,
    pole_trait,
)
from studyapp.data.analysis.schema import SCORE_COLUMNS, ordered_conditions

Row = dict[str, object]  # one table row before it becomes a DataFrame

DESCRIPTIVE_COLUMNS: tuple[str, ...] = tuple(
    f"{g}_{s}" for g in ("g1", "g2") for s in ("mean", "median", "sd", "n")
)
TEST_COLUMNS: tuple[str, ...] = ("u", "p", "r", "rank_biserial", "p_holm")
WILCOXON_COLUMNS: tuple[str, ...] = (
    "wilcoxon_w",
    "wilcoxon_p",
    "wilcoxon_n",
    "wilcoxon_rbc",
    "wilcoxon_p_holm",
)
TABLE2_COLUMNS: tuple[str, ...] = (
    "trait", "condition", "g1", "g2", *DESCRIPTIVE_COLUMNS, *TEST_COLUMNS, *WILCOXON_COLUMNS,
)
TABLE3_COLUMNS: tuple[str, ...] = ("trait", "pole", "g1", "g2", *DESCRIPTIVE_COLUMNS,
                                   *TEST_COLUMNS)
TABLE4_COLUMNS: tuple[str, ...] = (
    "pole", "condition", "f", "df_between", "df_within", "p", "eta_sq",
)
TABLE5_COLUMNS: tuple[str, ...] = (
    "trait", "dependent", "condition", "g1", "g2", *DESCRIPTIVE_COLUMNS, *TEST_COLUMNS,
    *WILCOXON_COLUMNS,
)
PAIRED_TEST_NOTE = (
    "Every participant rated both poles of each trait (in different sessions), so the two "
    "Mann-Whitney groups are not independent. The Wilcoxon signed-rank test on each "
    "participant's two ratings respects that pairing and removes between-participant "
    "differences in how the scale is used; prefer it whenever most participants contribute "
    "both ratings (as in the paper's design). The Mann-Whitney U is kept for comparability "
    "with the paper and is the fallback when many pairs are broken by exclusions."
)


def compare(g1: pd.Series, g2: pd.Series) -> Row:
    """Each group described (g1_*, g2_*) and the Mann-Whitney U between them: one row of a contrast."""
    row: Row = {}
    for name, values in (("g1", g1), ("g2", g2)):
        for key, value in stats.describe(values).items():
            row[f"{name}_{key}"] = value
    row.update(stats.mann_whitney(g1, g2))
    return row


def _paired_means(frame: pd.DataFrame, pole_col: str, low: str, high: str,
                  dvs: list[str]) -> pd.DataFrame:
    """Each participant's mean rating of every dv under the low and the high pole."""
    sub = frame[frame[pole_col].isin((low, high))]
    return sub.groupby(["participant", pole_col])[dvs].mean().unstack(pole_col)


def _paired(means: pd.DataFrame, dv: str, low: str, high: str) -> Row:
    """Wilcoxon signed-rank on the participants' (low, high) pair for one dv."""
    pair = means[dv].reindex(columns=[low, high]) if dv in means else pd.DataFrame(
        columns=[low, high], dtype=float)
    res = stats.wilcoxon_paired(pair[low], pair[high])
    return {f"wilcoxon_{k}": v for k, v in res.items()}


def _finish(rows: list[Row], columns: tuple[str, ...]) -> pd.DataFrame:
    table = pd.DataFrame(rows, columns=[c for c in columns if not c.endswith("p_holm")])
    if table.empty:
        return pd.DataFrame(columns=list(columns))
    table["p_holm"] = stats.holm(table["p"])
    if "wilcoxon_p" in table:
        table["wilcoxon_p_holm"] = stats.holm(table["wilcoxon_p"])
    for col in (c for c in columns if c.endswith("_n")):
        table[col] = table[col].astype(int)
    return table[list(columns)]


def _pole_rows(frame: pd.DataFrame, dependent: str | None) -> list[Row]:
    rows = []
    for trait in TRAITS:
        dvs = [TRAIT_SCORE[trait]] if dependent is None else [
            d for d in SCORE_COLUMNS if d != TRAIT_SCORE[trait]
        ]
        low, high = low_high(trait)
        col = pole_column(trait)
        for condition in ordered_conditions(frame["condition"]):
            part = frame[frame["condition"] == condition]
            lows, highs = part[part[col] == low], part[part[col] == high]
            means = _paired_means(part, col, low, high, dvs)
            for dv in dvs:
                row: Row = {"trait": TRAIT_SCORE[trait], "condition": condition,
                             "g1": low, "g2": high}
                if dependent is not None:
                    row["dependent"] = dv
                row.update(compare(lows[dv], highs[dv]))
                row.update(_paired(means, dv, low, high))
                rows.append(row)
    return rows


def table2_poles(frame: pd.DataFrame) -> pd.DataFrame:
    """Table 2: low vs high pole of each trait on the perceived trait, per condition."""
    return _finish(_pole_rows(frame, dependent=None), TABLE2_COLUMNS)


def table5_cross(frame: pd.DataFrame) -> pd.DataFrame:
    """Table 5: each trait's poles vs the perception of the *other* BFI traits."""
    return _finish(_pole_rows(frame, dependent="other"), TABLE5_COLUMNS)


def table3_conditions(frame: pd.DataFrame) -> pd.DataFrame:
    """Table 3: each pole, first vs second condition (Not-Speaking vs Speaking)."""
    conditions = ordered_conditions(frame["condition"])
    if len(conditions) < 2:
        return pd.DataFrame(columns=list(TABLE3_COLUMNS))
    c1, c2 = conditions[:2]
    rows = []
    for pole in POLE_ORDER:
        trait = pole_trait(pole)
        dv = TRAIT_SCORE[trait]
        part = frame[frame[pole_column(trait)] == pole]
        g1 = part.loc[part["condition"] == c1, dv]
        g2 = part.loc[part["condition"] == c2, dv]
        row: Row = {"trait": dv, "pole": pole, "g1": c1, "g2": c2}
        row.update(compare(g1, g2))
        rows.append(row)
    return _finish(rows, TABLE3_COLUMNS)


def table4_anova(frame: pd.DataFrame) -> pd.DataFrame:
    """Table 4: per pole and condition, ANOVA of its trait across the combinations."""
    rows = []
    for pole in POLE_ORDER:
        trait = pole_trait(pole)
        for condition in ordered_conditions(frame["condition"]):
            part = frame[(frame["condition"] == condition) & (frame[pole_column(trait)] == pole)]
            res = stats.one_way_anova(part, TRAIT_SCORE[trait], combination_column(trait))
            rows.append({"pole": pole, "condition": condition, **res})
    return pd.DataFrame(rows, columns=list(TABLE4_COLUMNS))
