"""axe-core's WCAG 2.1 AA rules run on a page the browser tests reach (axe from npm, node_modules/).

``make setup`` installs the pinned axe-core with ``npm ci``; the script is read from disk and
injected into the page, never fetched from the internet. The 3D view's iframe (the viser client,
a third-party bundle served by the worker) is left out: its own accessibility is the viewer's, the
frame itself (its title) is checked with the page.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
AXE_JS = ROOT / "node_modules" / "axe-core" / "axe.min.js"
TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
MISSING = "axe-core is not installed: run `make setup` (npm ci puts it in node_modules/axe-core)"

RUN = """async (tags) => {
  const r = await axe.run({ exclude: [["#live-viewer"]] }, { runOnly: { type: "tag", values: tags },
                                                            iframes: false, resultTypes: ["violations"] });
  return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map((n) => ({ target: n.target.join(" "), summary: n.failureSummary })) }));
}"""


def violations(page: Any) -> list[dict[str, Any]]:
    """axe's WCAG 2.1 A/AA violations on the page as it is now (an empty list when it passes)."""
    if not AXE_JS.exists():
        pytest.fail(MISSING)
    if not page.evaluate("typeof window.axe !== 'undefined'"):
        page.add_script_tag(path=str(AXE_JS))
    return page.evaluate(RUN, TAGS)


def describe(found: list[dict[str, Any]]) -> str:
    """The violations as a researcher reads them: rule, impact, what to fix, where."""
    lines = []
    for v in found:
        lines.append(f"{v['id']} ({v['impact']}): {v['help']}")
        lines.extend(f"    at {n['target']}: {n['summary']}" for n in v["nodes"])
    return "\n".join(lines)


class AxeLog:
    """Every page checked in a test and what axe said, kept in test-artifacts/e2e/ for the report."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.pages: dict[str, list[dict[str, Any]]] = {}

    def check(self, page: Any, name: str) -> None:
        """Run axe on the page; fail (printing every violation) when it finds one."""
        found = violations(page)
        self.pages[name] = found
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.path.write_text(json.dumps(self.pages, indent=1))
        print(f"axe {name}: {len(found)} violation(s)")
        assert not found, f"axe-core WCAG 2.1 AA violations on the {name} page ({page.url}):\n{describe(found)}"
