"""`executive correct "INSTRUCTION"`: answer a help request or replace the step just taken."""

from __future__ import annotations

import sys

from executive.commands.clients import add_client_options, connect, send
from executive.errors import EXIT_FAILED


def register(sub) -> None:
    p = sub.add_parser("correct", help="send a correction to a running autonomous task")
    p.add_argument("text", help="an instruction or a subtask call, e.g. 'move to right peg'")
    add_client_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    client = connect(args, subscribe=False)
    try:
        verdict = send(client, "correction", {"text": args.text, "instructor": args.instructor}, args.timeout)
    finally:
        client.close()
    if not verdict["ok"]:
        print(f"refused: {verdict['error']}", file=sys.stderr)
        return EXIT_FAILED
    print(f"accepted ({verdict['id']})")
    return 0
