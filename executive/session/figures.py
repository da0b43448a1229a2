"""Pictures of what was learned: influence diagrams and behaviour trees, drawn with networkx + matplotlib.

No Graphviz binary is needed (none is installed here, and py_trees' own `render_dot_tree` calls it):
diagrams are laid out in layers (features by their depth in the feature graph, then the decision, then
the value node) and the behaviour tree top-down from py_trees' own dot description, so the picture
shows the same nodes, shapes and colours py_trees would give it. Each diagram of a policy gets a panel
of its own, titled with its name (a subtask with its parameters: `fetch_put(A, B)`).
"""

from __future__ import annotations

import io
import textwrap
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; never a window
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402

plt.rcParams["svg.fonttype"] = "none"  # SVG text stays text: searchable, selectable, smaller

FORMATS = ("svg", "png")
_COLOURS = {"chance": "#cfe2ff", "decision": "#ffd59e", "value": "#c7f0c2"}
_SHAPES = {"chance": "o", "decision": "s", "value": "D"}


def _layers(g: nx.DiGraph) -> dict[str, int]:
    """Chance nodes by longest path from a root of the feature graph; the decision and value after them."""
    kinds = nx.get_node_attributes(g, "kind")
    chance = g.subgraph([n for n, k in kinds.items() if k == "chance"])
    depth: dict[str, int] = {}
    for n in nx.topological_sort(chance):
        preds = list(chance.predecessors(n))
        depth[n] = 1 + max(depth[p] for p in preds) if preds else 0
    top = max(depth.values(), default=-1)
    for n, k in kinds.items():
        if k == "decision":
            depth[n] = top + 1
        elif k == "value":
            depth[n] = top + 2
    return depth


def draw_diagram(ax, diagram, title: str) -> None:
    """One influence diagram on `ax`: ellipses = features, box = decision, diamond = utility."""
    g = diagram.graph
    layer = _layers(g)
    nx.set_node_attributes(g, layer, "layer")
    pos = nx.multipartite_layout(g, subset_key="layer", align="vertical")
    kinds = nx.get_node_attributes(g, "kind")
    nx.draw_networkx_edges(g, pos, ax=ax, arrows=True, arrowsize=12, edge_color="#555", node_size=1800,
                           connectionstyle="arc3,rad=0.08")
    for kind in ("chance", "decision", "value"):
        nodes = [n for n in g if kinds[n] == kind]
        nx.draw_networkx_nodes(g, pos, nodelist=nodes, ax=ax, node_color=_COLOURS[kind], node_shape=_SHAPES[kind],
                               node_size=1800, edgecolors="#333")
    labels = {n: "\n".join(textwrap.wrap(str(n), 10)) for n in g}
    nx.draw_networkx_labels(g, pos, labels, ax=ax, font_size=7)
    options = list(diagram.options)
    shown = ", ".join(options[:8]) + (f", … ({len(options)} options)" if len(options) > 8 else "")
    ax.set_title(title, fontsize=10, fontweight="bold")
    ax.text(0.5, -0.04, "\n".join(textwrap.wrap("options: " + shown, 70)), transform=ax.transAxes,
            ha="center", va="top", fontsize=6.5, color="#333")
    ax.margins(0.15)
    ax.set_axis_off()


def diagrams_figure(diagrams: Mapping[str, object], titles: Mapping[str, str] | None = None):
    """A figure with one panel per diagram (the task's first), each named."""
    titles = titles or {}
    n = len(diagrams)
    cols = min(n, 2)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(6.5 * cols, 4.6 * rows), squeeze=False)
    for ax, (name, diagram) in zip(axes.flat, diagrams.items()):
        draw_diagram(ax, diagram, titles.get(name, name))
    for ax in list(axes.flat)[n:]:
        ax.set_axis_off()
    fig.tight_layout()
    return fig


