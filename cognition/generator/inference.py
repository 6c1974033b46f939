"""PersonalityGenerator: the trained model behind the ParameterGenerator protocol.

Loading is lazy (constructors do no I/O), inference runs a lean int8-quantised copy of the
encoder on one thread (batch 1 is latency-bound, and the machine is shared), and results are
kept in an LRU cache keyed by (personality at 0.01 resolution, normalised action text) because
the dispatcher asks for the same few pairs again and again during a game.
"""

from __future__ import annotations

import json
import threading
from collections import OrderedDict
from collections.abc import Sequence
from pathlib import Path

from cognition.generator.dataset import TEXT_FORMAT, personality_text, quantise
from cognition.generator.errors import ERR_MODEL_FILES, ERR_NO_MODEL, ModelNotTrainedError
from cognition.generator.mapping import mapping_version
from cognition.generator.modality import normalise
from cognition.generator.rules import check_input
from cognition.generator.store import (
    MANIFEST_FILE,
    READABLE_FORMATS,
    TOKENIZER_DIR,
    WEIGHTS_FILE,
    model_available,
    resolve_model_dir,
)
from cognition.parameters import BehaviourParameters
from cognition.personality import TRAITS, Personality

CacheKey = tuple[int, int, int, str]


def _trace_single(model: object, tokenizer: object) -> tuple[object, tuple[str, ...]] | None:
    """TorchScript the lean model for one unpadded request: removes ~1.5 ms of Python dispatch.

    The mask branch is traced away (a single request has no padding); batches use the eager
    model. Returns (graph, head names in output order), or None if tracing is unavailable, so
    inference still works, only slower.
    """
    import warnings

    import torch

    class _Tuple(torch.nn.Module):
        def __init__(self, inner: torch.nn.Module) -> None:
            super().__init__()
            self.inner = inner

        def forward(self, ids: torch.Tensor, mask: torch.Tensor,
                    types: torch.Tensor) -> tuple[torch.Tensor, ...]:
            out = self.inner(ids, mask, types)
            return tuple(out[k] for k in sorted(out))

    sample = tokenizer(["C+0 E+0 A+0"], ["tell a joke"], return_tensors="pt",  # type: ignore[operator]
                       return_token_type_ids=True)
    args = (sample["input_ids"], sample["attention_mask"], sample["token_type_ids"])
    try:
        with warnings.catch_warnings(), torch.inference_mode():
            warnings.simplefilter("ignore")
            heads = tuple(sorted(model(*args)))  # type: ignore[operator]
            traced = torch.jit.trace(_Tuple(model).eval(), args, check_trace=False)
            return torch.jit.freeze(traced), heads
    except Exception:  # noqa: BLE001 - any tracing failure falls back to eager mode
        return None


