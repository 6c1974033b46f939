"""The Markdown model card written beside every trained model."""

from __future__ import annotations

from collections.abc import Sequence

from cognition.generator.dataset import Dataset
from cognition.generator.evaluate import format_table


def _heldout_paragraph(metrics: dict[str, object]) -> str:
    """The hand-written held-out figure (issue 18), or why there is none."""
    heldout = metrics.get("heldout")
    if not isinstance(heldout, dict):
        return "**Hand-written held-out phrasings.** Not evaluated (tests/data/ not installed)."
    parts = [f"{k} {100 * v['exact_match']:.1f} %" for group in ("by_modality", "by_language",
                                                                  "by_split")
             for k, v in heldout[group].items()]
    return (f"**Hand-written held-out phrasings** (tests/data/generator_heldout.toml, written "
            f"independently of the templates, never trained on): "
            f"{100 * heldout['exact_match']:.1f} % exact parameters over {heldout['n']} rows "
            f"(target {100 * heldout['target']:.0f} %; rules "
            f"{100 * float(metrics.get('heldout_rules_baseline') or 0):.1f} %); "
            + ", ".join(parts) + f"; {len(heldout['misses'])} phrase(s) missed "
            "(`python manage.py eval_generator` lists them).")


def model_card(manifest: dict[str, object], metrics: dict[str, object], data: Dataset,
               losses: Sequence[float]) -> str:
    """What was trained, on what, how well, and what it must not be used for."""
    train_cfg = manifest["train_config"]
    assert isinstance(train_cfg, dict)
    enc = manifest["encoder_config"]
    assert isinstance(enc, dict)
    schema = manifest["schema"]
    assert isinstance(schema, dict)
    n_tags = len(schema["tags"])
    first = sum(losses[:20]) / max(1, len(losses[:20]))
    last = sum(losses[-20:]) / max(1, len(losses[-20:]))
    return f"""# PersonaLab Personality Generator — model card

**What it does.** Maps a robot personality (C, E, A weights in [-1, 1], written as text such as
`C+100 E-52 A+0`) and an action described in English or Italian to the behavioural parameters of that
action (paper §3.3/§3.6): volume, language style tags, amplitude, velocity, acceleration,
trajectory. A parameter that does not apply to the action is null.

**Base model.** {manifest["base_checkpoint"]}, first {enc.get("num_hidden_layers")} of 6 layers
kept (hidden {enc.get("hidden_size")}), fine-tuned with frozen word embeddings. The heads read the
hidden states of the nine personality tokens (trait, sign, percent: fixed positions) and the mean
of the action tokens through a shared GELU layer; one softmax head per parameter with a "not
applicable" class, and a multi-label sigmoid head for the {n_tags} language-style tags. A modality
head (model format {manifest.get("format")}) reads the action tokens and decides which
parameters apply (speech, sound, motion or none); the other heads then fill in the values.

**Labels.** Synthetic, from the mapping file `cognition/generator/mapping.toml`
(version `{manifest["mapping_version"]}`; each rule cites its source). The model can only be as
right as that mapping: it reproduces the literature rules, it does not discover new ones.

**Data.** Seed {train_cfg["seed"]}; {len(data.train)} training rows over {len(data.train_vectors)}
personality vectors (the 12 study personalities, the {{-1, -0.5, 0, 0.5, 1}}^3 grid and random
continuous vectors on a 0.01 grid with extra mass near the ±1/3 thresholds) and
{len(data.train_phrases)} action texts (catalogue descriptions + paraphrases of the pick/place,
gesture, utterance, sound and idle families). Held out entirely: {len(data.heldout_vectors)}
personality vectors and {len(data.heldout_phrases)} paraphrases.

**Training.** {metrics.get("steps")} steps, batch {train_cfg["batch_size"]},
AdamW (encoder lr {train_cfg["lr_encoder"]}, heads lr {train_cfg["lr_heads"]}), linear warm-up and
decay, {train_cfg["threads"]} CPU thread(s), {manifest["train_s"]} s wall-clock
({manifest.get("train_cpu_s", "?")} s CPU; the difference is waiting for a shared core).
Loss {first:.3f} → {last:.3f}.
Quick mode: {train_cfg["quick"]}.

**Evaluation** (exact match = all six parameters right; accuracy in %; "rules exact" is the
keyword-heuristic rule-based generator on the same rows):

{format_table(metrics)}

Targets (issue 5): exact match ≥ 95 % on held-out personalities, ≥ 90 % on held-out paraphrases.
Meets targets: **{metrics.get("meets_targets")}**.

{_heldout_paragraph(metrics)}

**Inference.** Lean re-implementation of the encoder graph, int8 dynamic quantisation of the
Linear layers, one thread, LRU cache per (personality at 0.01 resolution, action text).

**Limits.** English and Italian action text (Italian from its own phrasings, fewer than the
English ones). Weights are read at 0.01 resolution, so a weight within
0.005 of ±1/3 can differ from the rules. Actions that are both speech and movement were not in
the training data. Not a model of human personality: a device to reproduce a documented mapping
for any wording of an action.
"""
