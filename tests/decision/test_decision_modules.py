"""The decision layer's modules form no circle and hide none behind function-level imports, and
it imports nothing from the layers above it (DESIGN.md: never hw, bt, session, ...)."""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

import executive.decision

PKG = Path(executive.decision.__file__).parent
ALLOWED_OUTSIDE = {"executive.vocabulary", "executive.language"}


def _imports(path: Path) -> tuple[set[str], list[tuple[int, str]]]:
    """(sibling modules imported at module level, imports found inside functions or classes)."""
    tree = ast.parse(path.read_text())
    top, nested = set(), []
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            if node not in tree.body:
                nested.append((node.lineno, ast.unparse(node)))
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                top.update([node.module] if node.module else [a.name for a in node.names])
            elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("executive"):
                top.add(node.module)
    return top, nested


def test_no_circle_and_no_hidden_import_among_the_decision_modules():
    graph = nx.DiGraph()
    for path in PKG.glob("*.py"):
        name = path.stem
        top, nested = _imports(path)
        assert not nested, f"{path.name} imports inside a function: {nested}"
        for dep in top:
            if dep.startswith("executive."):
                assert dep in ALLOWED_OUTSIDE or dep.startswith("executive.decision"), f"{path.name} imports {dep}"
                continue
            graph.add_edge(name, dep)
    graph.remove_nodes_from(["__init__"])
    assert graph.number_of_edges() > 20  # the walk saw the real imports
    cycles = list(nx.simple_cycles(graph))
    assert not cycles, cycles
