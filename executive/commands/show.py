"""`executive show TASK`: the diagram's structure and tables (Figure 4.2(d) style), or dot/bifxml."""

from __future__ import annotations

from executive.commands.common import open_library
from executive.errors import InputError
from executive.session.learning import NothingToLearn, load_policy


def register(sub) -> None:
    p = sub.add_parser("show", help="print a learned diagram's structure and tables")
    p.add_argument("task")
    p.add_argument("--version", type=int, help="a stored version (default: the newest)")
    p.add_argument("--format", choices=("text", "dot", "bifxml", "json"), default="text")
    p.set_defaults(func=run)


def run(args) -> int:
    library = open_library(args)
    try:
        policy = load_policy(library, args.task, version=args.version)
    except (NothingToLearn, ValueError) as exc:
        raise InputError(str(exc)) from exc
    finally:
        library.close()
    for name, diagram in policy.diagrams.items():
        if args.format == "dot":
            print(diagram.to_dot())
        elif args.format == "bifxml":
            print(diagram.to_bifxml())
        elif args.format == "json":
            print(diagram.to_json())
        else:
            print(f"== {name} ==")
            print(diagram.show())
    return 0
