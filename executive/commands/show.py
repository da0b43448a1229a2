"""`executive show NAME`: a learned diagram's structure and tables (Figure 4.2(d) style), or dot/bifxml/json.

NAME is a task (its policy: the task's own diagram first, then each subtask diagram it calls) or a
subtask on its own (`show fetch_put`). Every format prints one document: `dot` one `digraph` per
diagram, each named after it; `json` one object `{"name", "version", "diagrams": {name: diagram}}`
with the task first; `bifxml` one BIF file with one named NETWORK per diagram.
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Mapping
from pathlib import Path

from executive.commands.common import library_open
from executive.errors import InputError

PART_FORMAT = "executive.policy-part"  # a subtask's diagram stored on its own (decision/hierarchy.py)


def register(sub) -> None:
    p = sub.add_parser("show")
    p.add_argument("task", metavar="NAME", help="a task (e.g. hanoi) or a subtask (e.g. fetch_put) from `executive library`")
    p.add_argument("--version", type=int, metavar="N", help="a version of the shared policy, or with --instructor of that instructor's own"
                                                        " (each diagram counts 1, 2, 3 …; default: the newest)")
    p.add_argument("--instructor", help="that instructor's own policy instead of the shared one")
    p.add_argument("--diagram", metavar="NAME", help="only this diagram of the task's policy (e.g. fetch_put)")
    p.add_argument("--format", choices=("text", "dot", "bifxml", "json", "svg", "png"), default="text",
                   help="text: structure and tables; dot: Graphviz; bifxml: BIF 0.3 XML; json: the stored documents;"
                        " svg/png: a picture, one named panel per diagram (networkx + matplotlib)")
    p.add_argument("--out", metavar="FILE", help="svg/png: write the picture here (svg without --out: standard output)")
    p.add_argument("--tree", action="store_true",
                   help="the behaviour tree that runs the task instead (dot: py_trees' dot; svg/png: drawn from it)")
    p.set_defaults(func=run)


def _diagrams(library, args):
    """(version, {name: InfluenceDiagram}) with the task's own diagram first, plus subtask signatures."""
    from executive.session.learning import NothingToLearn, load_policy
    found = library.load_diagram(args.task, version=args.version, instructor=args.instructor)
    if found is not None and json.loads(found[1]).get("format") == PART_FORMAT:
        from executive.decision import InfluenceDiagram
        part = json.loads(found[1])
        signature = _signature(part)
        return found[0], {part["name"]: InfluenceDiagram.from_json(json.dumps(part["diagram"]))}, {part["name"]: signature}
    try:
        policy = load_policy(library, args.task, version=args.version, instructor=args.instructor)
    except NothingToLearn as exc:
        known = ", ".join(library.diagram_names()) or "none yet"
        raise InputError(f"{exc}; diagrams in the library: {known}") from exc
    version = found[0] if found is not None and args.version is None and args.instructor else args.version
    if version is None:
        shared = [v["version"] for v in library.diagram_versions(args.task) if v["instructor"] is None]
        version = max(shared) if shared else None
    diagrams = dict(policy.diagrams)
    task = getattr(policy, "task", args.task)
    ordered = {task: diagrams.pop(task)} if task in diagrams else {}
    ordered.update(sorted(diagrams.items()))
    subtasks = getattr(policy, "subtasks", {}) or {}
    return version, ordered, {n: s.signature for n, s in subtasks.items()}


def _signature(part: dict) -> str:
    sub = part.get("subtask") or {}
    params = sub.get("parameters") or sub.get("params")
    return f"{part['name']}({', '.join(params)})" if params else part["name"]


def run(args) -> int:
    with library_open(args, ValueError) as library:
        version, diagrams, signatures = _diagrams(library, args)
    if args.diagram is not None:
        if args.diagram not in diagrams:
            raise InputError(f"--diagram {args.diagram!r} is not part of {args.task}'s policy; its diagrams: "
                             + ", ".join(diagrams))
        diagrams = {args.diagram: diagrams[args.diagram]}
    if args.format in ("svg", "png") or getattr(args, "tree", False):
        return _picture(args, diagrams, signatures)
    if args.format == "dot":
        for name, diagram in diagrams.items():
            print(re.sub(r"^digraph \w+", f"digraph {json.dumps(name)}", diagram.to_dot(), count=1))
    elif args.format == "json":
        print(json.dumps({"name": args.task, "version": version, "instructor": args.instructor,
                          "diagrams": {n: json.loads(d.to_json()) for n, d in diagrams.items()}}))
    elif args.format == "bifxml":
        print(_one_bif(diagrams))
    else:
        for name, diagram in diagrams.items():
            title = signatures.get(name, name)
            whose = f"{args.instructor}'s " if args.instructor else ""
            print(f"== {title} ==" + ("" if name in signatures else f" (task{', ' + whose + 'version ' + str(version) if version else ''})"))
            print(diagram.show())
    return 0


def _one_bif(diagrams) -> str:
    """One BIF 0.3 document holding each diagram as a NETWORK named after it."""
    networks = []
    for name, diagram in diagrams.items():
        text = diagram.to_bifxml()
        m = re.search(r"<NETWORK>(.*)</NETWORK>", text, re.S)
        body = m.group(1) if m else text
        networks.append(f"<NETWORK>\n<NAME>{_xml(name)}</NAME>{body}</NETWORK>")
    return '<?xml version="1.0" ?>\n<BIF VERSION="0.3">\n' + "\n".join(networks) + "\n</BIF>"


def _xml(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _picture(args, diagrams: Mapping[str, object], signatures: Mapping[str, str]) -> int:
    """`executive show NAME --format svg|png [--out FILE]` and `--tree` (docs/replay.md). The drawing is
    session/figures.py's; imported here, not at the top, so that `--help` never loads matplotlib."""
    from executive.session.figures import FORMATS, diagrams_figure, run_tree, save, tree_dot, tree_figure

    if args.format == "png" and not args.out:
        raise InputError("--format png needs --out FILE (a PNG is not printed to the terminal)")
    if args.format not in (*FORMATS, "dot"):
        raise InputError(f"--tree prints as dot, svg or png, not {args.format}")
    if args.tree:
        from executive.commands.common import open_library
        from executive.scenario import ScenarioError
        from executive.session.learning import NothingToLearn
        library = open_library(args)
        try:
            root, world = run_tree(library, args.task, args.instructor)
        except (NothingToLearn, ScenarioError) as exc:
            raise InputError(f"no behaviour tree for {args.task!r}: {exc}") from exc
        finally:
            library.close()
        try:
            if args.format == "dot":
                text = tree_dot(root)
                if args.out:
                    Path(args.out).write_text(text)
                else:
                    print(text)
                return 0
            fig = tree_figure(root, f"behaviour tree of an autonomous run of {args.task}")
        finally:
            world.close()
    else:
        fig = diagrams_figure(diagrams, {n: signatures.get(n, f"{n} (task)") for n in diagrams})
    try:
        data = save(fig, args.out, args.format)
    except OSError as exc:
        raise InputError(f"cannot write {args.out}: {exc.strerror}") from exc
    if args.out:
        print(f"wrote {args.out} ({len(diagrams) if not args.tree else 1} "
              f"{'picture' if args.tree else 'diagram panel(s)'}, {args.format})")
    else:
        sys.stdout.write(data.decode())
    return 0
