"""`executive learn TASK`: learn (or update) the task's diagram from demonstrations and corrections."""

from __future__ import annotations

from executive.commands.common import emit, library_open
from executive.session.learning import NothingToLearn, learn_task


def register(sub) -> None:
    p = sub.add_parser("learn", help="learn the task's influence diagram from every stored demonstration")
    p.add_argument("task")
    p.add_argument("--include-failed", action="store_true",
                   help="also learn from demonstrations that did not reach the goal (left out by default)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=run)


def run(args) -> int:
    with library_open(args, NothingToLearn) as library:
        report = learn_task(library, args.task, include_failed=args.include_failed)
    if args.json:
        emit(report.to_json())
    else:
        d, p = report.diagram, report.policy
        print(f"learned {args.task} v{report.version} from {report.demonstrations} demonstrations"
              f" ({report.rows} steps, {report.corrections} corrections replayed)")
        for st in p.subtasks.values():
            print(f"  subtask {st.signature}: {' → '.join(st.template) if hasattr(st, 'template') else ''}")
        print(f"  {args.task}: decides on {{{', '.join(d.decision_parents)}}} among {len(d.options)} options"
              + (f"; hidden at this level: {', '.join(p.hidden)}" if p.hidden else ""))
        if report.instructors:
            print(f"  per-instructor policies: {', '.join(f'{k} v{v}' for k, v in report.instructors.items())}")
    return 0
