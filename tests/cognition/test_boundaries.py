"""cognition/ is a pure library: it never imports Django, Celery, Channels, PyBullet, viser or our apps."""

from __future__ import annotations

import ast
from pathlib import Path

COGNITION = Path(__file__).resolve().parents[2] / "cognition"
FORBIDDEN = ("django", "celery", "channels", "pybullet", "viser", "studyapp", "questionnaires", "robot")


def imported_names(path: Path) -> list[str]:
    """Every module a file imports, at module level or inside functions."""
    names: list[str] = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and not node.level:
            names.append(node.module or "")
    return names


def test_cognition_imports_no_framework_simulator_or_app():
    offences = [f"{path.relative_to(COGNITION)} imports {name}"
                for path in sorted(COGNITION.rglob("*.py"))
                for name in imported_names(path) if name.split(".")[0] in FORBIDDEN]
    assert offences == []


def test_the_check_sees_function_level_imports(tmp_path):
    """The guard is only worth something if a hidden import inside a function fails it."""
    sneaky = tmp_path / "sneaky.py"
    sneaky.write_text("def f():\n    import django.db\n    from pybullet import connect\n")
    assert imported_names(sneaky) == ["django.db", "pybullet"]
