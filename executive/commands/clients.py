"""Shared by the Zenoh clients (teach, correct, interrupt, watch, execute --connect): connect, send,
print cues, follow an autonomous run to its end.

Only the link is imported here (no world, no PyBullet, no decision layer), so that a client starts
quickly: a `pause` typed while the robot moves must arrive before the move has ended.
"""

from __future__ import annotations

import json
import sys

from executive.errors import EXIT_FAILED, EXIT_HELP, EXIT_INPUT, EXIT_OK, InputError
from executive.link import ConfigError, LinkClient, NoReply, add_arguments, config_from_args
from executive.link.keys import DEFAULT_ROBOT

#: how often a waiting client looks at the daemon's liveliness (it learns of a change at once; this is
#: only how soon the waiting loop notices the flag)
PRESENCE_POLL = 0.05

#: the exit code for each outcome of an autonomous run (as `execute`)
OUTCOME_EXIT = {"success": EXIT_OK, "needs_help": EXIT_HELP}


class DaemonGone(Exception):
    """The daemon's liveliness token disappeared while we waited for it."""


def add_link_options(p) -> None:
    p.add_argument("--robot", default=DEFAULT_ROBOT, metavar="NAME",
                   help=f"which daemon: the robot name it serves, the key prefix l3d/NAME (default {DEFAULT_ROBOT})")
    p.add_argument("--timeout", type=float, default=10.0, metavar="S",
                   help="seconds to wait for the daemon to appear and to answer (default 10)")
    add_arguments(p, "client")


def add_client_options(p) -> None:
    add_link_options(p)
    p.add_argument("--instructor", default="operator", help="who is teaching (recorded with each command)")


def connect(args, subscribe: bool = True) -> LinkClient:
    try:
        config = config_from_args(args, "client")
    except ConfigError as exc:
        raise InputError(str(exc)) from exc
    from executive.link.keys import check_instructor, check_robot
    for option, value, check in (("--robot", args.robot, check_robot),
                                 ("--instructor", getattr(args, "instructor", None), check_instructor)):
        try:  # each option's own mistake under its own name (both are one key chunk)
            if value is not None:
                check(value)
        except ValueError as exc:
            raise InputError(f"{option}: {exc}") from exc
    # commands go to the instructor's own key (l3d/<robot>/<kind>/<instructor>), as a secure deployment needs
    client = LinkClient(args.robot, config, subscribe=subscribe, instructor=getattr(args, "instructor", None))
    if not client.wait_for_daemon(args.timeout):
        client.close()
        raise InputError(f"no daemon for robot '{args.robot}' answered within {args.timeout} s; start one with"
                         " `executive run SCENARIO` (and give --connect EP if it is not on tcp/127.0.0.1:7447)")
    return client


def send(client: LinkClient, kind: str, payload: dict, timeout: float) -> dict:
    try:
        return client.send(kind, payload, timeout)
    except NoReply as exc:
        raise InputError(str(exc)) from exc


def gone_text(client: LinkClient) -> str:
    return (f"the daemon for robot '{client.keys.robot}' went away (its liveliness token "
            f"{client.keys.alive} disappeared)")


def print_feedback(msg: dict, stream=None, as_json: bool = False) -> None:
    stream = stream or sys.stdout
    if as_json:
        stream.write(json.dumps(msg) + "\n")
    else:
        ref = f" [{msg['ref']}]" if msg.get("ref") else ""
        stream.write(f"{msg['seq']:>5} {msg['kind']:<11}{ref} {msg['text']}\n")
    stream.flush()


def next_message(sub, timeout: float, client: LinkClient | None = None):
    """The next message, or None after `timeout` seconds; DaemonGone as soon as `client`'s daemon goes."""
    if client is None:
        try:
            return sub.get(max(timeout, 0.0))
        except TimeoutError:
            return None
    import time
    deadline = time.monotonic() + timeout
    while True:
        if not client.daemon_alive:
            raise DaemonGone(gone_text(client))
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return None
        try:
            return sub.get(min(remaining, PRESENCE_POLL))
        except TimeoutError:
            continue


def wait_result(client: LinkClient, ref: str, timeout: float, echo: bool = True, as_json: bool = False) -> dict:
    """Print the cues for command `ref` until its success or error; return that final cue."""
    sub = client.feedback()
    while True:
        try:
            msg = next_message(sub, timeout, client)
        except DaemonGone as exc:
            raise InputError(str(exc)) from None
        if msg is None:
            raise InputError(f"no result for {ref} within {timeout} s")
        if msg.get("ref") == ref:
            if echo:
                print_feedback(msg, as_json=as_json)
            if msg["kind"] in ("success", "error", "done"):
                return msg


def one_shot(args, kind: str, payload: dict, done: str) -> int:
    """Send one command, print the verdict; exit 0 when accepted, 2 when refused (bad input)."""
    client = connect(args, subscribe=False)
    try:
        verdict = send(client, kind, payload, args.timeout)
    finally:
        client.close()
    if not verdict["ok"]:
        print(f"refused: {verdict['error']}", file=sys.stderr)
        return EXIT_INPUT
    print(f"{done}: accepted ({verdict['id']})")
    return 0


# ---- following an autonomous run ---------------------------------------------------------------------

