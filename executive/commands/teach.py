"""`executive teach [SCENARIO] [INSTRUCTION]`: teach a running daemon, one-shot or at a prompt.

At the prompt, lines are instructions; `:start TASK`, `:undo`, `:finish`, `:abort`, `:quit` control
the demonstration. Tab completes verbs and the scenario's object names.
"""

from __future__ import annotations

import sys

from executive.commands.clients import add_client_options, connect, send, wait_result
from executive.errors import EXIT_FAILED, InputError


def register(sub) -> None:
    p = sub.add_parser("teach", help="send instructions to a running daemon (prompt, or one instruction)")
    p.add_argument("scenario", nargs="?", help="scenario for completion of verbs and objects (e.g. hanoi)")
    p.add_argument("instruction", nargs="?", help="one instruction to send, then exit")
    p.add_argument("--task", help="task name for :start (default: the scenario's)")
    add_client_options(p)
    p.set_defaults(func=run)


def _completer(scenario):
    from executive.scenario import load_scenario
    try:
        lex = load_scenario(scenario).lexicon() if scenario else None
    except Exception:
        lex = None
    words = sorted(set((lex.verbs if lex else ()) + tuple(sorted(lex.names)) if lex else ()) |
                   {":start", ":undo", ":finish", ":abort", ":quit", "on", "in"})

    def complete(text, state):
        import readline
        line = readline.get_line_buffer().lower()
        options = [w for w in words if w.startswith(line[line.rfind(" ") + 1:] if " " in line else line)]
        options = [w for w in words if w.lower().startswith(text.lower())] or options
        return options[state] if state < len(options) else None
    return complete


def run(args) -> int:
    client = connect(args)
    try:
        if args.instruction:
            verdict = send(client, "instruction", {"text": args.instruction, "instructor": args.instructor}, args.timeout)
            if not verdict["ok"]:
                print(f"refused: {verdict['error']}", file=sys.stderr)
                return EXIT_FAILED
            final = wait_result(client, verdict["id"], max(args.timeout, 120.0))
            return 0 if final["kind"] == "success" else EXIT_FAILED
        return _prompt(client, args)
    finally:
        client.close()


def _prompt(client, args) -> int:
    try:
        import readline
        readline.set_completer(_completer(args.scenario))
        readline.set_completer_delims("")
        readline.parse_and_bind("tab: complete")
    except ImportError:  # pragma: no cover - no readline on this platform
        pass
    task = args.task or args.scenario
    print("instructions, or :start [TASK] :undo :finish :abort :quit", file=sys.stderr)
    while True:
        try:
            line = input("teach> ").strip()
        except EOFError:
            return 0
        if not line:
            continue
        if line == ":quit":
            return 0
        if line.startswith(":"):
            action, _, rest = line[1:].partition(" ")
            if action not in ("start", "undo", "finish", "abort"):
                print(f"unknown command :{action}; valid: :start :undo :finish :abort :quit", file=sys.stderr)
                continue
            payload = {"action": action, "instructor": args.instructor}
            if action == "start":
                if not (rest or task):
                    print(":start needs a task name (or give SCENARIO/--task)", file=sys.stderr)
                    continue
                payload["task"] = rest or task
            verdict = send(client, "demonstration", payload, args.timeout)
        else:
            verdict = send(client, "instruction", {"text": line, "instructor": args.instructor}, args.timeout)
        if not verdict["ok"]:
            print(f"refused: {verdict['error']}")
            continue
        try:
            wait_result(client, verdict["id"], 120.0)
        except InputError as exc:
            print(exc)
