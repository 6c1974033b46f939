"""data.sav's dictionary as SPSS users expect it: one row per session, measurement levels, value
labels, declared missing values and variable labels from the codebook.

Why a module of its own: SPSS (and PSPP) treat a variable by its *measure* — a trait score read
as nominal cannot enter a t test or a descriptives table without recoding — and by its declared
missing values. Those rules are the SPSS dictionary, decided here once from the codebook's types:
scores, weights and durations *scale*; Likert items and the session position *ordinal*, items with
their answer labels; codes, flags and text *nominal*. Missing numbers are written as
:data:`MISSING_CODE` and declared user-missing, so SPSS shows *why* a cell is empty.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import pandas as pd

from questionnaires.instruments import InstrumentError, get_instrument
from studyapp.data.export import codebook

MISSING_CODE = -9
MISSING_LABEL = "missing (not answered / not applicable)"
BOOL_LABELS: Mapping[float, str] = {0: "no", 1: "yes"}
FLAGS: tuple[str, ...] = ("pilot", "attention_ok", "excluded", "speed_flag", "dropped_out")
MEASURE_OF_TYPE: Mapping[str, str] = {"float": "scale", "integer": "ordinal", "boolean": "nominal",
                                      "string": "nominal"}
CONDITION_CODE, SESSION_S, QUESTIONNAIRE_S, _ITEMS = codebook.SAV_COLUMNS
DURATIONS: tuple[str, ...] = (SESSION_S.name, QUESTIONNAIRE_S.name)
SESSION_KEY = ["participant", "session_index"]


@dataclass
class SpssFile:
    """A frame plus the dictionary pyreadstat writes beside it."""

    frame: pd.DataFrame
    labels: dict[str, str] = field(default_factory=dict)
    value_labels: dict[str, dict[float, str]] = field(default_factory=dict)
    measure: dict[str, str] = field(default_factory=dict)
    missing: dict[str, list[float]] = field(default_factory=dict)
    formats: dict[str, str] = field(default_factory=dict)


def _item_labels(item_id: str, instrument: str) -> tuple[str, dict[float, str]]:
    """The item's wording (its variable label) and its answer labels (its value labels)."""
    try:
        inst = get_instrument(instrument)
    except InstrumentError:
        return item_id, {}
    item = next((i for i in inst.items if i.id == item_id), None)
    points = inst.point_labels.get("en", ())
    labels = {float(inst.low + k): text for k, text in enumerate(points)}
    if item is not None and item.kind == "differential":
        labels = {float(inst.low): item.left.get("en", ""), float(inst.high): item.right.get("en", "")}
    wording = item.wording("en") if item is not None else ""
    return (f"{item_id}: {wording}" if wording else item_id)[:250], labels


def _items_wide(responses: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, str]]:
    """Answers one column per item (published order within each instrument), and each item's
    instrument; the time spent on them per session as questionnaire_s."""
    if responses.empty:
        return pd.DataFrame(columns=[*SESSION_KEY, QUESTIONNAIRE_S.name]), {}
    values = responses.pivot_table(index=SESSION_KEY, columns="item", values="value", aggfunc="last")
    instrument_of = dict(zip(responses["item"], responses["instrument"], strict=True))
    values = values[sorted(values.columns, key=lambda i: (instrument_of[i], _natural_key(i)))]
    ms = responses["ms_on_item"] if "ms_on_item" in responses else pd.Series(float("nan"), responses.index)
    seconds = pd.to_numeric(ms, errors="coerce").groupby(
        [responses["participant"], responses["session_index"]]).sum(min_count=1) / 1000.0
    values[QUESTIONNAIRE_S.name] = seconds.reindex(values.index)
    return values.reset_index(), instrument_of


def _natural_key(item: str) -> tuple[str, int, str]:
    """bfi10_2 before bfi10_10; the attention item last."""
    stem, _, tail = item.rpartition("_")
    return (stem, int(tail), "") if tail.isdigit() else (item, 10**6, tail)


