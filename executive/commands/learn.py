"""`executive learn TASK`: learn (or update) the task's diagram from demonstrations and corrections."""

from __future__ import annotations

from executive.commands.common import emit, open_library
from executive.errors import InputError
from executive.session.learning import NothingToLearn, learn_task


def register(sub) -> None:
    p = sub.add_parser("learn", help="learn the task's influence diagram from every stored demonstration")
    p.add_argument("task")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=run)


def run(args) -> int:
    library = open_library(args)
    try:
        report = learn_task(library, args.task)
    except NothingToLearn as exc:
        raise InputError(str(exc)) from exc
    finally:
        library.close()
    if args.json:
        emit(report.to_json())
    else:
        d = report.diagram
        print(f"learned {args.task} v{report.version} from {report.demonstrations} demonstrations"
              f" ({report.rows} rows, {report.corrections} corrections): decision parents "
              f"{{{', '.join(d.decision_parents)}}}, {len(d.options)} options")
    return 0
