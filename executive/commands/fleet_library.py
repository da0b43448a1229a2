"""`executive library pull --from ROBOT NAME` and `executive library search WORDS [--fleet]` (fleet skills).

`pull` asks robot ROBOT (a live daemon behind the router, or the one daemon `--connect` reaches) for
its task or subtask NAME on `l3d/ROBOT/library/{subtask,task}/NAME` and stores it in the local
`--library` with its origin (robot, instructor, version); pulling the same version again stores
nothing. `search` matches names, keywords, verbs and objects in the local library and, with
`--fleet`, in every live robot's `l3d/<robot>/library/index`. The documents and the import are
executive/session/fleet.py's.
"""

from __future__ import annotations

import argparse
import sys

from executive.commands.common import emit, library_open, open_library
from executive.errors import InputError
from executive.link.keys import Keys


class _From(argparse.Action):
    """`--from ROBOT [NAME]`: argparse cannot resume the ACTION words after an option, so a NAME right
    after the robot (`library pull --from pr2a fetch`, the documented order) is taken here."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        setattr(namespace, "from_robot", values[0])
        setattr(namespace, "from_rest", list(values[1:]))


def add_options(p) -> None:
    """The library command's fleet options (registered by commands/library.py)."""
    p.add_argument("--from", dest="from_robot", nargs="+", action=_From, metavar="ROBOT",
                   help="pull: the robot to pull from")
    p.add_argument("--fleet", action="store_true", help="search: every live robot's library too")
    p.add_argument("--connect", action="append", metavar="EP",
                   help="pull/search --fleet: the router (or daemon) to reach the robots through (default tcp/127.0.0.1:7447)")
    p.add_argument("--zenoh-config", metavar="FILE", help="pull/search --fleet: Zenoh JSON5 config file")
    p.add_argument("--timeout", type=float, default=3.0, help="pull/search --fleet: seconds to wait for a robot (default 3)")


def run(args) -> int:
    verb, rest = args.action[0], args.action[1:] + getattr(args, "from_rest", [])
    if verb == "pull":
        if len(rest) != 1 or not args.from_robot:
            raise InputError("usage: executive library pull --from ROBOT NAME (NAME: a task or subtask of that robot;"
                             " `executive library search WORDS --fleet` finds them)")
        return pull(args, args.from_robot, rest[0])
    if not rest:
        raise InputError("usage: executive library search WORDS [--fleet] (words of a name, keyword, verb or object)")
    return search(args, rest)


def _session(args):
    from executive.commands.robots import open_session
    return open_session(args)


def _where(args) -> str:
    return args.zenoh_config or ", ".join(args.connect or ["tcp/127.0.0.1:7447"])


def fetch(session, robot: str, name: str, timeout: float, where: str) -> dict:
    """The robot's document for NAME (subtask first, then task), or InputError saying why not."""
    from executive.commands.robots import ask, live_robots
    from executive.link.keys import check_robot
    try:
        check_robot(robot)
    except ValueError as exc:
        raise InputError(f"--from: {exc}") from None
    live = live_robots(session, timeout)
    if robot not in live:
        raise InputError(f"robot {robot!r} is not reachable on {where}: it has no l3d/{robot}/alive token (it went"
                         f" away, or never connected); live robots: {', '.join(live) or 'none'}")
    errors = []
    for kind in ("subtask", "task"):
        doc = ask(session, Keys(robot).library_doc(kind, name), timeout)
        if doc is None:
            raise InputError(f"robot {robot!r} did not answer the library query within {timeout:g} s (it went away?)")
        if doc.get("ok"):
            return doc
        errors.append(doc.get("error") or "?")
    raise InputError(f"robot {robot!r} has no task or subtask {name!r}: " + "; ".join(errors))


def pull(args, robot: str, name: str) -> int:
    from executive.session.fleet import FleetError, store
    session = _session(args)
    try:
        doc = fetch(session, robot, name, args.timeout, _where(args))
    finally:
        session.close()
    with library_open(args, FleetError) as library:
        out = store(library, doc)
    o = out["origin"]
    if args.json:
        emit(out)
        return 0
    who = f" (taught by {o['instructor']})" if o.get("instructor") else ""
    src = f"{o.get('robot')}'s {o.get('kind')} {o.get('name')} v{o.get('version')}{who}"
    if out["stored"]:
        print(f"pulled {src} into the library as {out['kind']} {out['name']} v{out['version']}")
    else:
        print(f"already in the library: {out['kind']} {out['name']} v{out['version']} is {src}; nothing stored")
    return 0


def search(args, words: list[str]) -> int:
    from executive.commands.robots import ask, live_robots
    from executive.session import fleet
    library = open_library(args)
    try:
        local = fleet.index(library, "(local)")
    finally:
        library.close()
    entries = [{**e, "robot": None} for e in local["tasks"] + local["subtasks"]]
    if args.fleet:
        session = _session(args)
        try:
            for robot in live_robots(session, args.timeout):
                idx = ask(session, Keys(robot).library_index, args.timeout)
                if idx and idx.get("ok"):
                    entries += [{**e, "robot": robot} for e in idx["tasks"] + idx["subtasks"]]
                else:
                    print(f"warning: robot {robot!r} did not give its library index", file=sys.stderr)
        finally:
            session.close()
    found = fleet.search(entries, words)
    for e in found:
        if args.json:
            emit({k: e.get(k) for k in ("robot", "kind", "name", "version", "parameters", "steps", "subtasks",
                                        "verbs", "objects", "keywords", "origin", "score", "matched")})
            continue
        params = f"({', '.join(e['parameters'])})" if e.get("parameters") else ""
        where = e["robot"] or "local"
        what = "; ".join(e.get("steps", [])) if e["kind"] == "subtask" else ", ".join(e.get("subtasks", []))
        print(f"{where:<10} {e['kind']:<8} {e['name']}{params} v{e['version']}  [{' | '.join(e['matched'])}]  {what}")
    if not found and not args.json:
        print(f"nothing matches {' '.join(words)!r}" + (" in the fleet" if args.fleet else " in the local library"
                                                          " (add --fleet to search every live robot's)"))
    return 0
