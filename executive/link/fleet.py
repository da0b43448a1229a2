"""Fleet queries a client asks the network (a router, or one daemon): which robots are alive, and what
each robot's library offers (`l3d/<robot>/library/index`, docs/protocol.md "Fleet").

Blocking Zenoh gets: call them off an event loop (the page server runs them with asyncio.to_thread)
and off Zenoh's callback threads.
"""

from __future__ import annotations

import json

from executive.link.keys import ALIVE_ANY, Keys, robot_of_alive

#: s a fleet query waits for the robots' answers
TIMEOUT = 2.0


def live_robots(session, timeout: float = TIMEOUT) -> list[str]:
    """The robots with a liveliness token `l3d/<robot>/alive`, sorted."""
    names = set()
    for reply in session.liveliness().get(ALIVE_ANY, timeout=timeout):
        if reply.ok is not None and (robot := robot_of_alive(reply.ok.key_expr)) is not None:
            names.add(robot)
    return sorted(names)


def ask_json(session, key: str, timeout: float = TIMEOUT) -> dict | None:
    """The first JSON object replied on `key`, or None when nobody answered."""
    for reply in session.get(key, timeout=timeout):
        if reply.ok is not None:
            try:
                value = json.loads(reply.ok.payload.to_bytes())
            except ValueError:
                return None
            return value if isinstance(value, dict) else None
    return None


def fleet_skills(client, timeout: float = TIMEOUT) -> dict:
    """Every other live robot's library index, for a client of one robot (`client`, a LinkClient):
    `{"ok": true, "robot": this robot, "robots": [{"robot", "scenario", "tasks": [...], "subtasks": [...]}],
    "silent": [robots that did not answer]}`; entries as in `library/index` (with `origin`)."""
    session = client._session
    own = client.keys.robot
    robots, silent = [], []
    for robot in live_robots(session, timeout):
        if robot == own:
            continue
        idx = ask_json(session, Keys(robot).library_index, timeout)
        if not idx or not idx.get("ok"):
            silent.append(robot)
            continue
        robots.append({"robot": robot, "scenario": idx.get("scenario"), "tasks": idx.get("tasks", []),
                       "subtasks": idx.get("subtasks", [])})
    return {"ok": True, "robot": own, "robots": robots, "silent": silent}
