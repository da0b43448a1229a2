"""The study report: the four studies' results as plots next to the seed's numbers, in one HTML page.

Everything is read from a task library, so the report shows what the robot actually learned and did:

- a fresh report runs the product's own Hanoi study first (`executive demo hanoi`'s flow: the daemon,
  the 20 study demonstrations over Zenoh, 27 runs, corrections, 27 runs) into `DIR/library`;
- `--from-library LIB` reads a library the studies produced (risotto and table setting need the
  scripted instructors of `studies/`, which the product does not ship; see docs/replay.md).

A figure whose records are not in the library says so, with how to produce them, instead of
inventing numbers. `report.json` holds every number the page shows.
"""

from __future__ import annotations

import html
import json
import sys
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

from executive.memory import Library
from executive.session.hanoi_codes import ALL_CODES, code_from_state

Say = Callable[[str], None]

#: the seed's numbers each figure is shown next to (seed text, chapters 4 and 6)
SEED = {
    "fig_4_3": "Figure 4.3: instances of action series of lengths 1–8 from 31 instructors, 77 instructions each on"
               " average; repetition falls off with length, which bounds Algorithm 4.3's window to 2–4 actions.",
    "fig_6_4": "Section 6.1.4: the diagram learned from 20 demonstrations (18 optimal, 2 deviating) solved the 8"
               " optimal-path states and 3 of the 4 alternative states (11 of 27); LLM was ambiguous (conflicting"
               " demonstrations); unseen states were unknown (15). With additional training it solved every valid state.",
    "fig_6_5": "Figure 6.5: the Bayesian network and influence diagram learned for the Towers of Hanoi: the disks'"
               " pegs inform the decision; the value node hangs on the decision.",
    "fig_6_11": "Figure 6.11: the first twelve instructions of all the risotto teachers; edges are labelled with"
                " their number of occurrences; the highlighted path is the one most instructors took.",
    "fig_6_12": "Figure 6.12: abbreviated hierarchical influence diagrams for the risotto task (fetch, pour,"
                " chop, stir … as subtasks of the task).",
    "corrections": "Section 6.3.2: one round of corrections during autonomous execution of the risotto task took"
                   " 11.4 minutes and 21 corrections; after it the robot executed the task correctly.",
    "transfer": "Section 6.4.2: with previously learned tasks instructors used 54 instructions on average (s.d."
                " 12.3) and took 21 min (s.d. 3.1); without them 29.4 min (s.d. 4.3); fetch was used about 8 times"
                " per instructor.",
    "timings": "The seed reports 27 s to learn the Hanoi network's structure; bench/ measures this machine.",
}


