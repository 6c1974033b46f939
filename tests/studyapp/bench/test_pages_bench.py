"""The pages bench part: its figures, and a small real run (daphne, SQLite, Redis) with the trivial view."""

from __future__ import annotations

from studyapp.bench.pages import figures, run_bench
from studyapp.management.commands.bench import PARTS


def test_pages_part_is_registered():
    assert PARTS["pages"] == "studyapp.bench.pages"


def test_ratios_divide_by_the_trivial_view_of_the_same_run():
    summary = {"page_p95_ms": 90.0, "answer_p95_ms": 30.0, "trivial_p95_ms": 30.0, "submit_p95_ms": 60.0,
               "errors": 0.0, "combined_page_p95_ms": 150.0, "entry_p95_ms": 20.0, "requests": 40.0,
               "wall_s": 22.6, "client_cpu_s": 4.4, "server_cpu_s": 18.0}
    out = figures(summary, "50_users")
    assert out["page_p95_ratio_50_users"] == 3.0 and out["autosave_p95_ratio_50_users"] == 1.0
    assert out["submit_p95_ratio_50_users"] == 2.0 and out["combined_page_p95_ms_50_users"] == 150.0
    assert out["client_cpu_s_50_users"] == 4.4 and out["server_cpu_s_50_users"] == 18.0
    assert out["trivial_p95_ms_50_users"] == 30.0 and out["page_errors_50_users"] == 0.0


def test_quick_run_measures_pages_autosaves_and_the_trivial_view_under_one_load():
    result = run_bench(quick=True)
    for label in ("50_users", "200_users", "200_users_human_pace"):
        assert result[f"page_errors_{label}"] == 0
        assert result[f"page_p95_ms_{label}"] > 0 and result[f"autosave_p95_ms_{label}"] > 0
        assert result[f"trivial_p95_ms_{label}"] > 0 and result[f"page_p95_ratio_{label}"] > 0
    assert result["write_p95_ms_turnstile"] > 0 and result["write_p95_ms_busy_handler"] > 0
