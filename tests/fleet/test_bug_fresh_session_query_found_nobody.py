"""Regression: a query from a Zenoh session opened a moment ago found nobody (bug of 2026-12-22).

Zenoh 1.x ends a get at once, with no reply, when the session's routing table has no queryable for
the key yet, and a client session learns the router's queryables only after its first query asks
for them (eclipse-zenoh/zenoh#2767). `executive.link.fleet.ask_json` (the CLI's `robots` and
`library --fleet`, the page's status, the fleet cache, the tests' probes) returned None for
0 of 20 fresh sessions on loopback; the fleet acceptance test then waited 30 s for a status it
could not get. Real router, real daemon process, a fresh client session per query.
"""

import time

import pytest
import zenoh

from executive.link import make_config
from executive.link.fleet import ask_json
from fleet_helpers import Router, RobotProcess

pytestmark = [pytest.mark.daemon]


@pytest.fixture(scope="module")
def robot_behind_router(tmp_path_factory):
    router = Router()
    robot = RobotProcess(router, "pr2q", "hanoi", tmp_path_factory.mktemp("fresh") / "lib")
    try:
        router.client("pr2q").close()  # alive behind the router
        yield router
    finally:
        robot.close()
        router.close()


@pytest.mark.parametrize("key", ["l3d/pr2q/status", "l3d/pr2q/library/index"])
def test_a_session_opened_just_now_gets_the_answer(robot_behind_router, key):
    answered = 0
    for _ in range(10):
        with zenoh.open(make_config("client", connect=robot_behind_router.endpoint)) as session:
            reply = ask_json(session, key, 5.0)  # asked at once, as a one-shot command does
        answered += reply is not None and reply.get("ok", True) is not False
    assert answered == 10, f"{answered} of 10 fresh sessions got an answer on {key}"


def test_nobody_there_is_still_none_after_the_timeout(robot_behind_router):
    with zenoh.open(make_config("client", connect=robot_behind_router.endpoint)) as session:
        start = time.monotonic()
        assert ask_json(session, "l3d/nosuchrobot/status", 0.5) is None
        waited = time.monotonic() - start
    assert 0.4 <= waited < 5.0, waited  # it kept asking for the whole timeout, and then gave up
