"""Table 6: coded themes per pole and condition, opposites cancelled as the paper did.

Paper §5.2: themes were counted for each pole; "to minimize the effect of trait
combinations, we have eliminated opposite concepts, counting only the remaining ones
(e.g., eliminating 'distracted' and 'accurate')", and concepts appearing at least five
times were reported. Here, within one pole and condition, a code and its opposite cancel
one for one: the net count of a code is max(0, n(code) − n(opposite)). A code counts
once per session (an answer that says "slow" twice is one occurrence).
"""

from __future__ import annotations

import pandas as pd

from studyapp.data.analysis.poles import POLE_ORDER, TRAIT_SCORE, pole_column, pole_trait
from studyapp.data.analysis.schema import SESSION_KEY, SchemaError, ordered_conditions

TABLE6_COLUMNS: tuple[str, ...] = (
    "trait", "condition", "pole", "category", "code", "n", "opposite", "n_opposite", "n_net",
)
CONFLICTING_OPPOSITES = "code {code!r} has more than one opposite: {opposites}"


def opposite_map(codes: pd.DataFrame) -> dict[str, str]:
    """Symmetric code → opposite mapping from the codebook column; conflicts are errors."""
    pairs: dict[str, set[str]] = {}
    for code, opp in codes[["code", "opposite"]].drop_duplicates().itertuples(index=False):
        opp_text = "" if pd.isna(opp) else str(opp).strip()
        if not opp_text:
            continue
        pairs.setdefault(str(code), set()).add(opp_text)
        pairs.setdefault(opp_text, set()).add(str(code))
    for code, opps in pairs.items():
        if len(opps) > 1:
            raise SchemaError(CONFLICTING_OPPOSITES.format(code=code, opposites=sorted(opps)))
    return {code: next(iter(opps)) for code, opps in pairs.items()}


def cancel_opposites(counts: dict[str, int], opposites: dict[str, str]) -> dict[str, int]:
    """Net counts after cancelling each code against its opposite one for one."""
    return {
        code: max(0, n - counts.get(opposites.get(code, ""), 0)) for code, n in counts.items()
    }


def table6_themes(
    frame: pd.DataFrame, codes: pd.DataFrame | None, *, min_count: int = 5
) -> pd.DataFrame:
    """Themes with a net count ≥ ``min_count`` per (trait, condition, pole)."""
    if codes is None or codes.empty:
        return pd.DataFrame(columns=list(TABLE6_COLUMNS))
    opposites = opposite_map(codes)
    merged, category = _codes_with_poles(frame, codes)
    rows = []
    for pole in POLE_ORDER:
        trait = pole_trait(pole)
        for condition in ordered_conditions(frame["condition"]):
            part = merged[(merged["condition"] == condition)
                          & (merged[pole_column(trait)] == pole)]
            counts = part["code"].value_counts().to_dict()
            net = cancel_opposites(counts, opposites)
            for code, n_net in net.items():
                if n_net < min_count:
                    continue
                opp = opposites.get(code, "")
                rows.append({
                    "trait": TRAIT_SCORE[trait], "condition": condition, "pole": pole,
                    "category": category.get(code, ""), "code": code, "n": counts[code],
                    "opposite": opp, "n_opposite": counts.get(opp, 0), "n_net": n_net,
                })
    table = pd.DataFrame(rows, columns=list(TABLE6_COLUMNS))
    if table.empty:
        return table
    return _paper_order(table, frame)


def _codes_with_poles(
    frame: pd.DataFrame, codes: pd.DataFrame
) -> tuple[pd.DataFrame, dict[str, str]]:
    """Codes (once per session) joined to their session's condition and poles, plus each code's
    category. Keys are cast to the sessions' types first, because codes often come from a CSV
    where participant ids and session indices were read with other dtypes."""
    coded = codes.copy()
    coded["code"] = coded["code"].astype(str)
    if "category" not in coded:
        coded["category"] = ""
    cat = coded["category"].astype(object)
    coded["category"] = cat.where(cat.notna(), "").astype(str)
    category = coded.drop_duplicates("code").set_index("code")["category"].to_dict()
    coded = coded.drop_duplicates([*SESSION_KEY, "code"])
    key = list(SESSION_KEY)
    sessions = frame[key + ["condition"] + [pole_column(t) for t in ("C", "E", "A")]]
    coded["session_index"] = coded["session_index"].astype(sessions["session_index"].dtype)
    coded["participant"] = coded["participant"].astype(str)
    sessions = sessions.assign(participant=sessions["participant"].astype(str))
    return coded.merge(sessions, on=key, how="inner"), category


def _paper_order(table: pd.DataFrame, frame: pd.DataFrame) -> pd.DataFrame:
    """Rows in the paper's order: trait, condition, pole, category, then the most frequent code
    first (ties by name, so the table is deterministic)."""
    order = {p: i for i, p in enumerate(POLE_ORDER)}
    table["_o"] = table["pole"].map(order)
    table["_t"] = table["_o"] // 2
    table["_c"] = table["condition"].map(
        {c: i for i, c in enumerate(ordered_conditions(frame["condition"]))}
    )
    table = table.sort_values(["_t", "_c", "_o", "category", "n_net", "code"],
                              ascending=[True, True, True, True, False, True])
    return table.drop(columns=["_t", "_o", "_c"]).reset_index(drop=True)