def _durations(sessions: pd.DataFrame) -> pd.DataFrame:
    started = pd.to_datetime(sessions["started_at"].replace("", None), utc=True, errors="coerce")
    ended = pd.to_datetime(sessions["ended_at"].replace("", None), utc=True, errors="coerce")
    out = sessions[SESSION_KEY].copy()
    out[SESSION_S.name] = (ended - started).dt.total_seconds()
    return out


def _keyed(frame: pd.DataFrame) -> pd.DataFrame:
    """A copy whose session_index is a number, so the three files join on (participant, index)."""
    out = frame.copy()
    out["session_index"] = pd.to_numeric(out["session_index"], errors="coerce")
    return out


def _behaviour_columns(behaviour: pd.DataFrame | None) -> tuple[pd.DataFrame | None, list[codebook.Column]]:
    """Each session's behaviour measures (the manipulation check) that scores_wide does not carry."""
    if behaviour is None:
        return None, []
    extra = [c for c in codebook.FILES["behaviour.csv"]
             if c.name not in codebook.columns("scores_wide.csv") and c.name in behaviour]
    behaviour = _keyed(behaviour)[SESSION_KEY + [c.name for c in extra]]
    for col in extra:
        if col.type in ("float", "integer"):
            behaviour[col.name] = pd.to_numeric(behaviour[col.name].replace("", None), errors="coerce")
    return behaviour, extra


def spss_file(scores: pd.DataFrame, responses: pd.DataFrame, sessions: pd.DataFrame,
              behaviour: pd.DataFrame | None = None) -> SpssFile:
    """data.sav of the exported sessions (scores_wide rows, in order) and its dictionary; with
    ``behaviour``, each session's behaviour measures beside its ratings."""
    scores, responses, sessions = (_keyed(f) for f in (scores, responses, sessions))
    behaviour, behaviour_cols = _behaviour_columns(behaviour)
    cols = [c for c in codebook.FILES["scores_wide.csv"] if c.name in scores]
    responses["value"] = pd.to_numeric(responses["value"].replace("", None), errors="coerce")
    frame = scores
    for name in (f for f in FLAGS if f in frame):
        frame[name] = frame[name].map({"True": 1, "False": 0, True: 1, False: 0, "": None}).astype("float64")
    for col in cols:
        if col.type in ("float", "integer"):
            frame[col.name] = pd.to_numeric(frame[col.name].replace("", None), errors="coerce")
    conditions = sorted(frame["condition"].unique()) if len(frame) else []
    frame[CONDITION_CODE.name] = frame["condition"].map({c: i + 1 for i, c in enumerate(conditions)})
    frame = frame.merge(_durations(sessions), on=SESSION_KEY, how="left")
    items, instrument_of = _items_wide(responses)
    frame = frame.merge(items, on=SESSION_KEY, how="left")
    if behaviour is not None:
        frame = frame.merge(behaviour, on=SESSION_KEY, how="left")
        for col in behaviour_cols:
            if col.type == "string":
                frame[col.name] = frame[col.name].fillna("").astype(str)
    out = SpssFile(frame=frame)
    for col in (*cols, CONDITION_CODE, SESSION_S, QUESTIONNAIRE_S, *behaviour_cols):
        out.labels[col.name] = col.meaning[:250]
        out.measure[col.name] = MEASURE_OF_TYPE.get(col.type, "nominal")
    out.measure[CONDITION_CODE.name] = "nominal"  # a code for a category, not a quantity
    for name in (f for f in FLAGS if f in frame):
        out.value_labels[name] = dict(BOOL_LABELS)
    out.value_labels[CONDITION_CODE.name] = {float(i + 1): c for i, c in enumerate(conditions)}
    for item, instrument in instrument_of.items():
        out.labels[item], labels = _item_labels(item, instrument)
        out.value_labels[item] = labels
        out.measure[item] = "ordinal"
    for name in frame.columns:
        if pd.api.types.is_numeric_dtype(frame[name]):
            # whole numbers (positions, flags, codes, answers) print without decimals
            out.formats[name] = "F8.2" if out.measure.get(name) == "scale" else "F8.0"
            frame[name] = frame[name].astype("float64").fillna(MISSING_CODE)
            out.missing[name] = [float(MISSING_CODE)]
            if name in instrument_of:
                out.value_labels[name][float(MISSING_CODE)] = MISSING_LABEL
    return out
