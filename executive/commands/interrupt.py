"""`executive interrupt pause|resume|stop`."""

from __future__ import annotations

import sys

from executive.commands.clients import add_client_options, connect, send
from executive.errors import EXIT_FAILED


def register(sub) -> None:
    p = sub.add_parser("interrupt", help="pause, resume or stop the robot")
    p.add_argument("action", choices=("pause", "resume", "stop"))
    add_client_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    client = connect(args, subscribe=False)
    try:
        verdict = send(client, "interrupt", {"action": args.action, "instructor": args.instructor}, args.timeout)
    finally:
        client.close()
    if not verdict["ok"]:
        print(f"refused: {verdict['error']}", file=sys.stderr)
        return EXIT_FAILED
    print(f"{args.action}: accepted ({verdict['id']})")
    return 0
