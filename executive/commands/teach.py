"""`executive teach [SCENARIO] [INSTRUCTION]`: teach a running daemon, one-shot or at a prompt.

At the prompt, lines are instructions (blank lines and `#` comments are skipped, so a file of them can be
piped in); `:start [TASK]` begins a demonstration in a fresh world (the
scenario's start state: the world is reset, and the prompt says so), `:here [TASK]` begins one in the
world as it is now (the protocol's `initial`), `:undo`, `:finish [KEYWORD, …]` (the words, comma-separated, that
classify the task; searched by `library search`), `:abort`, `:quit` control it. Tab
completes verbs and the scenario's names. If the daemon goes away, the prompt says so at once
(liveliness), not after a command's time-out.

One-shot, INSTRUCTION may also be one of those controls (`executive teach :start`, `… ":finish sorting"`), so
a shell script can teach a whole demonstration. Exit codes: 0 the instruction succeeded, 2 it was refused (not an instruction of this world, or
a precondition failed so nothing moved: the script is wrong), 4 it was accepted but failed while running.
"""

from __future__ import annotations

import sys

from executive.commands.clients import add_client_options, connect, gone_text, send, wait_result
from executive.commands.common import scenario_help
from executive.errors import EXIT_FAILED, EXIT_INPUT, InputError

CONTROLS = ("start", "here", "undo", "finish", "abort")
BANNER = ("instructions, or :start [TASK] (a fresh world)  :here [TASK] (from the world as it is)"
          "  :undo  :finish [KEYWORD, ...]  :abort  :quit")


def register(sub) -> None:
    p = sub.add_parser("teach", epilog=BANNER.replace("instructions, or", "At the prompt: instructions, or"))
    p.add_argument("scenario", nargs="?", metavar="SCENARIO",
                   help="the daemon's world, for Tab completion of verbs and names and :start's task: "
                        + scenario_help("").split(": ", 1)[1])
    p.add_argument("instruction", nargs="?", metavar="INSTRUCTION",
                   help="one instruction to send; wait for its result, then exit (0 success, 2 refused, 4 failed)")
    p.add_argument("--task", help="task name for :start (default: the scenario's)")
    add_client_options(p)
    p.set_defaults(func=run)


def _lexicon(scenario):
    if not scenario:
        return None
    from executive.scenario import ScenarioError, load_scenario
    try:
        return load_scenario(scenario).lexicon()
    except ScenarioError as exc:
        raise InputError(str(exc)) from exc


def _is_scenario(text: str) -> bool:
    import os

    from executive.commands.common import known_scenarios
    return text in known_scenarios() or text.endswith(".toml") or os.path.isfile(text)


def _completer(lex):
    words = sorted(set((lex.verbs + tuple(sorted(lex.names))) if lex else ()) |
                   {f":{c}" for c in CONTROLS} | {":quit", "on", "in"})

    def complete(text, state):
        import readline
        line = readline.get_line_buffer().lower()
        options = [w for w in words if w.startswith(line[line.rfind(" ") + 1:] if " " in line else line)]
        options = [w for w in words if w.lower().startswith(text.lower())] or options
        return options[state] if state < len(options) else None
    return complete


def run(args) -> int:
    if args.instruction is None and args.scenario and not _is_scenario(args.scenario):
        from executive.commands.common import known_scenarios, meant_scenario
        meant = meant_scenario(args.scenario)
        if meant is not None:
            raise InputError(f"unknown scenario {args.scenario!r} (did you mean {meant!r}?); known scenarios:"
                             f" {', '.join(known_scenarios())}; or give one instruction in quotes,"
                             " e.g. executive teach \"move to blue disk\"")
        args.instruction, args.scenario = args.scenario, None  # `teach "pick up red disk"`: no SCENARIO given
    lex = _lexicon(args.scenario)
    client = connect(args)
    try:
        if args.instruction and args.instruction.strip().startswith(":"):
            return _one_shot_control(client, args, lex)
        if args.instruction:
            verdict = send(client, "instruction", {"text": args.instruction, "instructor": args.instructor}, args.timeout)
            if not verdict["ok"]:
                print(f"executive teach: refused: {verdict['error']}", file=sys.stderr)
                return EXIT_INPUT
            final = wait_result(client, verdict["id"], max(args.timeout, 120.0))
            return 0 if final["kind"] == "success" else EXIT_FAILED
        return _prompt(client, args, lex)
    finally:
        client.close()


def current_initial(state: dict, lex) -> dict[str, str]:
    """The `initial` that recreates the world a state publication describes (movable object → fixture);
    InputError if an object is held (a demonstration starts with every object resting somewhere)."""
    if lex is not None and lex.objects:
        objects = {k: v for k, v in state.items() if k in lex.objects}
    else:  # no scenario given: every feature but the robot's and the grippers' own
        objects = {k: v for k, v in state.items() if k != "robot" and not k.endswith(" gripper")}
    held = sorted(k for k, v in objects.items() if isinstance(v, str) and v.endswith("gripper"))
    if held:
        raise InputError(f"{', '.join(held)} {'is' if len(held) == 1 else 'are'} held; put "
                         f"{'it' if len(held) == 1 else 'them'} down first (a demonstration starts with every"
                         " object resting on a fixture), or :start in a fresh world")
    return {k: str(v) for k, v in objects.items()}


