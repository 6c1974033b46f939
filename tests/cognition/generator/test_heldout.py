"""The hand-written held-out phrasings: their shape, that training never sees them, the score."""

import re
from collections import Counter
from dataclasses import replace

import pytest

from cognition.generator.dataset import DatasetConfig, build_dataset
from cognition.generator.heldout import (
    HELDOUT_PATH,
    TARGET,
    HeldoutError,
    load_heldout,
    score_heldout,
)
from cognition.generator.mapping import targets
from cognition.generator.modality import MOTION_STEMS, SOUND_STEMS, SPEECH_STEMS, normalise
from cognition.generator.rules import RuleBasedGenerator
from cognition.generator.train import TrainConfig, train
from cognition.personality import STUDY_PERSONALITIES

PHRASES = load_heldout()


def _has(text, stems):
    return any(re.search(r"\b" + re.escape(stem), text) for stem in stems)


def test_set_is_large_bilingual_and_covers_every_modality():
    assert len(PHRASES) >= 120
    counts = Counter((p.lang, p.modality) for p in PHRASES)
    for lang in ("en", "it"):
        for modality in ("speech", "sound", "motion", "none"):
            assert counts[lang, modality] >= 5, (lang, modality, counts)
    assert Counter(p.split for p in PHRASES)["final"] >= 30  # a real final check


def test_set_has_phrases_that_borrow_another_modalitys_words():
    """Gestures with speech or sound words, utterances with motion or sound words."""
    motion = [p.text for p in PHRASES if p.modality == "motion" and p.lang == "en"]
    speech = [p.text for p in PHRASES if p.modality == "speech" and p.lang == "en"]
    assert sum(_has(t, SPEECH_STEMS + SOUND_STEMS + ("wave", "knock")) for t in motion) >= 8
    assert sum(_has(t, MOTION_STEMS + SOUND_STEMS) for t in speech) >= 8
    assert {"say hello with a wave of the arm", "knock on the table",
            "say knock knock"} <= {p.text for p in PHRASES}


@pytest.mark.parametrize("config", [DatasetConfig(), DatasetConfig.quick()],
                         ids=["full", "quick"])
def test_no_heldout_phrase_is_ever_trained_on(config):
    data = build_dataset(0, config)
    seen = {normalise(e.action.text) for e in data.train} | {p.text for p in data.train_phrases}
    seen |= {p.text for p in data.heldout_phrases}  # not trained on, but must not leak either
    assert not {p.text for p in PHRASES} & seen


def test_score_counts_exact_parameters_per_group():
    """An oracle scores 1.0; the keyword rules miss phrases the set was written to catch."""
    by_text = {p.text: p for p in PHRASES}

    def oracle(pairs):
        return [targets(person, by_text[text].modalities) for person, text in pairs]

    perfect = score_heldout(oracle, PHRASES)
    assert perfect["exact_match"] == 1.0 and perfect["misses"] == []
    assert perfect["n"] == len(PHRASES) * len(STUDY_PERSONALITIES)
    assert set(perfect["by_modality"]) == {"speech", "sound", "motion", "none"}
    rules = score_heldout(RuleBasedGenerator().parameters_batch, PHRASES)
    assert rules["exact_match"] < 0.9
    assert "say hello with a wave of the arm" in {m["text"] for m in rules["misses"]}


def test_bad_file_says_what_is_wrong(tmp_path):
    bad = tmp_path / "heldout.toml"
    bad.write_text('[[phrase]]\ntext = "wave"\nlang = "fr"\nmodality = "motion"\n')
    with pytest.raises(HeldoutError, match="lang must be one of en, it"):
        load_heldout(bad)
    bad.write_text('[[phrase]]\ntext = "wave"\nlang = "en"\nmodality = "dance"\n')
    with pytest.raises(HeldoutError, match="speech, sound, motion or none"):
        load_heldout(bad)
    bad.write_text('[[phrase]]\ntext = "wave"\nlang = "en"\nmodality = "motion"\n' * 2)
    with pytest.raises(HeldoutError, match="twice"):
        load_heldout(bad)
    assert HELDOUT_PATH.is_file()


@pytest.fixture(scope="module")
def default_model(tmp_path_factory):  # ~2 min of one core: the price of testing what ships
    """The default training configuration (what `train_generator` and first start train)."""
    directory = tmp_path_factory.mktemp("generator-default") / "model"
    config = replace(TrainConfig(seed=0), threads=1)
    return train(directory, seed=0, progress=False, config=config)


@pytest.mark.slow
def test_default_model_reads_hand_written_phrasings(default_model):
    """Issue 18's target on the whole set; each part (dev, final) at least 90 % (docs/generator.md
    reports them: the final part, looked at last, is the lower one)."""
    heldout = default_model["heldout"]
    misses = [(m["text"], m["example_prediction"]) for m in heldout["misses"]]
    assert heldout["exact_match"] >= TARGET, misses
    for part in ("dev", "final"):
        assert heldout["by_split"][part]["exact_match"] >= 0.90, (part, misses)
    assert default_model["heldout_rules_baseline"] < 0.6  # the keyword rules do not read them
