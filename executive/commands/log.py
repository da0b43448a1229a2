"""`executive log ID`: one record's steps, help requests and corrections, for inspection afterwards."""

from __future__ import annotations

import json

from executive.commands.common import open_library
from executive.commands.terminal import say
from executive.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("log", help="print a demonstration's or execution's steps and events")
    p.add_argument("id", metavar="ID", help="any id `executive library` lists: demo-000001, exec-000002, diag-hanoi-v3 (the shared policy's version 3), diag-hanoi@p01-v2 (instructor p01's own, version 2)")
    p.add_argument("--json", action="store_true", help="the whole record (info, steps, events; a diagram version's document) as one JSON object")
    p.add_argument("--states", action="store_true", help="also print the state before each step")
    p.set_defaults(func=run)


def run(args) -> int:
    library = open_library(args)
    try:
        if args.id.startswith("diag-"):
            return _diagram(library, args)
        try:
            record = library.record(padded := _padded(args.id))
        except ValueError as exc:
            diagrams = [v["id"] for n in library.diagram_names() for v in library.diagram_versions(n)]
            raise InputError(str(exc).replace(repr(padded), repr(args.id), 1) + (f"; diagram versions: {', '.join(diagrams[-4:])}" if diagrams else "")
                             + " (ids as `executive library` lists them)") from exc
    finally:
        library.close()
    if args.json:
        say(record.model_dump_json())
        return 0
    info = record.info
    say(f"{info.id}: {info.kind} of {info.task} by {info.instructor or '-'} on {info.scenario}; "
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
        say(f"  {i + 1:3d}. [{step.chosen_by}] {step.instruction}{parent}: {step.result}{retries}{reason}")
        if args.states:
            say("       before: " + json.dumps(step.state_before, sort_keys=True))
    for e in events[ei:]:
        _event(e)
    if info.summary:
        say("  summary: " + json.dumps({k: v for k, v in info.summary.items() if k != "steps"}, sort_keys=True))
    return 0


def _padded(rid: str) -> str:
    """`demo-1` as `demo-000001`: a newcomer types the number, `executive library` lists it padded."""
    import re
    m = re.fullmatch(r"(demo|exec)-0*(\d{1,6})", rid.strip().lower())
    return f"{m.group(1)}-{int(m.group(2)):06d}" if m else rid


def _event(e: dict) -> None:
    data = e["data"]
    if e["kind"] == "pose":
        return  # poses for `executive replay` (docs/replay.md), not for reading
    if e["kind"] == "help":
        say(f"       ? help: {data.get('reason')} {', '.join(data.get('options') or [])}")
    elif e["kind"] == "correction":
        what = f"replaces '{data['replaces']}'" if data.get("replaces") else "answers help"
        say(f"       ! correction by {data.get('instructor')}: {data.get('text')} ({what})")
    else:
        say(f"       · {e['kind']} {json.dumps(data, sort_keys=True)}")


def _diagram(library, args) -> int:
    """A diagram version: who made it, when, from what; the stored document with --json.

    Ids are the ones `library` lists: `diag-hanoi-v3` is version 3 of the shared hanoi policy,
    `diag-hanoi@p01-v3` version 3 of instructor p01's own (each diagram counts its own versions)."""
    import datetime

    for name in library.diagram_names():
        for v in library.diagram_versions(name):
            if v["id"] != args.id:
                continue
            found = library.load_diagram(name, version=v["version"], instructor=v["instructor"])
            assert found is not None
            if args.json:
                rest = {k: x for k, x in v.items() if k not in ("id", "kind")}
                say(json.dumps({"id": v["id"], "kind": "diagram", "task": name, "diagram_kind": v["kind"], **rest,
                                "document": json.loads(found[1])}))
                return 0
            when = datetime.datetime.fromtimestamp(v["created"]).strftime("%Y-%m-%d %H:%M:%S")
            who = f"instructor {v['instructor']}'s own" if v["instructor"] else "shared"
            count = sum(1 for w in library.diagram_versions(name) if w["instructor"] == v["instructor"])
            say(f"{args.id}: {v['kind']} diagram {name} version {v['version']} of {count} ({who}), saved {when}")
            if "old_version" in v:
                say(f"  numbered {v['old_version']} before the library's schema 2 (one counter per task name then)")
            for key, value in sorted((v.get("meta") or {}).items()):
                say(f"  {key}: {value}")
            say(f"  structure and tables: executive show {name} --version {v['version']}"
                  + (f" --instructor {v['instructor']}" if v["instructor"] else ""))
            return 0
    from executive.memory.errors import unknown
    known = [v["id"] for n in library.diagram_names() for v in library.diagram_versions(n)]
    # the closest ids first (a wrong version or a missing @instructor), then the newest
    raise InputError(str(unknown("diagram id", args.id, known)).replace("; valid: ", "; diagram ids in the library: ", 1))
