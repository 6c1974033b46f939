"""The hand-written held-out phrasings (tests/data/generator_heldout.toml) and their score.

The template paraphrases of `dataset.py` come from the same vocabulary as training, so they
overstate how well the generator reads wordings a researcher actually types. This set was
written by hand, independently of the templates, in English and Italian; it is never trained on
(a test checks it) and `eval_generator` reports it apart. A fixed share of it, chosen by a hash
of the text rather than by hand, is the "final" check, kept aside while tuning the training data.
"""

from __future__ import annotations

import hashlib
import tomllib
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from cognition.actions import CATALOGUE
from cognition.generator.mapping import MODALITIES, GeneratorMapping, load_mapping, targets
from cognition.generator.modality import normalise
from cognition.generator.store import PROJECT_ROOT
from cognition.parameters import FIELDS, BehaviourParameters
from cognition.personality import STUDY_PERSONALITIES, Personality

HELDOUT_PATH: Path = PROJECT_ROOT / "tests" / "data" / "generator_heldout.toml"
#: Share of the set (by text hash) kept as the final check: 1 in FINAL_EVERY phrases.
FINAL_EVERY = 3
#: Issue 18's target for exact parameters on the hand-written set.
TARGET = 0.95
NONE = "none"  # the modality name, in the file, of an action with no parameters (waiting)
LANGUAGES = ("en", "it")

ERR_HELDOUT = "invalid held-out phrase file {path}: {problem}"

Predictor = Callable[[Sequence[tuple[Personality, str]]], list[BehaviourParameters]]


class HeldoutError(ValueError):
    """A held-out file a researcher edited into something the evaluation cannot read."""


@dataclass(frozen=True)
class HeldoutPhrase:
    """One hand-written phrasing with what it means."""

    text: str
    lang: str
    modality: str  # speech | sound | motion | none
    action: str | None
    split: str  # "dev" (looked at while tuning) or "final" (checked once at the end)

    @property
    def modalities(self) -> frozenset[str]:
        """The mapping's modality set (empty for "none")."""
        return frozenset() if self.modality == NONE else frozenset({self.modality})


def split_of(text: str) -> str:
    """Deterministic, hand-free assignment of a phrase to the dev or final part."""
    digest = hashlib.sha256(normalise(text).encode()).digest()
    return "final" if digest[0] % FINAL_EVERY == 0 else "dev"


def _phrase(row: dict[str, object], index: int, path: Path) -> HeldoutPhrase:
    text, lang, modality = row.get("text"), row.get("lang"), row.get("modality")
    action = row.get("action")
    where = f"phrase {index + 1} ({text!r})"
    if not isinstance(text, str) or not text.strip():
        raise HeldoutError(ERR_HELDOUT.format(path=path, problem=f"{where} has no text"))
    if lang not in LANGUAGES:
        raise HeldoutError(ERR_HELDOUT.format(
            path=path, problem=f"{where}: lang must be one of {', '.join(LANGUAGES)}"))
    if modality not in (*MODALITIES, NONE):
        raise HeldoutError(ERR_HELDOUT.format(
            path=path, problem=f"{where}: modality must be speech, sound, motion or none"))
    if action is not None and action not in CATALOGUE:
        raise HeldoutError(ERR_HELDOUT.format(
            path=path, problem=f"{where}: {action!r} is not a catalogue action id"))
    return HeldoutPhrase(normalise(text), str(lang), str(modality),
                         None if action is None else str(action), split_of(text))


def load_heldout(path: Path | None = None) -> tuple[HeldoutPhrase, ...]:
    """Read and check the file; duplicate texts are an error (they would count twice)."""
    source = path or HELDOUT_PATH
    try:
        rows = tomllib.loads(source.read_text(encoding="utf-8")).get("phrase", [])
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise HeldoutError(ERR_HELDOUT.format(path=source, problem=exc)) from exc
    phrases = tuple(_phrase(row, i, source) for i, row in enumerate(rows))
    seen: set[str] = set()
    for p in phrases:
        if p.text in seen:
            raise HeldoutError(ERR_HELDOUT.format(path=source, problem=f"{p.text!r} twice"))
        seen.add(p.text)
    return phrases