def _say_err(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


class Progress:
    """A one-line progress bar on stderr for the long steps (a person waits for them)."""

    def __init__(self, what: str, total: int, say: Say = _say_err) -> None:
        self.what, self.total, self.n, self.t0 = what, max(total, 1), 0, time.monotonic()
        self.tty = sys.stderr.isatty()

    def step(self, note: str = "") -> None:
        self.n += 1
        filled = round(20 * self.n / self.total)
        line = f"{self.what} [{'#' * filled}{'.' * (20 - filled)}] {self.n}/{self.total} {note}"
        if self.tty:
            print("\r" + line[:100].ljust(100), end="" if self.n < self.total else "\n", file=sys.stderr, flush=True)
        elif self.n == self.total or self.n % max(1, self.total // 10) == 0:
            print(line, file=sys.stderr, flush=True)


# -- numbers from the library ------------------------------------------------------------------------------

def action_series(library: Library, task: str) -> list[dict] | None:
    from executive.decision import histogram
    from executive.session.learning import demonstrations
    demos = demonstrations(library, task)
    return [r.to_json() for r in histogram(demos)] if demos else None


def _outcome(record) -> str:
    helps = [e for e in record.events if e["kind"] == "help"]
    if helps:
        return str(helps[0]["data"].get("reason"))
    return "solved" if record.summary.get("outcome") == "success" and record.summary.get("goal_reached") else \
        str(record.summary.get("reason") or record.summary.get("outcome") or "unfinished")


def hanoi_states(library: Library) -> dict | None:
    """Figure 6.4: for each of the 27 start codes, the first run from it (before repair) and the last
    (after repair): solved, ambiguous or unknown_state."""
    runs = [r for r in library.executions("hanoi") if not r.meta.get("continues")]
    by_code: dict[str, list] = {}
    for r in runs:
        try:
            by_code.setdefault(code_from_state(r.initial_state), []).append(r)
        except ValueError:
            continue
    if not by_code:
        return None
    before = {c: _outcome(by_code[c][0]) if c in by_code else "not run" for c in ALL_CODES}
    after = {c: _outcome(by_code[c][-1]) if c in by_code else "not run" for c in ALL_CODES}
    return {"before": before, "after": after, "counts_before": dict(Counter(before.values())),
            "counts_after": dict(Counter(after.values()))}


def corrections_per_run(library: Library) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for r in library.executions():
        out.setdefault(r.task, []).append({
            "id": r.id, "corrections": sum(1 for e in r.events if e["kind"] == "correction"),
            "help": sum(1 for e in r.events if e["kind"] == "help"), "steps": len(r.steps),
            "outcome": r.summary.get("outcome"), "goal_reached": r.summary.get("goal_reached")})
    return out


def instruction_graph(library: Library, task: str = "risotto", first: int = 12) -> dict | None:
    """Figure 6.11: the first `first` instructions of every instructor's demonstration of `task`, as a
    graph of consecutive instructions with occurrence counts, and the path most instructors took."""
    demos = [d for d in library.demonstrations(task, complete_only=True)]
    seqs = []
    for d in demos:
        seq = [s.instruction for s in d.steps if s.chosen_by == "instructor" and s.result == "success"
               and s.instruction != "done"][:first]
        if seq:
            seqs.append({"instructor": d.instructor, "instructions": seq})
    if not seqs:
        return None
    edges = Counter((a, b) for s in seqs for a, b in zip(["start"] + s["instructions"], s["instructions"]))
    path, node = [], "start"
    for _ in range(first):
        nxt = sorted(((n, b) for (a, b), n in edges.items() if a == node), key=lambda x: (-x[0], x[1]))
        if not nxt:
            break
        node = nxt[0][1]
        path.append(node)
    return {"instructors": len(seqs), "edges": [[a, b, n] for (a, b), n in sorted(edges.items())],
            "common_path": path, "sequences": seqs}


def hierarchy(library: Library, task: str = "risotto") -> dict | None:
    """Figure 6.12: the task's learned subtasks and what each one does."""
    from executive.session.learning import NothingToLearn, load_policy
    try:
        policy = load_policy(library, task)
    except (NothingToLearn, ValueError):
        return None
    subtasks = getattr(policy, "subtasks", {}) or {}
    calls = [o for o in policy.diagrams[task].options if "(" in o]
    return {"task": task, "subtasks": {s.signature: list(s.template) for s in subtasks.values()},
            "calls": calls, "options": len(policy.diagrams[task].options)}


def transfer(library: Library, task: str = "table_setting") -> dict | None:
    """Study 4 from the library: per demonstration of `task`, the instructions the instructor sent and
    the steps the robot took (the primitive instructions a teacher without the library would send)."""
    demos = library.demonstrations(task, complete_only=True)
    if not demos:
        return None
    rows = []
    for d in demos:
        sent = sum(1 for s in d.steps if s.chosen_by == "instructor" and s.instruction != "done")
        executed = sum(1 for s in d.steps if s.result in ("success", "failed") and s.instruction != "done")
        calls = len({(s.parent, i) for i, s in enumerate(d.steps) if s.parent and
                     (i == 0 or d.steps[i - 1].parent != s.parent)})
        rows.append({"id": d.id, "instructor": d.instructor, "with_library": sent, "without_library": executed,
                     "subtask_calls": calls})
    return {"task": task, "demonstrations": rows}


def timings(library: Library) -> dict:
    """Wall and simulated seconds per demonstration, and per execution (from the records)."""
    demos = [{"id": r.id, "task": r.task, "wall": r.summary.get("wall_time"), "sim": r.summary.get("sim_time")}
             for t in library.tasks() for r in library.demonstrations(t, complete_only=True)]
    execs = [{"id": r.id, "task": r.task, "wall": (r.finished - r.created) if r.finished else None,
              "sim": sum(s.sim_time for s in r.steps)} for r in library.executions()]
    return {"demonstrations": demos, "executions": execs}


def gather(library: Library) -> dict[str, Any]:
    tasks = library.tasks()
    return {"tasks": tasks,
            "fig_4_3": {t: rows for t in tasks if (rows := action_series(library, t))},
            "fig_6_4": hanoi_states(library),
            "fig_6_11": instruction_graph(library),
            "fig_6_12": hierarchy(library),
            "corrections": corrections_per_run(library),
            "transfer": transfer(library),
            "timings": timings(library)}


# -- plots ---------------------------------------------------------------------------------------------------

def _plt():
    from executive.session import figures  # noqa: F401  (sets the Agg backend and SVG text)
    import matplotlib.pyplot as plt
    return plt


def plot_series(data: dict[str, list[dict]]):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    width = 0.8 / max(len(data), 1)
    for i, (task, rows) in enumerate(sorted(data.items())):
        xs = [r["length"] + (i - (len(data) - 1) / 2) * width for r in rows]
        ax.bar(xs, [r["instances"] for r in rows], width=width, label=task)
    ax.set_xlabel("action series length")
    ax.set_ylabel("instances of recurring series")
    ax.set_title("Figure 4.3: instances per action-series length")
    ax.legend()
    fig.tight_layout()
    return fig


_COLOURS = {"solved": "#2e9d46", "ambiguous": "#f0a202", "unknown_state": "#c8c8c8", "not run": "#ffffff"}


def plot_hanoi_states(data: dict):
    """The 27 states as the seed's triangle (Sierpinski layout), coloured by outcome, before and after."""
    import networkx as nx

    from executive.session.hanoi_codes import apply_move, legal_moves, state_from_code
    plt = _plt()
    g = nx.Graph()
    for code in ALL_CODES:
        s = state_from_code(code)
        for m in legal_moves(s):
            g.add_edge(code, code_from_state(apply_move(s, m)))
    corner = {"L": (0.0, 0.0), "M": (1.0, 0.0), "R": (0.5, 0.866)}
    others = {"L": {"M": "R", "R": "M", "L": "L"}, "M": {"L": "R", "R": "L", "M": "M"},
              "R": {"L": "M", "M": "L", "R": "R"}}

    def place(code: str, w: float) -> tuple[float, float]:
        # the largest disk's peg picks the sub-triangle; inside it the other two pegs swap corners, so
        # the states one move apart across sub-triangles touch (the seed's triangle)
        if not code:
            return (0.0, 0.0)
        c, rest = code[0], "".join(others[code[0]][x] for x in code[1:])
        x, y = place(rest, w / 2)
        return (w * corner[c][0] + x, w * corner[c][1] + y)

    pos = {code: place(code, 4.0) for code in ALL_CODES}
    fig, axes = plt.subplots(1, 2, figsize=(11, 5))
    for ax, key, title in ((axes[0], "before", "learned diagram"), (axes[1], "after", "after corrections")):
        outcome = data[key]
        nx.draw_networkx_edges(g, pos, ax=ax, edge_color="#999")
        nx.draw_networkx_nodes(g, pos, ax=ax, node_size=620, edgecolors="#333",
                               node_color=[_COLOURS.get(outcome[c], "#e04040") for c in g])
        nx.draw_networkx_labels(g, pos, ax=ax, font_size=7)
        counts = Counter(outcome.values())
        ax.set_title(f"{title}: {counts.get('solved', 0)} solved, {counts.get('ambiguous', 0)} ambiguous, "
                     f"{counts.get('unknown_state', 0)} unknown", fontsize=10)
        ax.set_axis_off()
    handles = [plt.Line2D([], [], marker="o", ls="", color=c, markeredgecolor="#333", label=k)
               for k, c in _COLOURS.items() if k != "not run"]
    fig.legend(handles=handles, loc="lower center", ncol=3)
    fig.suptitle("Figure 6.4: the 27 Hanoi states (codes: pegs of red, green, blue)")
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    return fig


def plot_instruction_graph(data: dict):
    import networkx as nx
    plt = _plt()
    g = nx.DiGraph()
    for a, b, n in data["edges"]:
        g.add_edge(a, b, n=n)
    depth = {"start": 0}
    for s in data["sequences"]:
        for i, text in enumerate(s["instructions"], 1):
            depth[text] = min(depth.get(text, i), i)
    layers: dict[int, list[str]] = {}
    for node, d in depth.items():
        layers.setdefault(d, []).append(node)
    pos = {}
    common = set(data["common_path"]) | {"start"}
    for d, nodes in layers.items():
        nodes.sort(key=lambda n: (n not in common, n))
        for j, node in enumerate(nodes):
            pos[node] = (d, -j)
    fig, ax = plt.subplots(figsize=(max(8, 1.6 * len(layers)), max(4, 0.9 * max(len(v) for v in layers.values()))))
    path_edges = set(zip(["start"] + data["common_path"], data["common_path"]))
    nx.draw_networkx_edges(g, pos, ax=ax, edge_color=["#d62728" if e in path_edges else "#999" for e in g.edges],
                           width=[2.5 if e in path_edges else 1 for e in g.edges], arrows=True,
                           connectionstyle="arc3,rad=0.05", node_size=900)
    nx.draw_networkx_nodes(g, pos, ax=ax, node_size=900, node_color=["#ffd59e" if n in common else "#e8eef8" for n in g],
                           edgecolors="#333")
    import textwrap
    nx.draw_networkx_labels(g, pos, {n: "\n".join(textwrap.wrap(n, 12)) for n in g}, ax=ax, font_size=6)
    nx.draw_networkx_edge_labels(g, pos, {e: str(g.edges[e]["n"]) for e in g.edges}, ax=ax, font_size=6)
    ax.set_title(f"Figure 6.11: the first instructions of {data['instructors']} risotto instructors"
                 " (red: the path most took)")
    ax.set_axis_off()
    fig.tight_layout()
    return fig


def plot_hierarchy(data: dict):
    import textwrap

    import networkx as nx
    plt = _plt()
    g = nx.DiGraph()
    task = data["task"]
    g.add_node(task)
    for sig, steps in data["subtasks"].items():
        g.add_edge(task, sig)
        for i, st in enumerate(steps):
            g.add_edge(sig, f"{sig}:{i}", label=st)
    pos, x = {}, 0.0
    for sig, steps in data["subtasks"].items():
        xs = []
        for i in range(len(steps)):
            pos[f"{sig}:{i}"] = (x, -2 - (i % 2) * 0.5)
            xs.append(x)
            x += 1
        pos[sig] = (sum(xs) / len(xs) if xs else x, -1)
        x += 0.6
    subs = [pos[s][0] for s in data["subtasks"]]
    pos[task] = (sum(subs) / len(subs) if subs else 0.0, 0)
    fig, ax = plt.subplots(figsize=(max(7, 0.9 * x), 4.5))
    nx.draw_networkx_edges(g, pos, ax=ax, arrows=False, edge_color="#777")
    labels = {n: "\n".join(textwrap.wrap(g.edges[next(iter(g.in_edges(n)))].get("label", n) if ":" in n else n, 12))
              for n in g}
    for kind, nodes, colour, shape in (("task", [task], "#ffd59e", "s"),
                                      ("sub", list(data["subtasks"]), "#cfe2ff", "s"),
                                      ("step", [n for n in g if ":" in n], "#eef7ea", "o")):
        nx.draw_networkx_nodes(g, pos, nodelist=nodes, ax=ax, node_color=colour, node_shape=shape, node_size=1300,
                               edgecolors="#333")
    nx.draw_networkx_labels(g, pos, labels, ax=ax, font_size=6)
    ax.set_title(f"Figure 6.12: the {task} hierarchy — {len(data['subtasks'])} subtasks, "
                 f"{len(data['calls'])} calls among the task's {data['options']} options")
    ax.set_axis_off()
    fig.tight_layout()
    return fig


def plot_corrections(data: dict[str, list[dict]]):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.4))
    x0 = 0
    for task, runs in sorted(data.items()):
        xs = list(range(x0 + 1, x0 + len(runs) + 1))
        ax.bar(xs, [r["corrections"] for r in runs], label=f"{task} ({len(runs)} runs)")
        x0 += len(runs)
    ax.set_xlabel("autonomous run (in the order they ran)")
    ax.set_ylabel("corrections")
    ax.set_title("Corrections per autonomous run")
    ax.legend()
    fig.tight_layout()
    return fig