def step_line(msg: dict) -> str | None:
    """'  3. [diagram] move to blue disk: success', as local `execute` prints a step; None if no step."""
    data = msg.get("data") or {}
    if "step" not in data or "instruction" not in data:
        return None
    reason = f" ({data['reason']})" if data.get("reason") else ""
    return f"{data['step'] + 1:3d}. [{data.get('chosen_by', '?')}] {data['instruction']}: {data.get('result')}{reason}"


def run_exit(out: dict) -> int:
    """0 only when the run succeeded and the scenario's goal holds: a run whose diagram said `done` short of
    the goal did not do the task (exit 4, PROTOCOL's 'the task failed'), and a script must be able to tell."""
    if out.get("outcome") == "success" and out.get("goal_reached") is False:
        return EXIT_FAILED
    return OUTCOME_EXIT.get(out.get("outcome"), EXIT_FAILED)


def outcome_line(out: dict) -> str:
    extra = f" ({out['reason']}{': ' + ', '.join(out['options']) if out.get('options') else ''})" \
        if out.get("reason") else ""
    return f"outcome: {out['outcome']}{extra}; goal {'reached' if out.get('goal_reached') else 'not reached'}"


def help_lines(msg: dict) -> list[str]:
    data = msg.get("data") or {}
    lines = [f"help: {msg['text']}"]
    options = data.get("options") or []
    choices = [c for c in data.get("choices") or [] if c not in options]
    if options:
        lines.append("  options: " + " | ".join(options))
    if choices:
        lines.append("  also known: " + " | ".join(choices))
    return lines


class _Lines:
    """Lines typed at the prompt, read on a thread so the run is followed while nobody types."""

    def __init__(self, stream) -> None:
        import queue
        import threading
        self._queue: queue.Queue[str | None] = queue.Queue()
        self.stream = stream
        threading.Thread(target=self._read, daemon=True, name="prompt").start()

    def _read(self) -> None:
        for line in self.stream:
            self._queue.put(line.rstrip("\n"))
        self._queue.put(None)

    def get(self, timeout: float):
        """A line, None at end of input, or False if nothing was typed within `timeout`."""
        import queue
        try:
            return self._queue.get(timeout=timeout)
        except queue.Empty:
            return False


def follow_run(client: LinkClient, run_ref: str, *, instructor: str, timeout: float, prompt: bool = True,
               as_json: bool = False, after_seq: int = 0, stdin=None) -> int:
    """Follow the run `run_ref` to its `done`: print each step and help request as it comes and, when
    `prompt`, read a correction from stdin for each help request (an empty line or the end of input
    leaves the robot waiting and exits 3). Exit code as `execute`: 0 success (the goal reached), 3 needs help, 4 otherwise."""
    out = sys.stderr if as_json else sys.stdout
    sub = client.feedback()
    lines: _Lines | None = None
    waiting_help = False
    while True:
        try:
            msg = next_message(sub, 3600.0, client)
        except DaemonGone as exc:
            print(f"{exc}; the run's outcome is unknown", file=sys.stderr)
            return EXIT_FAILED
        if msg is None or msg.get("seq", 0) <= after_seq:
            continue
        ref, kind = msg.get("ref"), msg.get("kind")
        if ref != run_ref:
            if kind == "ack" and (msg.get("data") or {}).get("correction") is not None:
                who = msg["data"].get("instructor")
                print(f"     correction by {who}: {msg['data']['correction']}", file=out, flush=True)
                waiting_help = False
            continue
        if kind == "done":
            data = msg.get("data") or {}
            if as_json:
                print(json.dumps(data), flush=True)
            else:
                print(outcome_line(data), flush=True)
            return run_exit(data)
        if kind in ("success", "error"):
            line = step_line(msg)
            if line:
                print(line, file=out, flush=True)
            continue
        if kind != "help":
            continue
        for line in help_lines(msg):
            print(line, file=out, flush=True)
        if not prompt:
            print("the robot waits for a correction (`executive correct \"…\"`)", file=out, flush=True)
            return EXIT_HELP
        waiting_help = True
        if lines is None:
            lines = _Lines(stdin or sys.stdin)
        while waiting_help:
            print("correction (empty line: leave the robot waiting)> ", end="", file=out, flush=True)
            text = None
            while text is None or text is False:
                text = lines.get(PRESENCE_POLL)
                if text is None:  # end of input
                    print(file=out)
                    print("the robot waits for a correction (`executive correct \"…\"`)", file=out, flush=True)
                    return EXIT_HELP
                if text is False and not client.daemon_alive:
                    print(f"\n{gone_text(client)}; the run's outcome is unknown", file=sys.stderr)
                    return EXIT_FAILED
            if not getattr(lines.stream, "isatty", lambda: False)():
                print(text, file=out, flush=True)  # typed by a script: show what was answered
            text = text.strip()
            if not text:
                print("the robot waits for a correction (`executive correct \"…\"`)", file=out, flush=True)
                return EXIT_HELP
            verdict = send(client, "correction", {"text": text, "instructor": instructor}, timeout)
            if verdict["ok"]:
                waiting_help = False
            else:
                print(f"refused: {verdict['error']}", file=out, flush=True)
