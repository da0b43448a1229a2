"""`executive correct "INSTRUCTION"`: answer a help request or replace the step just taken, then wait
for what the correction led to and exit like `execute` (0 success, 3 the robot needs help again,
4 the task failed); `--no-wait` only sends it (exit 0 when accepted). A refused correction (not an
instruction, no run in progress) is an input error, exit 2.
"""

from __future__ import annotations

import sys

from executive.commands.clients import add_client_options, connect, follow_run, one_shot, send
from executive.errors import EXIT_INPUT


def register(sub) -> None:
    p = sub.add_parser("correct", epilog="Exit codes: 0 the run then succeeded, 2 the correction was refused,"
                       " 3 the robot needs help again, 4 the run failed; with --no-wait 0 once it is accepted.")
    p.add_argument("text", metavar="INSTRUCTION",
                   help="an instruction or a subtask call, e.g. 'move to right peg', 'fetch_put(blue disk, right peg)'")
    p.add_argument("--no-wait", action="store_true",
                   help="exit once the daemon accepted the correction, without following the run (for scripts)")
    add_client_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    payload = {"text": args.text, "instructor": args.instructor}
    if args.no_wait:
        return one_shot(args, "correction", payload, "correction")
    client = connect(args)
    try:
        verdict = send(client, "correction", payload, args.timeout)
        if not verdict["ok"]:
            print(f"executive correct: refused: {verdict['error']}", file=sys.stderr)
            return EXIT_INPUT
        ack = client.feedback().wait(lambda m: m.get("ref") == verdict["id"], args.timeout)
        understood = (ack.get("data") or {}).get("correction", args.text)
        print(f"correction accepted ({verdict['id']}): {understood}", flush=True)
        run_ref = (ack.get("data") or {}).get("run")
        return follow_run(client, run_ref, instructor=args.instructor, timeout=args.timeout, prompt=False,
                          after_seq=ack["seq"])
    finally:
        client.close()
