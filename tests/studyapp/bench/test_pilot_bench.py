"""The pilot bench's plumbing (the full run itself is `manage.py bench --only pilot`)."""

from __future__ import annotations

from pathlib import Path

from studyapp.bench import pilot as pilot_bench


def test_summary_lines_become_figures():
    out = "[ 90%] 4/4 simulated participants done\nsessions: 12\nwall_s: 40.5\ntime_games_s: 70.25\n" \
          "report_dir: /tmp/x\nsessions_per_s: 0.296\n"
    assert pilot_bench.parse_summary(out) == {"sessions": 12.0, "wall_s": 40.5, "time_games_s": 70.25,
                                              "sessions_per_s": 0.296}


def test_child_never_sees_the_researchers_database(monkeypatch, tmp_path: Path):
    monkeypatch.setenv("DATABASE_URL", "postgres://researcher/db")
    monkeypatch.setenv("REDIS_URL", "redis://researcher:6379/0")
    env = pilot_bench._private_env(tmp_path)
    assert "DATABASE_URL" not in env and "REDIS_URL" not in env
    assert env["PERSONALAB_VAR_DIR"] == str(tmp_path)


def test_child_gets_the_researchers_trained_model(monkeypatch, tmp_path: Path):
    """A pilot bench without the model would silently time the rule-based fallback."""
    from cognition.generator import store

    model = tmp_path / "researcher" / "models" / "generator"
    model.mkdir(parents=True)
    (model / store.MANIFEST_FILE).write_text("{}")
    (model / store.WEIGHTS_FILE).write_bytes(b"")
    monkeypatch.setattr(store, "DEFAULT_MODEL_DIR", model)
    private = tmp_path / "private"
    pilot_bench._give_model(private, pilot_bench._private_env(private))
    assert store.model_available(private / "models" / "generator")
    assert (private / "models" / "generator").resolve() == model.resolve()