def tree_graph(root) -> nx.DiGraph:
    """The behaviour tree as py_trees describes it (`py_trees.display.dot_tree`): nodes with their
    label, shape and fill colour, edges parent → child in order."""
    import py_trees

    dot = py_trees.display.dot_tree(root)
    g = nx.DiGraph()

    def unq(s: str) -> str:
        return s[1:-1] if len(s) >= 2 and s[0] == s[-1] == '"' else s

    def walk(graph) -> None:
        for node in graph.get_nodes():
            name = unq(node.get_name())
            if name in ("graph", "node", "edge"):
                continue
            attrs = node.get_attributes()
            label = unq(str(attrs.get("label", name))).replace("\u24c2", "(memory)")  # py_trees' Ⓜ: no glyph here
            g.add_node(name, label=label, shape=unq(str(attrs.get("shape", "box"))),
                       fill=unq(str(attrs.get("fillcolor", "white"))))
        for edge in graph.get_edges():
            g.add_edge(unq(edge.get_source()), unq(edge.get_destination()))
        for sub in graph.get_subgraphs():
            walk(sub)

    walk(dot)
    return g


def tree_dot(root) -> str:
    import py_trees
    return py_trees.display.dot_tree(root).to_string()


def _tree_layout(g: nx.DiGraph) -> dict[str, tuple[float, float]]:
    roots = [n for n in g if g.in_degree(n) == 0]
    pos: dict[str, tuple[float, float]] = {}
    x = [0.0]

    def place(n: str, depth: int) -> float:
        kids = list(g.successors(n))
        if not kids:
            pos[n] = (x[0], -depth)
            x[0] += 1.0
        else:
            xs = [place(k, depth + 1) for k in kids]
            pos[n] = ((xs[0] + xs[-1]) / 2, -depth)
        return pos[n][0]

    for r in roots:
        place(r, 0)
    return pos


_MARKERS = {"box": "s", "ellipse": "o", "octagon": "8", "note": "s", "parallelogram": "h"}
_FILLS = {"orange": "#ffb347", "cyan": "#8ee5ee", "gold": "#ffd700", "ghostwhite": "#f4f4ff", "white": "#ffffff"}


def tree_figure(root, title: str = "behaviour tree"):
    g = tree_graph(root)
    pos = _tree_layout(g)
    leaves = sum(1 for n in g if g.out_degree(n) == 0)
    depth = 1 + max((-y for _x, y in pos.values()), default=0)
    fig, ax = plt.subplots(figsize=(max(6.0, 1.15 * leaves), max(3.0, 1.2 * depth)))
    nx.draw_networkx_edges(g, pos, ax=ax, arrows=False, edge_color="#666")
    for n, data in g.nodes(data=True):
        nx.draw_networkx_nodes(g, pos, nodelist=[n], ax=ax, node_shape=_MARKERS.get(data["shape"], "s"),
                               node_color=_FILLS.get(data["fill"], data["fill"]), node_size=1500, edgecolors="#333")
    labels = {n: "\n".join(textwrap.wrap(d["label"], 11)) for n, d in g.nodes(data=True)}
    nx.draw_networkx_labels(g, pos, labels, ax=ax, font_size=6.5)
    ax.set_title(title, fontsize=10, fontweight="bold")
    ax.margins(0.06)
    ax.set_axis_off()
    fig.tight_layout()
    return fig


def save(fig, path: str | Path | None, fmt: str) -> bytes:
    """Writes the figure as `fmt` to `path` (or returns the bytes when `path` is None) and closes it."""
    if fmt not in FORMATS:
        raise ValueError(f"picture format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=110, bbox_inches="tight", metadata={"Date": None} if fmt == "svg" else None)
    plt.close(fig)
    data = buf.getvalue()
    if path is not None:
        Path(path).write_bytes(data)
    return data


def run_tree(library, task: str, instructor: str | None = None):
    """The behaviour tree an autonomous run of `task` ticks (its Decide node over the task's policy),
    built on a world of the task's scenario; (root, world) — the caller closes the world."""
    from executive.hw.world import World
    from executive.scenario import load_scenario
    from executive.session.execution import ExecutionSession
    from executive.session.learning import load_policy

    policy = load_policy(library, task, instructor=instructor)
    world = World(load_scenario(task))
    session = ExecutionSession(world, policy, None, task=task, scenario=task)
    return session.runner.root, world
