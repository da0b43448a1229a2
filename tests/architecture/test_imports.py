"""The house's rules, checked on the source: no import cycle, and no import that runs up the layers.

Every `import` in `executive/` counts, also those inside functions (a cycle hidden behind a
function-level import is still a cycle); imports under `if TYPE_CHECKING:` count for the layer rules
only, since they never run. The allowed arrows are DESIGN.md's layer table as docs/architecture.md
records it; a new package must be added here deliberately.
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[2] / "executive"
PURE = {"vocabulary", "language", "errors"}
#: which parts of the product each part may import (besides itself)
ALLOWED: dict[str, set[str]] = {
    "vocabulary": set(),
    "errors": set(),
    "language": {"vocabulary", "errors"},
    "scenario": PURE,
    "hw": PURE | {"scenario"},
    "skills": PURE | {"scenario", "hw"},
    "domains": PURE | {"scenario", "hw", "skills"},
    "decision": PURE,
    "memory": PURE,
    "link": PURE,
    "bt": PURE | {"scenario", "hw", "skills", "decision.policy"},
    "gui": PURE | {"link"},
    "session": PURE | {"scenario", "hw", "skills", "domains", "decision", "memory", "link", "bt"},
    "commands": PURE | {"scenario", "hw", "skills", "domains", "decision", "memory", "link", "bt", "session",
                        "gui"},
    "cli": PURE | {"commands"},
    "__main__": {"cli"},
    "__init__": set(),
}


def module_name(path: Path) -> str:
    parts = ["executive", *path.relative_to(ROOT).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def resolve(name: str) -> str | None:
    """The product module an imported name lands in (the longest known prefix), or None if external."""
    while name:
        if name in MODULES:
            return name
        name = name.rpartition(".")[0]
    return None


def _type_checking_lines(tree: ast.Module) -> set[int]:
    lines: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in node.body:
                lines.update(range(sub.lineno, (sub.end_lineno or sub.lineno) + 1))
    return lines


def imports(mod: str) -> list[tuple[str, int, bool]]:
    """(imported product module, line, runs at run time) for every import statement in `mod`."""
    path = MODULES[mod]
    tree = ast.parse(path.read_text(), str(path))
    typing_only = _type_checking_lines(tree)
    package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            names = [f"{base}.{a.name}" for a in node.names]
        for name in names:
            target = resolve(name) if name.startswith("executive") else None
            if target and target != mod:
                found.append((target, node.lineno, node.lineno not in typing_only))
    return found


def part(mod: str) -> str:
    """The layer a module belongs to: its first component under `executive` (`hw`, `session`, …)."""
    rest = mod.split(".")[1:]
    return rest[0] if rest else "__init__"


def test_the_walk_sees_the_product():
    """Guards the test itself: it must find the layers and their real imports."""
    assert {"hw", "skills", "bt", "decision", "memory", "link", "session", "commands"} <= {part(m) for m in MODULES}
    assert any(t == "executive.hw.world" for t, _, _ in imports("executive.session.daemon"))
    assert not _allowed("executive.decision.learn", "executive.hw.world")
    assert not _allowed("executive.hw.world", "executive.session.daemon")
    assert not _allowed("executive.bt.decide", "executive.decision.learn")  # bt sees decision.policy only
    assert _allowed("executive.bt.decide", "executive.decision.policy")


def test_no_import_cycle():
    graph = nx.DiGraph()
    graph.add_nodes_from(MODULES)
    for mod in MODULES:
        for target, _, runtime in imports(mod):
            if runtime:
                graph.add_edge(mod, target)
    cycles = [sorted(c) for c in nx.strongly_connected_components(graph) if len(c) > 1]
    assert not cycles, "import cycles (each set imports itself round): " + "; ".join(" ⇄ ".join(c) for c in cycles)


def _allowed(source: str, target: str) -> bool:
    src, dst = part(source), part(target)
    if src == dst:
        return True
    allowed = ALLOWED.get(src)
    if allowed is None:
        pytest.fail(f"{source}: the layer '{src}' is not in the table of tests/architecture/test_imports.py")
    if dst == "__init__":  # the package's own __init__ holds only metadata
        return True
    sub = ".".join(target.split(".")[1:3])
    return dst in allowed or sub in allowed


def test_no_upward_or_sideways_import():
    bad = [f"{MODULES[m].relative_to(ROOT.parent)}:{line} imports {t}"
           for m in MODULES for t, line, _ in imports(m) if not _allowed(m, t)]
    assert not bad, "imports that break the layer rules of docs/architecture.md:\n" + "\n".join(bad)


def test_the_product_never_imports_the_studies_or_the_tests():
    bad = []
    for mod, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and not node.level:
                names = [node.module or ""]
            else:
                continue
            bad += [f"{mod}:{node.lineno} {n}" for n in names if n.split(".")[0] in ("studies", "tests", "bench")]
    assert not bad, bad
