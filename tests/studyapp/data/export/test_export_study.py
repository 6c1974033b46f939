"""Exports open in pandas and SPSS, agree with each other, and keep pilots/exclusions apart."""

from __future__ import annotations

import random

import pandas as pd
import pyreadstat
import pytest
from django.core.management import call_command
from django.utils import timezone

from questionnaires import services as q
from questionnaires.instruments import get_instrument
from studyapp.data.export import codebook
from studyapp.design import services
from studyapp.journey.sessions import session_start
from studyapp.live import lifecycle as live_services

pytestmark = pytest.mark.django_db


def _complete_session(participant, session, rng, *, attention=5):
    session_start(session=session)
    live_services.session_finish_game(session=session)
    bfi = get_instrument("bfi10")
    answers = [q.AnswerInput(item.id, attention if item.is_attention else rng.randint(1, 5), 1500)
               for item in bfi.items]
    q.response_submit(participant=participant, session=session, instrument="bfi10", answers=answers)
    q.response_submit(participant=participant, session=session, instrument="open_impression",
                      answers=[q.AnswerInput("open_impression", f"robot {participant.code} {session.index}", 900)])


@pytest.fixture
def collected(paper_study):
    rng = random.Random(3)
    people = [services.participant_enroll(study=paper_study) for _ in range(4)]
    people.append(services.participant_enroll(study=paper_study, pilot=True))
    for p in people:
        p.consent_at = timezone.now()
        p.save()
        for s in p.sessions.order_by("index"):
            _complete_session(p, s, rng, attention=3 if (p.code == "P002" and s.index == 2) else 5)
    return paper_study


def _read(out, name):
    return pd.read_csv(out / name, keep_default_na=False)


def test_files_columns_and_codebook(collected, tmp_path):
    call_command("export_study", "paper", "--out", str(tmp_path))
    book = _read(tmp_path, "codebook.csv")
    for name in ("participants.csv", "sessions.csv", "responses_long.csv", "scores_wide.csv", "events.csv",
                 "behaviour.csv"):
        frame = _read(tmp_path, name)
        assert list(frame.columns) == codebook.columns(name)
        documented = book[book.file == name]
        assert list(documented.column) == list(frame.columns)
        assert (documented.meaning.str.len() > 5).all()
    participants = _read(tmp_path, "participants.csv")
    assert list(participants.participant) == ["P001", "P002", "P003", "P004"]
    assert len(_read(tmp_path, "sessions.csv")) == 12


def test_exclusions_and_pilots_left_out_then_flagged(collected, tmp_path):
    call_command("export_study", "paper", "--out", str(tmp_path / "a"))
    wide = _read(tmp_path / "a", "scores_wide.csv")
    assert len(wide) == 11  # P002 session 2 failed the attention check
    assert not ((wide.participant == "P002") & (wide.session_index == 2)).any()
    call_command("export_study", "paper", "--out", str(tmp_path / "b"), "--include-pilot", "--include-excluded")
    wide = _read(tmp_path / "b", "scores_wide.csv")
    assert len(wide) == 15
    row = wide[(wide.participant == "P002") & (wide.session_index == 2)].iloc[0]
    assert row.excluded and row.exclusion_reason == "attention_check" and not row.attention_ok
    assert wide[wide.participant == "PILOT001"].pilot.all()
    assert not wide[wide.participant != "PILOT001"].pilot.any()


def test_scores_recomputed_from_long_equal_wide(collected, tmp_path):
    call_command("export_study", "paper", "--out", str(tmp_path))
    long = _read(tmp_path, "responses_long.csv")
    wide = _read(tmp_path, "scores_wide.csv").set_index(["participant", "session_index"])
    keys = {"extraversion": (("bfi10_1", True), ("bfi10_6", False)),
            "agreeableness": (("bfi10_2", False), ("bfi10_7", True)),
            "conscientiousness": (("bfi10_3", True), ("bfi10_8", False)),
            "emotional_stability": (("bfi10_4", False), ("bfi10_9", True)),
            "openness": (("bfi10_5", True), ("bfi10_10", False))}
    for (code, index), group in long.groupby(["participant", "session_index"]):
        values = dict(zip(group["item"], group["value"], strict=True))
        assert sorted(group.position) == list(range(1, 12))
        for trait, items in keys.items():
            expected = sum(6 - values[i] if rev else values[i] for i, rev in items) / 2
            assert wide.loc[(code, index), trait] == pytest.approx(expected)
    assert (wide.open_text.str.startswith("robot ")).all()