def control(line: str, args, task: str | None, last_state: dict | None, lex) -> dict:
    """The demonstration request a `:start [TASK]` / `:here [TASK]` / `:undo` / `:finish [WORDS]` / `:abort`
    line stands for (at the prompt, or one-shot: `executive teach :start`); InputError if it is none.
    Without a task name the daemon's scenario names it (as a demonstration `start` without `task` does)."""
    action, _, rest = line[1:].partition(" ")
    if action not in CONTROLS:
        raise InputError(f"unknown command :{action}; valid: {' '.join(':' + c for c in CONTROLS)} :quit")
    payload = {"action": "start" if action == "here" else action, "instructor": args.instructor}
    if action in ("start", "here"):
        if rest.strip() or task:
            payload["task"] = rest.strip() or task
        if action == "here":
            if last_state is None:
                raise InputError(":here needs the world as it is, and no state has arrived yet; send an instruction"
                                 " first, or :start in a fresh world")
            payload["initial"] = current_initial(last_state, lex)
    elif action == "finish" and rest.strip():  # `:finish cooking, italian`: the task's keywords
        payload["keywords"] = [w.strip() for w in rest.split(",")]
    elif rest.strip():
        raise InputError(f":{action} takes nothing after it (got {rest.strip()!r})")
    return payload


def control_note(payload: dict, line: str) -> str | None:
    """What an accepted `:start` / `:here` did to the world, said once it is done."""
    task = payload.get("task", "the scenario")
    if line.startswith(":start"):
        return (f"the world was reset to {task}'s start state for this demonstration"
                " (:here starts one from the world as it is instead)")
    if line.startswith(":here"):
        return ("the demonstration starts from the world as it was: "
                + ", ".join(f"{k} on {v}" for k, v in payload["initial"].items()))
    return None


def _one_shot_control(client, args, lex) -> int:
    """`executive teach :start` (or :undo, :finish WORDS, :abort) from a shell script: one
    demonstration control, then exit as an instruction does (0 done, 2 refused, 4 failed)."""
    if args.instruction.strip().startswith(":here"):
        raise InputError(":here works at the prompt (it starts from the world as the prompt last saw it);"
                         " one-shot, `executive teach :start` begins a demonstration in a fresh world")
    last_state = None
    payload = control(args.instruction.strip(), args, args.task or args.scenario, last_state, lex)
    verdict = send(client, "demonstration", payload, args.timeout)
    if not verdict["ok"]:
        print(f"executive teach: refused: {verdict['error']}", file=sys.stderr)
        return EXIT_INPUT
    final = wait_result(client, verdict["id"], max(args.timeout, 120.0))
    note = control_note(payload, args.instruction.strip())
    if note:
        print(note)
    return 0 if final["kind"] == "success" else EXIT_FAILED


def _prompt(client, args, lex) -> int:
    try:
        import readline
        readline.set_completer(_completer(lex))
        readline.set_completer_delims("")
        readline.parse_and_bind("tab: complete")
    except ImportError:  # pragma: no cover - no readline on this platform
        pass

    def presence(alive: bool) -> None:
        if alive:
            print(f"\n[the daemon for robot '{args.robot}' is back]", file=sys.stderr, flush=True)
        else:
            print(f"\n[{gone_text(client)}; commands cannot be sent until it is back]", file=sys.stderr, flush=True)
        print("teach> ", end="", flush=True)  # the prompt the message interrupted
    client.on_presence(presence)
    states = client.states()
    last_state: dict | None = None
    task = args.task or args.scenario
    print(BANNER, file=sys.stderr)
    while True:
        try:
            line = input("teach> ").strip()
        except EOFError:
            return 0
        for s in states.drain():
            last_state = s.get("state")
        if not line or line.startswith("#"):  # a comment, as in a script file: piped lines may carry them
            continue
        if line == ":quit":
            return 0
        note = None
        if not client.daemon_alive:
            print(f"not sent: {gone_text(client)}; start it again (`executive run …`) and this prompt"
                  " reconnects by itself", file=sys.stderr)
            continue
        try:
            if line.startswith(":"):
                payload = control(line, args, task, last_state, lex)
                verdict = send(client, "demonstration", payload, args.timeout)
                note = control_note(payload, line) if verdict["ok"] else None
            else:
                verdict = send(client, "instruction", {"text": line, "instructor": args.instructor}, args.timeout)
            if not verdict["ok"]:
                print(f"refused: {verdict['error']}")
                continue
            wait_result(client, verdict["id"], 120.0)
            if note:
                print(note)
        except InputError as exc:
            print(exc, file=sys.stderr)
