"""Held-out evaluation: per-parameter accuracy and exact match, model vs the keyword rules.

The splits are rebuilt from the seed and data config stored in the model's manifest, so
`eval_generator` measures exactly the personalities and phrasings that training never saw.
The template paraphrase split shares its vocabulary with training; the hand-written held-out
phrasings (`heldout.py`, issue 18) are reported apart as `heldout`, the honest figure.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path

from cognition.generator.dataset import Dataset, DatasetConfig, Example, build_dataset
from cognition.generator.errors import ERR_NO_MODEL, ModelNotTrainedError
from cognition.generator.heldout import HELDOUT_PATH, load_heldout, score_heldout
from cognition.generator.mapping import load_mapping, mapping_version
from cognition.generator.rules import RuleBasedGenerator
from cognition.generator.store import MANIFEST_FILE, model_available, resolve_model_dir
from cognition.parameters import FIELDS, BehaviourParameters
from cognition.personality import Personality

#: Issue 5's targets for exact match.
TARGETS: dict[str, float] = {"heldout_personalities": 0.95, "heldout_paraphrases": 0.90}

Predictor = Callable[[Sequence[Example]], list[BehaviourParameters]]
PairPredictor = Callable[[Sequence[tuple[Personality, str]]], list[BehaviourParameters]]


def _same(field: str, predicted: BehaviourParameters, target: BehaviourParameters) -> bool:
    a, b = getattr(predicted, field), getattr(target, field)
    if field == "language_style" and a is not None and b is not None:
        return set(a) == set(b)
    return bool(a == b)


def score(predicted: Sequence[BehaviourParameters], examples: Sequence[Example]) -> dict[
        str, object]:
    """Accuracy per parameter and exact match (all six right) over one split."""
    n = len(examples)
    per_field = {
        f: round(sum(_same(f, p, e.target) for p, e in zip(predicted, examples, strict=True))
                 / max(1, n), 4)
        for f in FIELDS
    }
    exact = sum(all(_same(f, p, e.target) for f in FIELDS)
                for p, e in zip(predicted, examples, strict=True))
    return {"n": n, "exact_match": round(exact / max(1, n), 4), "accuracy": per_field}


def evaluate_splits(predict: Predictor, data: Dataset) -> dict[str, dict[str, object]]:
    """Score a predictor on every held-out split of a data set."""
    return {name: score(predict(rows), rows) for name, rows in data.splits().items()}


def _model_predictor(model_dir: Path) -> tuple[Predictor, PairPredictor]:
    from cognition.generator.inference import PersonalityGenerator

    generator = PersonalityGenerator(model_dir, cache_size=0, threads=None)

    def predict(rows: Sequence[Example]) -> list[BehaviourParameters]:
        return generator.parameters_batch([(e.personality, e.action.text) for e in rows])

    def predict_pairs(pairs: Sequence[tuple[Personality, str]]) -> list[BehaviourParameters]:
        return generator.parameters_batch(list(pairs))

    return predict, predict_pairs


def evaluate_heldout(predict: PairPredictor, path: Path | None = None) -> dict[str, object] | None:
    """Score on the hand-written held-out phrasings; None when the file is not installed."""
    source = path or HELDOUT_PATH
    if not source.is_file():
        return None
    return score_heldout(predict, load_heldout(source))


def _rules_predictor() -> Predictor:
    rules = RuleBasedGenerator()

    def predict(rows: Sequence[Example]) -> list[BehaviourParameters]:
        return [rules.parameters(e.personality, e.action.text) for e in rows]

    return predict


def evaluate_model(model_dir: Path, data: Dataset) -> dict[str, object]:
    """Model metrics plus the keyword-rule baseline (what the model must beat on paraphrases)."""
    predict, predict_pairs = _model_predictor(model_dir)
    model = evaluate_splits(predict, data)
    baseline = evaluate_splits(_rules_predictor(), data)
    rules = RuleBasedGenerator()
    heldout = evaluate_heldout(predict_pairs)
    rules_heldout = evaluate_heldout(rules.parameters_batch)  # type: ignore[arg-type]
    return {
        "heldout": heldout,
        "heldout_rules_baseline": None if rules_heldout is None else rules_heldout["exact_match"],
        "splits": model,
        "rules_baseline": {k: v["exact_match"] for k, v in baseline.items()},
        "targets": TARGETS,
        "meets_targets": all(
            float(model[k]["exact_match"]) >= t for k, t in TARGETS.items()  # type: ignore[arg-type]
        ),
    }


def evaluate(model_dir: Path | None = None) -> dict[str, object]:
    """Re-evaluate a trained model directory on its own held-out splits (eval_generator)."""
    directory = resolve_model_dir(model_dir)
    if not model_available(directory):
        raise ModelNotTrainedError(ERR_NO_MODEL.format(path=directory))
    manifest = json.loads((directory / MANIFEST_FILE).read_text())
    data_config = DatasetConfig(**manifest["data_config"])
    seed = int(manifest["train_config"]["seed"])
    data = build_dataset(seed, data_config, load_mapping())
    result = evaluate_model(directory, data)
    result["model_dir"] = str(directory)
    result["mapping_version"] = manifest.get("mapping_version")
    result["mapping_current"] = manifest.get("mapping_version") == mapping_version()
    return result


def format_table(result: dict[str, object]) -> str:
    """Markdown table: one row per split, accuracy per parameter, exact match, rules baseline."""
    splits = result["splits"]
    baseline = result.get("rules_baseline", {})
    assert isinstance(splits, dict) and isinstance(baseline, dict)
    header = "| split | n | " + " | ".join(FIELDS) + " | exact match | rules exact |"
    lines = [header, "|" + "---|" * (len(FIELDS) + 4)]
    for name, s in splits.items():
        acc = s["accuracy"]
        cells = " | ".join(f"{100 * acc[f]:.1f}" for f in FIELDS)
        lines.append(f"| {name} | {s['n']} | {cells} | {100 * s['exact_match']:.1f} | "
                     f"{100 * float(baseline.get(name, 0.0)):.1f} |")
    return "\n".join(lines)
