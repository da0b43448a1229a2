"""Fleet queries a client asks the network (a router, or one daemon): which robots are alive, and what
each robot's library offers (`l3d/<robot>/library/index`, docs/protocol.md "Fleet").

Blocking Zenoh gets: call them off an event loop (the page server runs them with asyncio.to_thread)
and off Zenoh's callback threads.
"""

from __future__ import annotations

import json
import time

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


#: s between two tries of a query that found nobody to ask (doubling up to RETRY_MAX)
RETRY_FIRST, RETRY_MAX = 0.01, 0.2


def ask_json(session, key: str, timeout: float = TIMEOUT) -> dict | None:
    """The first JSON object replied on `key`, or None when nobody answered within `timeout` s.

    A get that finds no queryable in the session's routing table ends at once with no reply (Zenoh
    1.x: eclipse-zenoh/zenoh#2767), and a session learns the router's queryables only after its first
    query asks for them: a session opened a moment ago (every CLI command, each of a test's probes)
    found nobody almost every time (0 of 20 on loopback). So an empty answer is asked again, a little
    later each time, until the timeout is spent; only then does the caller hear that nobody answered."""
    end = time.monotonic() + timeout
    pause = RETRY_FIRST
    while True:
        replied = False
        for reply in session.get(key, timeout=max(end - time.monotonic(), 0.001)):
            replied = True
            if reply.ok is not None:
                try:
                    value = json.loads(reply.ok.payload.to_bytes())
                except ValueError:
                    return None
                return value if isinstance(value, dict) else None
        left = end - time.monotonic()
        if replied or left <= 0:  # an error reply is an answer; asking again would not change it
            return None
        time.sleep(min(pause, left))
        pause = min(2 * pause, RETRY_MAX)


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
