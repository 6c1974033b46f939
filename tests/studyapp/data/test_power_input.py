"""The power analysis' inputs from stored rows, and ``power_analysis`` end to end."""

from __future__ import annotations

import io
import json

import pytest
from django.core.management import CommandError, call_command

from studyapp.data.analysis import power
from studyapp.data.power_input import power_design, power_effects
from studyapp.models import ScheduleRow
from tests.studyapp.data_helpers import collect

pytestmark = pytest.mark.django_db


def _run(*args: str) -> str:
    out = io.StringIO()
    call_command("power_analysis", *args, stdout=out)
    return out.getvalue()


def test_the_design_is_the_studys_stored_schedule(paper_study):
    design = power_design(study=paper_study, participants=30)
    assert design.conditions == ["not_speaking", "speaking"]
    for condition, rows in design.rows.items():
        assert len(rows) == 30
        stored = ScheduleRow.objects.filter(study=paper_study, condition__key=condition,
                                            pilot=False).order_by("index")
        assert stored.count() == 24
        for row, simulated in zip(stored, rows, strict=False):
            entries = row.entries.order_by("position").select_related("personality")
            assert [(e.personality.w_c, e.personality.w_e, e.personality.w_a) for e in entries] \
                == [tuple(w) for w in simulated]


def test_paper_effects_end_to_end_with_json_and_files(paper_study, tmp_path):
    text = _run("paper", "--effects", "paper", "--participants", "6,12", "--simulations", "30",
                "--seed", "2", "--json", "--out", str(tmp_path / "power"))
    result = json.loads(text)
    assert result["participants_per_condition"] == [6, 12]
    assert len(result["tests"]) == 2 * 18
    assert {t["family"] for t in result["tests"]} == {"table2", "table2_paired", "table3"}
    assert all(0 <= t["power_low"] <= t["power"] <= t["power_high"] <= 1 for t in result["tests"])
    assert len(result["smallest_n_table2"]) == 12
    png = (tmp_path / "power" / "power_curve.png").read_bytes()
    assert png.startswith(b"\x89PNG")
    assert json.loads((tmp_path / "power" / "power.json").read_text()) == result
    again = json.loads(_run("paper", "--effects", "paper", "--participants", "6,12",
                            "--simulations", "30", "--seed", "2", "--json"))
    assert again == result  # same seed, same answer
    summary = _run("paper", "--effects", "paper", "--participants", "6", "--simulations", "10")
    assert "Smallest N per condition reaching 80%" in summary


def test_data_effects_come_from_the_collected_sessions(paper_study):
    collect(paper_study, participants=6, pilots=1)
    model = power_effects(study=paper_study, effects="data")
    assert model.exclusion_rate == pytest.approx(1 / 18)  # P002's second session failed attention
    assert all(cell.n >= 2 for cell in model.cells.values())
    result = json.loads(_run("paper", "--effects", "data", "--participants", "4",
                             "--simulations", "10", "--json"))
    assert result["source"].startswith("collected")


def test_bad_input_is_refused_in_words(paper_study):
    with pytest.raises(CommandError, match="There is no study with the slug 'nope'"):
        _run("nope", "--effects", "paper", "--participants", "24", "--simulations", "5")
    with pytest.raises(CommandError) as err:
        _run("paper", "--effects", "paper", "--participants", "24,many", "--simulations", "5")
    assert str(err.value) == power.BAD_PARTICIPANTS.format(value="24,many")
    with pytest.raises(CommandError) as err:
        _run("paper", "--effects", "paper", "--participants", "24,1", "--simulations", "5")
    assert str(err.value) == power.BAD_PARTICIPANTS.format(value=1)
    with pytest.raises(CommandError) as err:
        _run("paper", "--effects", "data", "--participants", "24", "--simulations", "5")
    assert str(err.value) == power.NO_DATA.format(source="collected (non-pilot)",
                                                  detail=power.NONE_COMPLETED)
    collect(paper_study, participants=2, pilots=1)
    with pytest.raises(CommandError, match="no pilot sessions to estimate effects from: condition"):
        _run("paper", "--effects", "pilot", "--participants", "24", "--simulations", "5")
