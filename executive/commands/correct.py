"""`executive correct "INSTRUCTION"`: answer a help request or replace the step just taken."""

from __future__ import annotations

from executive.commands.clients import add_client_options, one_shot


def register(sub) -> None:
    p = sub.add_parser("correct", help="send a correction to a running autonomous task")
    p.add_argument("text", help="an instruction or a subtask call, e.g. 'move to right peg'")
    add_client_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    return one_shot(args, "correction", {"text": args.text, "instructor": args.instructor}, "correction")
