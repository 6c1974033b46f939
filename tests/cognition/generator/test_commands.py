"""The three management commands are thin wrappers over cognition.generator.cli."""

import json
from io import StringIO

import pytest
from django.core.management import call_command
from django.core.management.base import CommandError


def _run(*args):
    out = StringIO()
    call_command(*args, stdout=out)
    return out.getvalue()


def test_cea_parameters_json_with_the_trained_model(quick_model):
    out = _run("cea_parameters", "--personality", "C=1,E=-1,A=0", "--action",
               "make a visible movement horizontally", "--json", "--model-dir", str(quick_model[0]))
    params = json.loads(out)
    assert set(params) == {"volume", "language_style", "amplitude", "velocity", "acceleration",
                           "trajectory"}
    assert params["volume"] is None and params["amplitude"] == "low"


def test_cea_parameters_errors_say_what_to_do(tmp_path):
    with pytest.raises(CommandError, match="train_generator"):
        _run("cea_parameters", "--personality", "C=1", "--action", "tell a joke",
             "--model-dir", str(tmp_path))
    with pytest.raises(CommandError, match=r"\[-1, 1\]"):
        _run("cea_parameters", "--personality", "E=3", "--action", "tell a joke", "--rules")
    with pytest.raises(CommandError, match="action text is empty"):
        _run("cea_parameters", "--personality", "E=1", "--action", " ", "--rules")


def test_eval_generator_json(quick_model):
    result = json.loads(_run("eval_generator", "--json", "--model-dir", str(quick_model[0])))
    assert {"heldout_personalities", "heldout_paraphrases"} <= set(result["splits"])
    assert result["splits"] == quick_model[1]["splits"]  # rebuilt from the seed: same rows
    assert result["mapping_current"] is True
    heldout = result["heldout"]  # the hand-written phrasings, reported apart
    assert set(heldout["by_language"]) == {"en", "it"} and set(heldout["by_split"]) == {"dev", "final"}
    assert heldout["n"] == heldout["phrases"] * 12 and len(heldout["misses"]) >= 1  # quick model
    text = _run("eval_generator", "--model-dir", str(quick_model[0]))
    assert "hand-written held-out phrasings" in text and "by modality" in text and "miss [" in text
    with pytest.raises(CommandError, match="train_generator"):
        _run("eval_generator", "--model-dir", "/nonexistent/generator")


def test_train_generator_rejects_bad_epochs():
    with pytest.raises(CommandError, match="--epochs must be a positive integer"):
        _run("train_generator", "--quick", "--epochs", "0")


def test_train_generator_rejects_bad_layers():
    with pytest.raises(CommandError, match="--layers must be between 1 and 6"):
        _run("train_generator", "--quick", "--layers", "9")
