"""Meaning of every column of the report's tables: the report's own codebook.

Rendered as a glossary in report.html and available to the export's codebook writer,
so a CSV opened years later still says what ``r`` or ``n_net`` was.
"""

from __future__ import annotations

from collections.abc import Mapping

COLUMN_DOCS: Mapping[str, str] = {
    "trait": "CEA trait displayed by the robot (its perceived BFI score is the dependent "
             "variable in Tables 2-3)",
    "dependent": "perceived BFI trait used as dependent variable (Table 5)",
    "condition": "not_speaking | speaking (Table 2, 4, 5: the condition analysed)",
    "pole": "pole of the displayed trait, e.g. HE = high extraversion, LA = low agreeableness",
    "g1": "first group: the low pole (Tables 2, 5) or not_speaking (Table 3)",
    "g2": "second group: the high pole (Tables 2, 5) or speaking (Table 3)",
    "g1_mean": "mean of G1", "g1_median": "median of G1", "g1_sd": "SD of G1 (n - 1)",
    "g1_n": "sessions in G1",
    "g2_mean": "mean of G2", "g2_median": "median of G2", "g2_sd": "SD of G2 (n - 1)",
    "g2_n": "sessions in G2",
    "u": "Mann-Whitney U of G1 (R's W of wilcox.test(g1, g2))",
    "p": "two-sided p (rank tests: exact without ties and n < 50, else normal approximation "
         "with tie and continuity correction, as R; ANOVA: F test)",
    "r": "effect size |Z|/sqrt(N), Z of the tie-corrected normal approximation, N = n1 + n2",
    "rank_biserial": "rank-biserial correlation, > 0 when G2 tends to be rated higher",
    "p_holm": "p adjusted by Holm's method over all rows of the table",
    "wilcoxon_w": "paired Wilcoxon signed-rank: sum of positive ranks of G2 - G1 over "
                  "participants (R's V)",
    "wilcoxon_p": "two-sided p of the paired Wilcoxon test (zeros dropped, as R)",
    "wilcoxon_n": "participants with both a G1 and a G2 rating (pairs)",
    "wilcoxon_rbc": "matched-pairs rank-biserial correlation, > 0 when G2 tends to be higher",
    "wilcoxon_p_holm": "paired p adjusted by Holm's method over the table",
    "f": "F statistic of the one-way ANOVA across the combinations with the other traits",
    "df_between": "numerator degrees of freedom (combinations - 1)",
    "df_within": "denominator degrees of freedom (sessions - combinations)",
    "eta_sq": "eta squared, SS_between / SS_total",
    "scale": "BFI-10 scale", "items": "item ids of the scale (reverse-keyed items flipped)",
    "n_items": "number of items", "n": "sessions with every item answered (reliability) or "
                                       "raw occurrences of the code (Table 6)",
    "alpha": "Cronbach's alpha", "alpha_ci_low": "Feldt 95% CI, lower bound",
    "alpha_ci_high": "Feldt 95% CI, upper bound",
    "inter_item_r": "Pearson correlation of the two items (two-item scales)",
    "spearman_brown": "Spearman-Brown reliability 2r/(1 + r) (two-item scales)",
    "category": "codebook category of the code (e.g. Human feelings, Robot perception)",
    "code": "theme code", "opposite": "the code's opposite in the codebook",
    "n_opposite": "occurrences of the opposite code for the same pole and condition",
    "n_net": "n - n_opposite, floored at 0 (opposites cancel one for one)",
    "participants": "participants with at least one session",
    "sessions": "completed sessions", "excluded_sessions": "sessions excluded from analysis",
    "excluded_attention_check": "exclusions for a failed attention check",
    "excluded_speed_flag": "exclusions for answering too fast",
    "excluded_manual": "exclusions decided by the researcher",
    "analysed_participants": "participants with at least one analysed session",
    "analysed_sessions": "sessions entering the statistics",
    "pilot_sessions": "pilot sessions included (only with --include-pilot)",
    "pilot_left_out": "pilot sessions left out of the report",
    "dropouts_left_out": "sessions of participants who dropped out, left out of the report (completers only)",
}

# Printed heading of each column (report.html, report.pdf, the .tex tables); the CSVs keep the
# machine names above. A column of the form ``<group>_<stat>`` (``g1_mean``, ``wilcoxon_p``) is
# printed as ``<stat>``'s heading under its group's spanning heading (COLUMN_GROUPS).
COLUMN_HEADINGS: Mapping[str, str] = {
    "trait": "Trait", "dependent": "Dependent variable", "condition": "Condition",
    "pole": "Pole", "g1": "G1", "g2": "G2", "groups": "G1\u00a0–\u00a0G2",  # no-break spaces: one line
    "mean": "Mean", "median": "Median", "sd": "SD", "n": "N",
    "u": "U", "p": "p", "r": "r", "rank_biserial": "Rank-biserial r", "p_holm": "p\u00a0(Holm)",
    "w": "W", "rbc": "Rank-biserial r",
    "f": "F", "df_between": "df (between)", "df_within": "df (within)", "eta_sq": "η²",
    "scale": "Scale", "items": "Items", "n_items": "Items (n)", "alpha": "Cronbach's α",
    "alpha_ci_low": "α 95% CI low", "alpha_ci_high": "α 95% CI high",
    "inter_item_r": "Inter-item r", "spearman_brown": "Spearman–Brown",
    "category": "Category", "code": "Code", "opposite": "Opposite code",
    "n_opposite": "N (opposite)", "n_net": "N (net)",
    "participants": "Participants", "sessions": "Sessions",
    "excluded_sessions": "Excluded sessions", "excluded_attention_check": "Excluded: attention check",
    "excluded_speed_flag": "Excluded: too fast", "excluded_manual": "Excluded: by researcher",
    "analysed_participants": "Analysed participants", "analysed_sessions": "Analysed sessions",
    "pilot_sessions": "Pilot sessions", "pilot_left_out": "Pilot sessions left out",
    "dropouts_left_out": "Dropout sessions left out",
}
# Column-name prefix -> spanning heading over the columns that share it (the paper's
# "G1: Mean, Median, SD, N").
COLUMN_GROUPS: Mapping[str, str] = {
    "g1_": "G1", "g2_": "G2", "wilcoxon_": "Paired Wilcoxon signed-rank",
}


def heading(column: str) -> str:
    """The printed heading of a column: COLUMN_HEADINGS, else the name made readable
    ("mean_rating_diff" -> "Mean rating diff") so a newly added column never prints raw."""
    known = COLUMN_HEADINGS.get(column)
    if known is not None:
        return known
    words = column.replace("_", " ").strip()
    return words[:1].upper() + words[1:]


def split_group(column: str) -> tuple[str, str]:
    """(spanning heading, own heading) of a column; the spanning heading is "" if it has none."""
    for prefix, group in COLUMN_GROUPS.items():
        if column.startswith(prefix) and len(column) > len(prefix):
            return group, heading(column[len(prefix):])
    return "", heading(column)