def plot_transfer(data: dict):
    plt = _plt()
    rows = data["demonstrations"]
    fig, ax = plt.subplots(figsize=(7, 3.4))
    xs = range(len(rows))
    ax.bar([x - 0.2 for x in xs], [r["with_library"] for r in rows], width=0.4, label="sent (with the library)")
    ax.bar([x + 0.2 for x in xs], [r["without_library"] for r in rows], width=0.4, label="steps (without it)")
    ax.set_xticks(list(xs), [r["instructor"] or r["id"] for r in rows], rotation=45, fontsize=7)
    ax.set_ylabel("instructions")
    ax.set_title(f"Transfer ({data['task']}): instructions with and without the library")
    ax.legend()
    fig.tight_layout()
    return fig


def plot_timings(data: dict):
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.2))
    for ax, key in zip(axes, ("demonstrations", "executions")):
        rows = [r for r in data[key] if r["wall"] is not None]
        ax.bar(range(len(rows)), [r["wall"] for r in rows], label="wall s")
        ax.bar(range(len(rows)), [r["sim"] or 0 for r in rows], alpha=0.35, label="simulated s")
        ax.set_yscale("log")
        ax.set_title(f"{key} ({len(rows)})", fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle("Time per record (wall vs simulated)")
    fig.tight_layout()
    return fig


# -- the page ------------------------------------------------------------------------------------------------

def _table(header: list[str], rows: list[list[Any]]) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def write_report(library: Library, out: Path, *, source: str, say: Say = _say_err) -> dict[str, Any]:
    """Reads the library, draws every figure it has data for (PNG + SVG), writes index.html and
    report.json into `out`; returns the numbers."""
    from executive.session.figures import diagrams_figure, save

    out.mkdir(parents=True, exist_ok=True)
    say("report: reading the library")
    data = gather(library)
    sections: list[str] = []
    files: dict[str, list[str]] = {}
    plots = [("fig_4_3", plot_series, data["fig_4_3"] or None), ("fig_6_4", plot_hanoi_states, data["fig_6_4"]),
             ("fig_6_11", plot_instruction_graph, data["fig_6_11"]), ("fig_6_12", plot_hierarchy, data["fig_6_12"]),
             ("corrections", plot_corrections, data["corrections"] or None),
             ("transfer", plot_transfer, data["transfer"]), ("timings", plot_timings, data["timings"])]
    hanoi_policy = None
    if "hanoi" in library.diagram_names(kind="task"):
        from executive.session.learning import load_policy
        hanoi_policy = load_policy(library, "hanoi")
    bar = Progress("report: drawing", len(plots) + 1, say)
    for key, draw, payload in plots:
        if payload is not None:
            files[key] = []
            for fmt in ("png", "svg"):
                save(draw(payload), out / f"{key}.{fmt}", fmt)
                files[key].append(f"{key}.{fmt}")
        bar.step(key)
    if hanoi_policy is not None:
        signatures = {s.name: s.signature for s in (getattr(hanoi_policy, "subtasks", {}) or {}).values()}
        files["fig_6_5"] = []
        for fmt in ("png", "svg"):
            diagrams = dict(hanoi_policy.diagrams)
            ordered = {"hanoi": diagrams.pop("hanoi"), **dict(sorted(diagrams.items()))}
            save(diagrams_figure(ordered, {n: signatures.get(n, f"{n} (task)") for n in ordered}),
                 out / f"fig_6_5.{fmt}", fmt)
            files["fig_6_5"].append(f"fig_6_5.{fmt}")
        d = hanoi_policy.diagrams["hanoi"]
        data["fig_6_5"] = {"features": list(d.features), "decision_parents": list(d.decision_parents),
                           "options": list(d.options), "subtasks": sorted(signatures.values())}
    else:
        data["fig_6_5"] = None
    bar.step("fig_6_5")

    def fig(key: str, title: str, numbers: str, missing: str) -> None:
        seed = f"<p class='seed'><b>seed:</b> {html.escape(SEED[key])}</p>"
        if key in files:
            img = f"<img src='{files[key][0]}' alt='{html.escape(title)}'> <a href='{files[key][1]}'>SVG</a>"
            sections.append(f"<section id='{key}'><h2>{html.escape(title)}</h2>{seed}{img}{numbers}</section>")
        else:
            sections.append(f"<section id='{key}' class='missing'><h2>{html.escape(title)}</h2>{seed}"
                            f"<p><b>not in this library:</b> {html.escape(missing)}</p></section>")

    f43 = data["fig_4_3"]
    fig("fig_4_3", "Figure 4.3 — instances per action-series length",
        "".join(f"<h3>{html.escape(t)}</h3>" + _table(["length", "instances", "series", "recurring", "most frequent"],
                [[r["length"], r["instances"], r["series"], r["recurring"], " → ".join(r["top_pattern"])] for r in rows])
                for t, rows in sorted(f43.items())), "no complete demonstrations")
    f64 = data["fig_6_4"]
    fig("fig_6_4", "Figure 6.4 — the 27 Hanoi states, before and after repair",
        (_table(["", "solved", "ambiguous", "unknown"],
                [[k, f64[f"counts_{k}"].get("solved", 0), f64[f"counts_{k}"].get("ambiguous", 0),
                  f64[f"counts_{k}"].get("unknown_state", 0)] for k in ("before", "after")])
         + _table(["start", "before", "after"], [[c, f64["before"][c], f64["after"][c]] for c in ALL_CODES]))
        if f64 else "", "no Hanoi executions (a fresh report runs them; or `executive demo hanoi --keep DIR`)")
    f65 = data["fig_6_5"]
    fig("fig_6_5", "Figure 6.5 — the learned Hanoi diagram",
        _table(["decision parents", "options", "subtasks"],
               [[", ".join(f65["decision_parents"]), len(f65["options"]), ", ".join(f65["subtasks"])]]) if f65 else "",
        "no learned Hanoi diagram")
    g = data["fig_6_11"]
    fig("fig_6_11", "Figure 6.11 — instruction graph of the risotto instructors",
        (_table(["instructors", "most common first instructions"], [[g["instructors"], " → ".join(g["common_path"])]]))
        if g else "", "no risotto demonstrations: the scripted instructors live in studies/ — record them into a"
                      " library (docs/replay.md) and run `executive report --from-library LIB`")
    h = data["fig_6_12"]
    fig("fig_6_12", "Figure 6.12 — the risotto hierarchy",
        _table(["subtask", "steps"], [[s, " → ".join(st)] for s, st in h["subtasks"].items()]) if h else "",
        "no learned risotto policy (learn it from a library the risotto study produced)")
    c = data["corrections"]
    fig("corrections", "Corrections per autonomous run",
        _table(["task", "runs", "corrections", "runs with none", "goal reached"],
               [[t, len(rs), sum(r["corrections"] for r in rs), sum(1 for r in rs if r["corrections"] == 0),
                 sum(1 for r in rs if r["goal_reached"])] for t, rs in sorted(c.items())]) if c else "",
        "no autonomous runs")
    tr = data["transfer"]
    fig("transfer", "Transfer — instructions with and without the library",
        (_table(["demonstration", "instructor", "sent (with library)", "steps (without)", "subtask calls"],
                [[r["id"], r["instructor"], r["with_library"], r["without_library"], r["subtask_calls"]]
                 for r in tr["demonstrations"]])) if tr else "",
        "no table-setting demonstrations (the transfer study's instructors live in studies/; bench/transfer.py"
        " measures with and without the library)")
    tm = data["timings"]
    fig("timings", "Timings", _table(["records", "count", "wall s (total)", "simulated s (total)"],
                                     [[k, len(v), round(sum(r["wall"] or 0 for r in v), 2),
                                       round(sum(r["sim"] or 0 for r in v), 2)] for k, v in tm.items()])
        + "<p>Machine micro-timings: <code>python bench/decision.py</code>, <code>bench/sim_speed.py</code>,"
          " <code>bench/link.py</code>, <code>bench/ik.py</code> print their tables.</p>", "no records")
    blob = json.dumps(data, sort_keys=True, default=str)
    safe = blob.replace("</", "<\\/")
    (out / "report.json").write_text(blob, encoding="utf-8")
    page = (f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>executive study report</title>"
            f"<style>{_CSS}</style></head><body><h1>Study report</h1>"
            f"<p>Library: <code>{html.escape(source)}</code>; tasks: {html.escape(', '.join(data['tasks']) or 'none')};"
            f" written {time.strftime('%Y-%m-%d %H:%M')}.</p>"
            + "".join(sections)
            + f"<script id='numbers' type='application/json'>{safe}</script></body></html>")
    (out / "index.html").write_text(page, encoding="utf-8")
    return data


_CSS = ("body{font-family:system-ui,sans-serif;max-width:1100px;margin:1rem auto;padding:0 1rem;color:#222}"
        "section{border-top:1px solid #ccc;padding:.5rem 0 1rem}img{max-width:100%;border:1px solid #ddd}"
        "table{border-collapse:collapse;font-size:.85rem;margin:.5rem 0}td,th{border-bottom:1px solid #ddd;"
        "padding:.1rem .5rem;text-align:left}.seed{background:#f4f4f8;padding:.4rem;font-size:.9rem}"
        ".missing h2{color:#777}")
