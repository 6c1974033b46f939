"""questionnaires/ may import Django only: the arrow points studyapp → questionnaires, never back."""

from __future__ import annotations

import ast
from pathlib import Path

QUESTIONNAIRES = Path(__file__).resolve().parents[2] / "questionnaires"
FORBIDDEN = ("studyapp", "robot", "cognition")


def _imported_names(path: Path) -> list[str]:
    tree = ast.parse(path.read_text())
    names: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            names.append(node.module or "")
    return names


def test_questionnaires_never_import_the_study_app():
    sources = [p for p in QUESTIONNAIRES.rglob("*.py") if "migrations" not in p.parts]
    assert len(sources) > 5  # the package was found
    offenders = [
        f"{path.relative_to(QUESTIONNAIRES)} imports {name}"
        for path in sources for name in _imported_names(path)
        if name.split(".")[0] in FORBIDDEN
    ]
    assert offenders == []


def test_the_study_app_registers_itself_as_the_questionnaires_host():
    from questionnaires import host
    from studyapp.journey.questionnaire_host import StudyQuestionnaireHost

    assert isinstance(host.host(), StudyQuestionnaireHost)
