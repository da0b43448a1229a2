"""`executive library [--task TASK] [--json]`: what the task library holds."""

from __future__ import annotations

from executive.commands.common import emit, open_library


def register(sub) -> None:
    p = sub.add_parser("library", help="list demonstrations, executions and diagrams in the library")
    p.add_argument("--task", help="only this task's records")
    p.add_argument("--kind", choices=("demonstration", "execution", "diagram"), help="only records of this kind")
    p.add_argument("--json", action="store_true", help="one JSON object per record (PROTOCOL.md)")
    p.set_defaults(func=run)


def run(args) -> int:
    library = open_library(args)
    try:
        infos = library.records(task=args.task, kind=args.kind)
    finally:
        library.close()
    for info in infos:
        if args.json:
            emit(info.protocol_json())
        else:
            state = "complete" if info.complete else "INCOMPLETE"
            extra = ""
            if info.kind == "demonstration":
                s = info.summary
                extra = f"  bad {info.bad}, undo {info.undo}" + (
                    f", goal {'reached' if s.get('goal_reached') else 'not reached'}" if "goal_reached" in s else "")
            elif info.kind == "execution":
                extra = f"  outcome {info.summary.get('outcome', '?')}"
            elif info.kind == "diagram":
                extra = f"  version {info.summary.get('version')}"
            print(f"{info.id:<24} {info.kind:<13} {info.task:<14} {info.instructor or '-':<10} "
                  f"{info.steps:>4} steps  {state}{extra}")
    if not infos and not args.json:
        print("the library is empty" + (f" for task {args.task}" if args.task else ""))
    return 0