def reserved_texts(path: Path | None = None) -> frozenset[str]:
    """Normalised held-out texts: training must never use them (an absent file reserves none).

    The templates are combinatorial, so a natural short phrasing ("emetti un bip") can come out
    of them by chance; the data set drops such rows rather than letting the held-out set leak.
    """
    source = path or HELDOUT_PATH
    if not source.is_file():
        return frozenset()
    return frozenset(p.text for p in load_heldout(source))


def _exact(predicted: BehaviourParameters, target: BehaviourParameters) -> bool:
    for field in FIELDS:
        a, b = getattr(predicted, field), getattr(target, field)
        if field == "language_style" and a is not None and b is not None:
            if set(a) != set(b):
                return False
        elif a != b:
            return False
    return True


def _share(hits: list[bool]) -> dict[str, float | int]:
    return {"n": len(hits), "exact_match": round(sum(hits) / max(1, len(hits)), 4)}


def score_heldout(
    predict: Predictor, phrases: Sequence[HeldoutPhrase],
    personalities: Sequence[Personality] = STUDY_PERSONALITIES,
    mapping: GeneratorMapping | None = None,
) -> dict[str, object]:
    """Exact parameters over every (study personality, phrase); by modality, language, split."""
    spec = mapping or load_mapping()
    rows = [(p, phrase) for phrase in phrases for p in personalities]
    predicted = predict([(p, phrase.text) for p, phrase in rows])
    groups: dict[str, list[bool]] = defaultdict(list)
    wrong: dict[str, list[str]] = defaultdict(list)
    for (personality, phrase), got in zip(rows, predicted, strict=True):
        hit = _exact(got, targets(personality, phrase.modalities, spec))
        for key in ("all", f"modality:{phrase.modality}", f"lang:{phrase.lang}",
                    f"split:{phrase.split}"):
            groups[key].append(hit)
        if not hit:
            wrong[phrase.text].append(_describe(got))
    by_text = {p.text: p for p in phrases}
    misses = [
        {"text": text, "lang": by_text[text].lang, "split": by_text[text].split,
         "expected": by_text[text].modality, "wrong_rows": len(got),
         "rows": len(personalities), "example_prediction": got[0]}
        for text, got in wrong.items()
    ]
    return {
        **_share(groups["all"]),
        "target": TARGET,
        "by_modality": {k.split(":", 1)[1]: _share(v) for k, v in sorted(groups.items())
                        if k.startswith("modality:")},
        "by_language": {k.split(":", 1)[1]: _share(v) for k, v in sorted(groups.items())
                        if k.startswith("lang:")},
        "by_split": {k.split(":", 1)[1]: _share(v) for k, v in sorted(groups.items())
                     if k.startswith("split:")},
        "phrases": len(phrases),
        "misses": misses,
    }


def _describe(params: BehaviourParameters) -> str:
    """Which parameters the prediction made active: enough to see a modality mistake."""
    active = [f for f in FIELDS if getattr(params, f) is not None]
    return ", ".join(active) if active else "(no parameters)"


def format_heldout(result: dict[str, object]) -> str:
    """Plain-text summary for eval_generator: figures per group, then the missed phrases."""
    lines = [f"hand-written held-out phrasings: {100 * float(result['exact_match']):.1f} % exact "
             f"parameters over {result['n']} rows ({result['phrases']} phrases x study "
             f"personalities; target {100 * float(result['target']):.0f} %)"]
    for title in ("by_split", "by_modality", "by_language"):
        parts = result[title]
        assert isinstance(parts, dict)
        lines.append(f"  {title.replace('_', ' ')}: " + ", ".join(
            f"{k} {100 * v['exact_match']:.1f} % (n={v['n']})" for k, v in parts.items()))
    misses = result["misses"]
    assert isinstance(misses, list)
    for miss in misses:
        lines.append(f"  miss [{miss['lang']}, {miss['split']}] {miss['text']!r}: expected "
                     f"{miss['expected']}, got {miss['example_prediction']} "
                     f"({miss['wrong_rows']}/{miss['rows']} personalities wrong)")
    return "\n".join(lines)
