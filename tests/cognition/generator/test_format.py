"""On-disk format: format 2 adds the modality head; format-1 models still load; others refused."""

import json
import shutil

import pytest
from safetensors.torch import load_file, save_file

from cognition.generator.errors import ModelNotTrainedError
from cognition.generator.inference import PersonalityGenerator
from cognition.generator.store import MANIFEST_FILE, MODEL_FORMAT, WEIGHTS_FILE
from cognition.personality import Personality

GESTURE = "make a visible movement horizontally"


def _copy(quick_model, tmp_path):
    directory = tmp_path / "model"
    shutil.copytree(quick_model[0], directory)
    return directory, json.loads((directory / MANIFEST_FILE).read_text())


def test_new_models_are_format_2_with_a_modality_head(quick_model):
    manifest = json.loads((quick_model[0] / MANIFEST_FILE).read_text())
    assert manifest["format"] == MODEL_FORMAT == 2
    assert set(manifest["schema"]["applicable"]) == {"none", "speech", "sound", "motion"}
    assert any(k.startswith("modality_head.") for k in load_file(quick_model[0] / WEIGHTS_FILE))


def test_format_1_model_still_loads_and_predicts(quick_model, tmp_path):
    """A model written before the modality head: no "applicable", no modality weights."""
    directory, manifest = _copy(quick_model, tmp_path)
    manifest["format"] = 1
    del manifest["schema"]["applicable"]
    (directory / MANIFEST_FILE).write_text(json.dumps(manifest))
    weights = {k: v for k, v in load_file(directory / WEIGHTS_FILE).items()
               if not k.startswith("modality_head.")}
    save_file(weights, str(directory / WEIGHTS_FILE))
    old = PersonalityGenerator(directory).parameters(Personality(0, 1, 0), GESTURE)
    assert old.amplitude == "high" and old.volume is None


def test_unknown_format_is_refused_with_a_retrain_message(quick_model, tmp_path):
    directory, manifest = _copy(quick_model, tmp_path)
    manifest["format"] = 99
    (directory / MANIFEST_FILE).write_text(json.dumps(manifest))
    with pytest.raises(ModelNotTrainedError, match=r"model format 99 .*retrain it"):
        PersonalityGenerator(directory).setup()