class PersonalityGenerator:
    """Fine-tuned MiniLM generator; implements cognition.parameters.ParameterGenerator."""

    def __init__(self, model_dir: Path | None = None, *, cache_size: int = 4096,
                 threads: int | None = 1, quantize: bool = True, lean: bool = True,
                 trace: bool = True) -> None:
        self.model_dir = resolve_model_dir(model_dir)
        self.cache_size = cache_size
        self.threads = threads
        self.quantize = quantize
        self.lean = lean
        self.trace = trace and lean
        self._single: tuple[object, tuple[str, ...]] | None = None  # graph for batch-1 calls
        self._model: object | None = None
        self._tokenizer: object | None = None
        self._manifest: dict[str, object] = {}
        self._cache: OrderedDict[CacheKey, BehaviourParameters] = OrderedDict()
        self._lock = threading.Lock()
        self.cache_hits = 0
        self.cache_misses = 0

    # --- loading -------------------------------------------------------------------------------

    @property
    def ready(self) -> bool:
        """True once the model is loaded."""
        return self._model is not None

    def setup(self) -> None:
        """Load tokenizer and weights (idempotent); raises ModelNotTrainedError naming the fix."""
        if self._model is not None:
            return
        with self._lock:
            if self._model is None:
                self._load()

    def _load(self) -> None:
        if not model_available(self.model_dir):  # before the heavy imports: fail fast
            raise ModelNotTrainedError(ERR_NO_MODEL.format(path=self.model_dir))
        import torch
        from safetensors.torch import load_file
        from transformers import AutoTokenizer, BertConfig, BertModel

        from cognition.generator.fast import LeanEncoder, quantise_linear
        from cognition.generator.model import GeneratorModel, LabelSchema

        try:
            manifest = json.loads((self.model_dir / MANIFEST_FILE).read_text())
            if manifest.get("format", 1) not in READABLE_FORMATS:
                raise ValueError(f"model format {manifest.get('format')!r} is not one this "
                                 f"version reads ({sorted(READABLE_FORMATS)})")
            if manifest.get("text_format") != TEXT_FORMAT:
                raise ValueError(f"text format {manifest.get('text_format')!r} != {TEXT_FORMAT}")
            schema = LabelSchema.from_dict(manifest["schema"])
            config = BertConfig(**manifest["encoder_config"])
            model = GeneratorModel(BertModel(config, add_pooling_layer=False),
                                   config.hidden_size, schema)
            model.load_state_dict(load_file(str(self.model_dir / WEIGHTS_FILE)))
            tokenizer = AutoTokenizer.from_pretrained(str(self.model_dir / TOKENIZER_DIR),
                                                      local_files_only=True)
        except (OSError, KeyError, ValueError, RuntimeError, TypeError) as exc:
            raise ModelNotTrainedError(
                ERR_MODEL_FILES.format(path=self.model_dir, detail=exc)) from exc
        model.eval()
        if self.lean:
            model.encoder = LeanEncoder(model.encoder)
        if self.quantize:
            model.encoder = quantise_linear(model.encoder)
            model.trunk = quantise_linear(model.trunk)
        if self.threads is not None:
            torch.set_num_threads(self.threads)
        self._schema = schema
        self._max_length = int(manifest.get("max_length", 48))
        self._manifest = manifest
        self._tokenizer = tokenizer
        if self.trace:
            self._single = _trace_single(model, tokenizer)
        self._model = model

    def info(self) -> dict[str, object]:
        """Manifest facts (mapping version, and whether it matches the current mapping file)."""
        self.setup()
        return {
            "model_dir": str(self.model_dir),
            "mapping_version": self._manifest.get("mapping_version"),
            "mapping_current": self._manifest.get("mapping_version") == mapping_version(),
            "num_layers": self._manifest.get("encoder_config", {}).get(  # type: ignore[union-attr]
                "num_hidden_layers"),
            "quantized": self.quantize,
            "traced": self._single is not None,
            "train_s": self._manifest.get("train_s"),
        }

    # --- inference -----------------------------------------------------------------------------

    @staticmethod
    def _key(personality: Personality, action_text: str) -> CacheKey:
        q = quantise(personality)
        c, e, a = (round(q.weight(t) * 100) for t in TRAITS)
        return (c, e, a, normalise(action_text))

    def _predict(self, keys: Sequence[CacheKey]) -> list[BehaviourParameters]:
        """Uncached forward pass over a batch of keys."""
        import torch

        texts = [personality_text(Personality(c / 100, e / 100, a / 100)) for c, e, a, _ in keys]
        actions = [k[3] for k in keys]
        inputs = self._tokenizer(  # type: ignore[operator]
            texts, actions, padding=True, truncation="only_second", max_length=self._max_length,
            return_tensors="pt", return_token_type_ids=True)
        args = (inputs["input_ids"], inputs["attention_mask"], inputs["token_type_ids"])
        with torch.inference_mode():
            if len(keys) == 1 and self._single is not None:
                graph, heads = self._single
                outputs = dict(zip(heads, graph(*args), strict=True))  # type: ignore[operator]
            else:
                outputs = self._model(*args)  # type: ignore[operator]
        return [self._schema.decode(outputs, row) for row in range(len(keys))]

    def _remember(self, key: CacheKey, value: BehaviourParameters) -> None:
        if self.cache_size <= 0:
            return
        self._cache[key] = value
        self._cache.move_to_end(key)
        while len(self._cache) > self.cache_size:
            self._cache.popitem(last=False)

    def parameters(self, personality: Personality, action_text: str) -> BehaviourParameters:
        """Behavioural parameters for one action (cached per personality and action)."""
        return self.parameters_batch([(personality, action_text)])[0]

    def parameters_batch(self, requests: Sequence[tuple[Personality, str]], *,
                         batch_size: int = 64) -> list[BehaviourParameters]:
        """Many requests at once: cache hits are free, misses share forward passes."""
        for personality, text in requests:
            check_input(personality, text)
        self.setup()
        keys = [self._key(p, t) for p, t in requests]
        results: dict[CacheKey, BehaviourParameters] = {}
        with self._lock:
            for key in keys:
                if key in self._cache:
                    self._cache.move_to_end(key)
                    results[key] = self._cache[key]
        missing = list(dict.fromkeys(k for k in keys if k not in results))
        self.cache_hits += len(keys) - len(missing)
        self.cache_misses += len(missing)
        for start in range(0, len(missing), batch_size):
            chunk = missing[start:start + batch_size]
            for key, value in zip(chunk, self._predict(chunk), strict=True):
                results[key] = value
        with self._lock:
            for key in missing:
                self._remember(key, results[key])
        return [results[k] for k in keys]

    def predict_uncached(self, personality: Personality, action_text: str) -> BehaviourParameters:
        """One forward pass ignoring the cache (what the latency bench measures)."""
        check_input(personality, action_text)
        self.setup()
        return self._predict([self._key(personality, action_text)])[0]

    def clear_cache(self) -> None:
        """Forget cached results (e.g. between bench phases)."""
        with self._lock:
            self._cache.clear()
