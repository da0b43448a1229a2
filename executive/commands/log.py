"""`executive log ID`: one record's steps, help requests and corrections, for inspection afterwards."""

from __future__ import annotations

import json

from executive.commands.common import open_library
from executive.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("log", help="print a demonstration's or execution's steps and events")
    p.add_argument("id", help="record id from `executive library` (e.g. demo-000001, exec-000002)")
    p.add_argument("--json", action="store_true", help="the whole record (info, steps, events; a diagram version's document) as one JSON object")
    p.add_argument("--states", action="store_true", help="also print the state before each step")
    p.set_defaults(func=run)


def run(args) -> int:
    library = open_library(args)
    try:
        try:
            record = library.record(args.id)
        except ValueError as exc:
            raise InputError(str(exc)) from exc
    finally:
        library.close()
    if args.json:
        print(record.model_dump_json())
        return 0
    info = record.info
    print(f"{info.id}: {info.kind} of {info.task} by {info.instructor or '-'} on {info.scenario}; "
          f"{'complete' if info.complete else 'INCOMPLETE'}; {info.steps} steps, {info.bad} bad, {info.undo} undo")
    events = sorted(record.events, key=lambda e: e["seq"])
    ei = 0
    for i, step in enumerate(record.steps):
        while ei < len(events) and events[ei]["step_count"] <= i:
            _event(events[ei])
            ei += 1
        parent = f" (in {step.parent})" if step.parent else ""
        reason = f" — {step.reason}" if step.reason else ""
        retries = f" [{step.retries} retries]" if step.retries else ""
        print(f"  {i + 1:3d}. [{step.chosen_by}] {step.instruction}{parent}: {step.result}{retries}{reason}")
        if args.states:
            print("       before: " + json.dumps(step.state_before, sort_keys=True))
    for e in events[ei:]:
        _event(e)
    if info.summary:
        print("  summary: " + json.dumps({k: v for k, v in info.summary.items() if k != "steps"}, sort_keys=True))
    return 0


def _event(e: dict) -> None:
    data = e["data"]
    if e["kind"] == "help":
        print(f"       ? help: {data.get('reason')} {', '.join(data.get('options') or [])}")
    elif e["kind"] == "correction":
        what = f"replaces '{data['replaces']}'" if data.get("replaces") else "answers help"
        print(f"       ! correction by {data.get('instructor')}: {data.get('text')} ({what})")
    else:
        print(f"       · {e['kind']} {json.dumps(data, sort_keys=True)}")
