"""Instruments as data: the dataclasses an instrument file becomes, and the registry that loads them.

Adding a questionnaire is a data change (a new TOML file in ``questionnaires/data/``), never a code
change. This module is pure Python (no Django) so scoring and the command can use it anywhere.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any, Literal

DATA_DIR = Path(__file__).resolve().parent / "data"
Kind = Literal["likert", "differential", "text"]
KINDS: tuple[str, ...] = ("likert", "differential", "text")

UNKNOWN_INSTRUMENT = "There is no instrument called {name!r}; known: {known}."
UNKNOWN_LANGUAGE = "Instrument {name!r} has no {lang!r} version; available: {available}."
BAD_INSTRUMENT = "Instrument file {path}: {problem}"


class InstrumentError(ValueError):
    """An instrument file is malformed, or an unknown instrument/language was asked for."""


@dataclass(frozen=True)
class Item:
    """One question. ``trait`` is None for the attention check; ``expect`` is its instructed answer."""

    id: str
    kind: Kind
    trait: str | None = None
    reverse: bool = False
    text: Mapping[str, str] = field(default_factory=dict)
    left: Mapping[str, str] = field(default_factory=dict)
    right: Mapping[str, str] = field(default_factory=dict)
    expect: int | None = None
    max_length: int = 5000

    @property
    def is_attention(self) -> bool:
        """An attention check is scored on whether its answer is the instructed one, not on a trait."""
        return self.expect is not None

    def wording(self, lang: str) -> str:
        """The single-line text shown for the item (a differential shows its two anchors)."""
        if self.kind == "differential":
            return f"{self.left.get(lang, '')} – {self.right.get(lang, '')}"
        return self.text.get(lang, "")


@dataclass(frozen=True)
class Scale:
    """A reported score: the mean of its items, each possibly reversed for this scale."""

    id: str
    label: Mapping[str, str]
    items: tuple[tuple[str, bool], ...]


@dataclass(frozen=True)
class Instrument:
    """A questionnaire: its wording per language, its items, answer scale and scoring."""

    id: str
    kind: Kind
    languages: tuple[str, ...]
    title: Mapping[str, str]
    stem: Mapping[str, str]
    items: tuple[Item, ...]
    scales: tuple[Scale, ...] = ()
    shuffle: bool = False
    low: int = 1
    high: int = 5
    point_labels: Mapping[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def item_ids(self) -> tuple[str, ...]:
        """Item ids in published order (the export and the command use this order)."""
        return tuple(i.id for i in self.items)

    def item(self, item_id: str) -> Item:
        """The item with this id (KeyError when unknown: callers turn it into their own message)."""
        for it in self.items:
            if it.id == item_id:
                return it
        raise KeyError(item_id)

    def has_item(self, item_id: str) -> bool:
        """Whether ``item_id`` belongs to this instrument."""
        return any(it.id == item_id for it in self.items)

    def check_language(self, lang: str) -> str:
        """``lang`` if this instrument has it, else an error naming the available ones."""
        if lang not in self.languages:
            raise InstrumentError(
                UNKNOWN_LANGUAGE.format(name=self.id, lang=lang, available=", ".join(self.languages))
            )
        return lang

    def as_data(self, lang: str, texts: Mapping[str, str] | None = None) -> dict[str, Any]:
        """The JSON-safe form the ``instrument show --json`` command prints."""
        self.check_language(lang)
        texts = texts or {}
        return {
            "id": self.id,
            "kind": self.kind,
            "language": lang,
            "title": self.title.get(lang, ""),
            "stem": self.stem.get(lang, ""),
            "scale": {"min": self.low, "max": self.high, "labels": list(self.point_labels.get(lang, ()))}
            if self.kind != "text" else None,
            "items": [
                {
                    "id": it.id,
                    "trait": it.trait,
                    "reverse": it.reverse,
                    "text": texts.get(it.id, it.wording(lang)),
                    **({"expect": it.expect} if it.expect is not None else {}),
                }
                for it in self.items
            ],
            "scales": [{"id": s.id, "items": [[i, r] for i, r in s.items]} for s in self.scales],
        }


def _problem(path: Path, problem: str) -> InstrumentError:
    return InstrumentError(BAD_INSTRUMENT.format(path=path.name, problem=problem))


def _parse(path: Path, raw: Mapping[str, Any]) -> Instrument:
    kind = raw.get("kind")
    if kind not in KINDS:
        raise _problem(path, f"kind must be one of {KINDS}, got {kind!r}")
    languages = tuple(raw.get("languages", ()))
    if not languages:
        raise _problem(path, "no languages")
    scale = raw.get("scale", {})
    low, high = int(scale.get("min", 1)), int(scale.get("max", 5))
    items = []
    for r in raw.get("items", []):
        item = Item(
            id=r["id"], kind=kind, trait=r.get("trait"), reverse=bool(r.get("reverse", False)),
            text=dict(r.get("text", {})), left=dict(r.get("left", {})), right=dict(r.get("right", {})),
            expect=r.get("expect"), max_length=int(r.get("max_length", 5000)),
        )
        for lang in languages:
            if not item.wording(lang).strip(" –"):
                raise _problem(path, f"item {item.id} has no {lang} text")
        if item.expect is not None and not low <= item.expect <= high:
            raise _problem(path, f"item {item.id} expects {item.expect}, outside {low}..{high}")
        items.append(item)
    ids = [i.id for i in items]
    if not ids or len(set(ids)) != len(ids):
        raise _problem(path, "item ids must be present and unique")
    scales = tuple(
        Scale(id=s["id"], label=dict(s.get("label", {})), items=tuple((i, bool(rev)) for i, rev in s["items"]))
        for s in raw.get("scales", [])
    )
    for s in scales:
        for item_id, _ in s.items:
            if item_id not in ids:
                raise _problem(path, f"scale {s.id} names unknown item {item_id}")
    labels = {lang: tuple(v) for lang, v in scale.get("labels", {}).items()}
    for lang, v in labels.items():
        if len(v) != high - low + 1:
            raise _problem(path, f"{lang} scale labels must number {high - low + 1}")
    return Instrument(
        id=raw["id"], kind=kind, languages=languages, title=dict(raw.get("title", {})),
        stem=dict(raw.get("stem", {})), items=tuple(items), scales=scales,
        shuffle=bool(raw.get("shuffle", False)), low=low, high=high, point_labels=labels,
    )


def load_file(path: Path) -> Instrument:
    """Parse and validate one instrument file (errors name the file and the problem)."""
    with path.open("rb") as fh:
        raw = tomllib.load(fh)
    if raw.get("id") != path.stem:
        raise _problem(path, f"id {raw.get('id')!r} must equal the file name {path.stem!r}")
    return _parse(path, raw)


@cache
def registry(directory: Path = DATA_DIR) -> Mapping[str, Instrument]:
    """Every instrument in the data directory, by id (loaded once per process)."""
    return {p.stem: load_file(p) for p in sorted(directory.glob("*.toml"))}


def get_instrument(name: str) -> Instrument:
    """The instrument called ``name``, or an error listing the known ones."""
    known = registry()
    try:
        return known[name]
    except KeyError as exc:
        raise InstrumentError(UNKNOWN_INSTRUMENT.format(name=name, known=", ".join(sorted(known)))) from exc


def researcher_label(name: str) -> str:
    """How the dashboard names an instrument: its id (as in exports) and the title participants read."""
    return f"{name} — {get_instrument(name).title.get('en', name)}"


# What a study asks after each session unless it selects otherwise (the paper's questionnaire).
DEFAULT_INSTRUMENTS: tuple[str, ...] = ("bfi10", "open_impression")
