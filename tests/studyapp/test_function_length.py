"""No function in studyapp is longer than 50 lines: each reads as one step, named after what it does."""

from __future__ import annotations

import ast
from pathlib import Path

STUDYAPP = Path(__file__).resolve().parents[2] / "studyapp"
MAX_LINES = 50


def long_functions(root: Path = STUDYAPP) -> list[str]:
    """``file:function (lines)`` for every def longer than MAX_LINES (migrations are generated)."""
    found = []
    for path in sorted(root.rglob("*.py")):
        if "migrations" in path.parts:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_LINES:
                    found.append(f"{path.relative_to(root)}:{node.name} ({lines})")
    return found


def test_no_function_over_fifty_lines():
    assert long_functions() == []


def test_the_check_measures_from_def_to_last_line(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_LINES))
    (tmp_path / "m.py").write_text(f"def long():\n{body}\n")
    assert long_functions(tmp_path) == [f"m.py:long ({MAX_LINES + 1})"]
