"""Synthetic training data: (personality text, action text) -> mapping targets, from a seed.

The paper's generator was trained on synthetic rows labelled by the literature mapping; so is
this one. Personalities are written as text ("C+37 E-52 A+10": signed percent, which the
MiniLM vocabulary holds as single tokens, keeping inputs short for fast inference). Whole
personality vectors and whole paraphrases are held out so evaluation measures generalisation.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from cognition.generator.heldout import reserved_texts
from cognition.generator.mapping import GeneratorMapping, load_mapping, targets
from cognition.generator.phrases import (
    Phrase,
    catalogue_phrases,
    paraphrases,
    split_paraphrases,
)
from cognition.parameters import BehaviourParameters
from cognition.personality import STUDY_PERSONALITIES, TRAITS, Personality

#: Bumped whenever `personality_text` changes: a model trained on another format is refused.
TEXT_FORMAT = "pct-v1"


def quantise(personality: Personality) -> Personality:
    """Round weights to 0.01, the resolution the text form carries (rules and model agree)."""
    return Personality(*(round(personality.weight(t) * 100) / 100 for t in TRAITS))


def personality_text(personality: Personality) -> str:
    """Signed percent per trait, e.g. "C+100 E-52 A+0"."""
    return " ".join(f"{t}{round(personality.weight(t) * 100):+d}" for t in TRAITS)


@dataclass(frozen=True)
class Example:
    """One row: model inputs plus the mapping's target parameters."""

    personality: Personality
    action: Phrase
    target: BehaviourParameters

    @property
    def personality_text(self) -> str:
        """The personality as the model reads it."""
        return personality_text(self.personality)


@dataclass(frozen=True)
class DatasetConfig:
    """Sizes of the synthetic data set; `quick` keeps only what a seconds-long run can learn."""

    train_rows: int = 12000
    random_train_vectors: int = 700
    random_heldout_vectors: int = 120
    near_threshold_share: float = 0.35
    heldout_paraphrase_fraction: float = 0.2
    eval_rows: int = 1200
    discrete_only: bool = False
    catalogue_share: float = 0.3

    @classmethod
    def quick(cls) -> DatasetConfig:
        """Discrete weights (-1/0/+1) only: a handful of steps suffices to learn directions."""
        return cls(train_rows=1280, random_train_vectors=0, random_heldout_vectors=24,
                   eval_rows=160, discrete_only=True, catalogue_share=0.6)


@dataclass(frozen=True)
class Dataset:
    """Train rows and the held-out evaluation sets named as in the eval report."""

    train: tuple[Example, ...]
    heldout_personalities: tuple[Example, ...]
    heldout_paraphrases: tuple[Example, ...]
    catalogue: tuple[Example, ...]
    train_vectors: tuple[Personality, ...]
    heldout_vectors: tuple[Personality, ...]
    train_phrases: tuple[Phrase, ...]
    heldout_phrases: tuple[Phrase, ...]

    def splits(self) -> dict[str, tuple[Example, ...]]:
        """Evaluation splits by name."""
        return {
            "heldout_personalities": self.heldout_personalities,
            "heldout_paraphrases": self.heldout_paraphrases,
            "catalogue": self.catalogue,
        }


def structured_vectors(values: Sequence[float]) -> tuple[Personality, ...]:
    """Every combination of the given weights (includes study, single-trait and neutral)."""
    return tuple(Personality(c, e, a) for c, e, a in itertools.product(values, repeat=3))


def _random_weight(rng: random.Random, near_share: float, threshold: float) -> float:
    """Uniform on the 0.01 grid, with extra mass near ±threshold where levels change."""
    if rng.random() < near_share:
        value = rng.choice((-1, 1)) * (threshold + rng.uniform(-0.08, 0.08))
    else:
        value = rng.uniform(-1.0, 1.0)
    return max(-1.0, min(1.0, round(value * 100) / 100))


def random_vectors(
    count: int, rng: random.Random, near_share: float, threshold: float,
    exclude: Iterable[Personality] = (),
) -> tuple[Personality, ...]:
    """Distinct random personalities, none of them in `exclude`."""
    seen = set(exclude)
    result: list[Personality] = []
    while len(result) < count:
        p = Personality(*(_random_weight(rng, near_share, threshold) for _ in TRAITS))
        if p not in seen:
            seen.add(p)
            result.append(p)
    return tuple(result)


def _examples(
    pairs: Iterable[tuple[Personality, Phrase]], mapping: GeneratorMapping
) -> tuple[Example, ...]:
    return tuple(Example(p, a, targets(p, a.modalities, mapping)) for p, a in pairs)


def build_dataset(
    seed: int, config: DatasetConfig | None = None, mapping: GeneratorMapping | None = None
) -> Dataset:
    """The whole data set, deterministic from `seed` (same seed and mapping -> same rows)."""
    cfg = config or DatasetConfig()
    spec = mapping or load_mapping()
    rng = random.Random(seed)
    threshold = spec.neutral_below

    grid = (-1.0, 0.0, 1.0) if cfg.discrete_only else (-1.0, -0.5, 0.0, 0.5, 1.0)
    structured = structured_vectors(grid)
    assert set(STUDY_PERSONALITIES) <= set(structured)
    heldout_vectors = random_vectors(cfg.random_heldout_vectors, rng, cfg.near_threshold_share,
                                     threshold, exclude=structured)
    random_train = random_vectors(cfg.random_train_vectors, rng, cfg.near_threshold_share,
                                  threshold, exclude=structured + heldout_vectors)
    train_vectors = structured + random_train

    catalogue = catalogue_phrases()
    train_para, heldout_para = split_paraphrases(
        paraphrases(seed, exclude=reserved_texts()), cfg.heldout_paraphrase_fraction, seed)
    train_phrases = catalogue + train_para

    # Catalogue phrases are what the dispatcher sends: oversample them, and the study vectors.
    pairs: list[tuple[Personality, Phrase]] = [
        (p, a) for p in STUDY_PERSONALITIES for a in catalogue
    ]
    while len(pairs) < cfg.train_rows:
        roll = rng.random()
        vector = rng.choice(structured if roll < 0.45 else train_vectors)
        phrase = rng.choice(catalogue if rng.random() < cfg.catalogue_share else train_phrases)
        pairs.append((vector, phrase))
    rng.shuffle(pairs)

    def sample(vectors: Sequence[Personality], phrases: Sequence[Phrase]) -> list[
            tuple[Personality, Phrase]]:
        return [(rng.choice(vectors), rng.choice(phrases)) for _ in range(cfg.eval_rows)]

    return Dataset(
        train=_examples(pairs[: cfg.train_rows], spec),
        heldout_personalities=_examples(sample(heldout_vectors, train_phrases), spec),
        heldout_paraphrases=_examples(sample(train_vectors, heldout_para), spec),
        catalogue=_examples(((p, a) for p in STUDY_PERSONALITIES for a in catalogue), spec),
        train_vectors=train_vectors,
        heldout_vectors=heldout_vectors,
        train_phrases=train_phrases,
        heldout_phrases=heldout_para,
    )
