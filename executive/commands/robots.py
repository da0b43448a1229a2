"""`executive robots [--connect EP] [--json]`: the live robots (liveliness `l3d/*/alive`) and what each does.

Asks the network (a router, or one daemon) which `l3d/<robot>/alive` tokens exist, then each robot's
`l3d/<robot>/status` (scenario, mode, task). A robot whose process died has no token: Zenoh drops it
as soon as the connection closes, so it is not listed.
"""

from __future__ import annotations

import sys

from executive.commands.common import emit
from executive.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("robots")
    from executive.link import add_arguments
    add_arguments(p, "client")
    p.add_argument("--timeout", type=float, default=2.0, help="seconds to wait for the answers (default 2)")
    p.add_argument("--json", action="store_true", help='one JSON object per robot: {"robot", "scenario", "mode", "task", "running"}')
    p.set_defaults(func=run)


from executive.link.fleet import ask_json as ask, live_robots  # noqa: E402  (shared with the page and the daemon)
from executive.link.keys import Keys  # noqa: E402


def statuses(session, timeout: float = 2.0) -> list[dict]:
    out = []
    for robot in live_robots(session, timeout):
        st = ask(session, Keys(robot).status, timeout) or {}
        out.append({"robot": robot, "scenario": st.get("scenario"), "mode": st.get("mode"), "task": st.get("task"),
                    "running": st.get("running")})
    return out


def open_session(args):
    import zenoh
    from executive.link import ConfigError, config_from_args
    try:
        cfg = config_from_args(args, "client")
    except ConfigError as exc:
        raise InputError(str(exc)) from exc
    return connected(zenoh.open(cfg), getattr(args, "timeout", 2.0))


def connected(session, timeout: float = 2.0):
    """`session` once it has reached a router or peer (zenoh.open returns before that), plus a moment for
    the router to pass on the liveliness tokens and queryables it knows (measured: 1-7 ms)."""
    import time
    end = time.monotonic() + timeout
    while time.monotonic() < end and not list(session.info.routers_zid()) and not list(session.info.peers_zid()):
        time.sleep(0.005)
    time.sleep(0.1)
    return session


def run(args) -> int:
    session = open_session(args)
    try:
        found = statuses(session, args.timeout)
    finally:
        session.close()
    if args.json:
        for row in found:
            emit(row)
        return 0
    if not found:
        where = ", ".join(args.connect or ["tcp/127.0.0.1:7447"])
        print(f"no robot is alive on {where}", file=sys.stderr)
        return 0
    width = max(len(r["robot"]) for r in found)
    for r in found:
        print(f"{r['robot']:<{width}}  {r['scenario'] or '?':<14} {r['mode'] or '?':<10} {r['task'] or '-'}")
    return 0