def test_spss_file_has_labels_and_matches_csv(collected, tmp_path):
    call_command("export_study", "paper", "--out", str(tmp_path))
    frame, meta = pyreadstat.read_sav(str(tmp_path / "data.sav"))
    wide = _read(tmp_path, "scores_wide.csv")
    assert len(frame) == len(wide)
    assert list(frame.extraversion) == pytest.approx(list(wide.extraversion))
    assert "Extraversion" in meta.column_names_to_labels["extraversion"]
    assert meta.variable_value_labels["excluded"] == {0.0: "no", 1.0: "yes"}
    assert set(meta.variable_value_labels["condition_code"].values()) == {"not_speaking", "speaking"}
    # the manipulation check beside the ratings (empty here: these sessions were never played)
    assert {"peak_speed", "straightness", "n_wrong_placements", "style_tags"} <= set(frame.columns)
    assert "end-effector speed" in meta.column_names_to_labels["peak_speed"]


def test_export_is_audited_and_unknown_study_fails(collected, tmp_path):
    from django.core.management import CommandError

    from studyapp.models import AuditEntry

    call_command("export_study", "paper", "--out", str(tmp_path))
    entry = AuditEntry.objects.filter(action="export").get()
    assert len(entry.data_hash) == 64 and entry.details["rows"]["scores_wide.csv"] == 11
    with pytest.raises(CommandError, match="no study"):
        call_command("export_study", "nope", "--out", str(tmp_path))


def test_panel_id_is_exported_apart_and_flagged_as_identifying(collected, tmp_path):
    from studyapp.models import Participant

    Participant.objects.filter(code="P001").update(panel_id="5f1a2b3c")
    call_command("export_study", "paper", "--out", str(tmp_path))
    participants = _read(tmp_path, "participants.csv")
    assert participants.set_index("participant").loc["P001", "panel_id"] == "5f1a2b3c"
    assert (participants[participants.participant != "P001"].panel_id == "").all()
    book = _read(tmp_path, "codebook.csv")
    meaning = book[(book.file == "participants.csv") & (book.column == "panel_id")].meaning.iloc[0]
    assert "IDENTIFIES A PERSON" in meaning


def test_spss_file_carries_each_sessions_behaviour_beside_its_ratings(tmp_path):
    from studyapp.data.export.writers import write_sav

    key = {"participant": "P001", "condition": "speaking", "session_index": 1, "personality": "HE+LA",
           "w_c": 0.0, "w_e": 1.0, "w_a": -1.0, "pilot": False}
    scores = {c: "" for c in codebook.columns("scores_wide.csv")} | key | {
        "excluded": False, "speed_flag": False, "attention_ok": True, "extraversion": 4.5}
    behaviour = {c: "" for c in codebook.columns("behaviour.csv")} | key | {
        "status": "completed", "embodiment": "pybullet", "pole_rule": "weighted", "n_actions": 12,
        "peak_speed": 0.31, "straightness": 1.19, "style_tags": "Rude:2"}
    pd.DataFrame([scores]).to_csv(tmp_path / "scores_wide.csv", index=False)
    pd.DataFrame([behaviour]).to_csv(tmp_path / "behaviour.csv", index=False)
    for name in ("responses_long.csv", "sessions.csv"):
        pd.DataFrame(columns=codebook.columns(name)).to_csv(tmp_path / name, index=False)
    write_sav(tmp_path / "data.sav", tmp_path)
    frame, _ = pyreadstat.read_sav(str(tmp_path / "data.sav"))
    row = frame.iloc[0]
    assert row.extraversion == 4.5 and row.peak_speed == pytest.approx(0.31) and row.n_actions == 12
    assert row.style_tags == "Rude:2" and row.pole_rule == "weighted"
