"""studyapp's modules import one another one way only: no cycles, function-local imports counted.

Services reach Celery tasks by name (``studyapp.infra.queue``), so not even tasks ⇄ services is
an exception: the graph is checked with no exceptions at all.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = "studyapp"


def modules(package: str = PACKAGE) -> dict[str, Path]:
    """Dotted name → file, migrations left out (they are generated and import nothing of ours)."""
    found: dict[str, Path] = {}
    for path in (ROOT / package).rglob("*.py"):
        if "migrations" in path.parts:
            continue
        dotted = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        found[dotted.removesuffix(".__init__")] = path
    return found


def import_graph(mods: dict[str, Path]) -> dict[str, set[str]]:
    """Edges from each module to the package's modules it imports, anywhere in its body."""

    def resolve(name: str) -> str | None:
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    edges: dict[str, set[str]] = defaultdict(set)
    for mod, path in mods.items():
        package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text())):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = package.split(".")
                    base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
                # ``from pkg import sub`` depends on the submodule; ``from mod import name`` on the module
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base for a in node.names]
            for target in filter(None, map(resolve, targets)):
                if target != mod:
                    edges[mod].add(target)
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in sorted(edges.get(node, ())):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(set(edges) | {t for ts in edges.values() for t in ts}):
        if node not in index:
            visit(node)
    return found


def test_studyapp_has_no_import_cycles():
    assert cycles(import_graph(modules())) == []


def test_function_local_imports_count(tmp_path, monkeypatch):
    """A cycle hidden inside a function body is still a cycle."""
    pkg = tmp_path / "fakepkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from fakepkg import b\n")
    (pkg / "b.py").write_text("def later():\n    from fakepkg.a import x\n")
    monkeypatch.setattr(__import__(__name__), "ROOT", tmp_path, raising=False)
    mods = {"fakepkg": pkg / "__init__.py", "fakepkg.a": pkg / "a.py", "fakepkg.b": pkg / "b.py"}
    assert cycles(import_graph(mods)) == [["fakepkg.a", "fakepkg.b"]]


def test_benchmarks_are_never_imported_by_production_code():
    """Load and benchmark tools live in studyapp.bench; only the bench command reaches them (by name)."""
    mods = modules()
    edges = import_graph(mods)
    offenders = sorted(f"{m} → {t}" for m, ts in edges.items() if not m.startswith("studyapp.bench")
                       for t in ts if t.startswith("studyapp.bench"))
    assert offenders == []
