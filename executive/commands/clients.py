"""Shared by the teaching clients (teach, correct, interrupt, watch): connect, send, print cues."""

from __future__ import annotations

import json
import sys

from executive.errors import InputError
from executive.link import ConfigError, LinkClient, NoReply, add_arguments, config_from_args
from executive.link.keys import DEFAULT_ROBOT


def add_client_options(p) -> None:
    p.add_argument("--robot", default=DEFAULT_ROBOT)
    p.add_argument("--instructor", default="operator", help="who is teaching (recorded with each command)")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the daemon")
    add_arguments(p, "client")


def connect(args, subscribe: bool = True) -> LinkClient:
    try:
        config = config_from_args(args, "client")
    except ConfigError as exc:
        raise InputError(str(exc)) from exc
    try:  # commands go to the instructor's own key (l3d/<robot>/<kind>/<instructor>), as a secure deployment needs
        client = LinkClient(args.robot, config, subscribe=subscribe, instructor=getattr(args, "instructor", None))
    except ValueError as exc:
        raise InputError(f"--instructor: {exc}") from exc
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


def print_feedback(msg: dict, stream=sys.stdout, as_json: bool = False) -> None:
    if as_json:
        stream.write(json.dumps(msg) + "\n")
    else:
        ref = f" [{msg['ref']}]" if msg.get("ref") else ""
        stream.write(f"{msg['seq']:>5} {msg['kind']:<11}{ref} {msg['text']}\n")
    stream.flush()


def next_message(sub, timeout: float):
    """The next message, or None after `timeout` seconds."""
    try:
        return sub.get(max(timeout, 0.0))
    except TimeoutError:
        return None


def wait_result(client: LinkClient, ref: str, timeout: float, echo: bool = True, as_json: bool = False) -> dict:
    """Print the cues for command `ref` until its success or error; return that final cue."""
    sub = client.feedback()
    while True:
        msg = next_message(sub, timeout)
        if msg is None:
            raise InputError(f"no result for {ref} within {timeout} s")
        if msg.get("ref") == ref:
            if echo:
                print_feedback(msg, as_json=as_json)
            if msg["kind"] in ("success", "error", "done"):
                return msg


def one_shot(args, kind: str, payload: dict, done: str) -> int:
    """Send one command, print the verdict; exit 0 when accepted, 4 when refused."""
    from executive.errors import EXIT_FAILED
    client = connect(args, subscribe=False)
    try:
        verdict = send(client, kind, payload, args.timeout)
    finally:
        client.close()
    if not verdict["ok"]:
        print(f"refused: {verdict['error']}", file=sys.stderr)
        return EXIT_FAILED
    print(f"{done}: accepted ({verdict['id']})")
    return 0
