"""`executive interrupt pause|resume|stop`: exit 0 when the daemon accepted it, 2 when refused."""

from __future__ import annotations

from executive.commands.clients import add_client_options, one_shot


def register(sub) -> None:
    p = sub.add_parser("interrupt")
    p.add_argument("action", choices=("pause", "resume", "stop"),
                   help="pause: halt the motion (resume re-runs the halted step); stop: end the run or instruction")
    add_client_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    return one_shot(args, "interrupt", {"action": args.action, "instructor": args.instructor}, args.action)
