"""A query on a key of the robot that nobody serves is told what the keys are (the catch-all).

Found driving the protocol as a newcomer with a bare Zenoh client: `l3d/pr2/instrution` or a get on
`l3d/pr2/feedback` ended with no reply at all (at once: nobody serves the key), so nothing said
what was wrong. Real daemon process; every key a session serves must still get exactly its own
answer (Zenoh calls every matching queryable, so a catch-all that answered too would race the
real reply), and a wildcard query is left to the queryables that match it.
"""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from daemon_helpers import DaemonProcess
from executive.link.keys import COMMANDS, PUBLICATIONS

pytestmark = pytest.mark.daemon


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    daemon = DaemonProcess(tmp_path_factory.mktemp("unknown") / "lib.sqlite", speed=0)
    client = daemon.client()
    yield client
    daemon.close()


def answers(client, key: str, body: bytes = b"") -> list[dict]:
    return [json.loads(r.ok.payload.to_bytes()) for r in client._session.get(key, payload=body, timeout=5)
            if r.ok is not None]


@pytest.mark.parametrize("key, says", [
    ("l3d/pr2/instrution", "did you mean l3d/pr2/instruction"),
    ("l3d/pr2/vocab", "did you mean l3d/pr2/vocabulary"),
    ("l3d/pr2/feedback", "is published, not answered: subscribe"),
    ("l3d/pr2/camera", "is published, not answered: subscribe"),
    ("l3d/pr2/alive", "liveliness token"),
    ("l3d/pr2/instruction/p01/extra", "not deeper"),
    ("l3d/pr2", "the robot's prefix"),
])
def test_an_unserved_key_is_answered_saying_what_the_keys_are(robot, key, says):
    got = answers(robot, key, b'{"text": "move to red disk", "instructor": "p01"}')
    assert len(got) == 1 and got[0]["ok"] is False, got
    assert says in got[0]["error"] and "l3d/pr2/feedback" in got[0]["error"], got[0]["error"]


def test_served_keys_get_only_their_own_answer(robot):
    for key in ("l3d/pr2/vocabulary", "l3d/pr2/view", "l3d/pr2/status", "l3d/pr2/library/index", "l3d/pr2/library"):
        got = answers(robot, key)
        assert len(got) == 1 and got[0]["ok"] is True, (key, got)
    for kind in COMMANDS:  # an empty body: the command's own refusal, never the catch-all's
        for key in (f"l3d/pr2/{kind}", f"l3d/pr2/{kind}/p01"):
            got = answers(robot, key, b"{}")
            assert len(got) == 1 and "unknown key" not in got[0]["error"] and "invalid" in got[0]["error"], (key, got)
    wildcard = answers(robot, "l3d/pr2/*")
    assert wildcard and not any("unknown key" in (a.get("error") or "") for a in wildcard), wildcard


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_-", min_size=1, max_size=14))
def test_any_other_first_chunk_is_answered_unknown(robot, chunk):
    served = {*COMMANDS, *PUBLICATIONS, "alive", "view", "vocabulary", "choices", "library", "status"}
    got = answers(robot, f"l3d/pr2/{chunk}")
    if chunk in served:
        return
    assert len(got) == 1 and got[0]["ok"] is False and f"l3d/pr2/{chunk}" in got[0]["error"], (chunk, got)
