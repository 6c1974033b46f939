"""The demo CLI writes its CSV and plots; the bench reports the DESIGN.md keys."""

from __future__ import annotations

import csv
import json

import pytest

from cognition.personality import Personality
from robot.bench import run_bench
from robot.demo import CSV_HEADER, main, script_for


def test_script_expresses_the_poles():
    ids = [s.action_id for s in script_for(Personality.parse("C=-1,E=0,A=-1"))]
    assert "pick_place_wrong" in ids and "replace_human" in ids
    assert "random_move" in ids and "threatening_move_horizontal" in ids
    assert "pick_place_precise" not in ids


@pytest.mark.slow
def test_demo_writes_csv_and_trait_plots(tmp_path):
    assert main(["--personality", "C=0,E=1,A=-1", "--out", str(tmp_path), "--quick"]) == 0
    with (tmp_path / "trajectory.csv").open() as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == CSV_HEADER and len(rows) > 100
    assert {r[4] for r in rows[1:]} >= {"pick_place_precise", "visible_move_horizontal"}
    for trait in "CEA":
        assert (tmp_path / f"trait_{trait}.png").stat().st_size > 10_000
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["generator"] in ("model", "rules")  # the model when trained, and it says so


def test_demo_can_be_told_to_use_the_rules(tmp_path):
    assert main(["--personality", "C=1,E=0,A=0", "--out", str(tmp_path), "--quick", "--rules"]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["generator"] == "rules"


@pytest.mark.slow
def test_bench_keys():
    figures = run_bench(quick=True)
    assert set(figures) == {"sim_realtime_factor_100", "sim_realtime_factor_75",
                            "sim_realtime_factor_50", "board_perception_ms"}
    assert all(v > 0 for v in figures.values())
