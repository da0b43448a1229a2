"""`executive interrupt pause|resume|stop`."""

from __future__ import annotations

from executive.commands.clients import add_client_options, one_shot


def register(sub) -> None:
    p = sub.add_parser("interrupt", help="pause, resume or stop the robot")
    p.add_argument("action", choices=("pause", "resume", "stop"))
    add_client_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    return one_shot(args, "interrupt", {"action": args.action, "instructor": args.instructor}, args.action)
