"""What a newcomer sends that the daemon used to answer wrongly (found by the protocol helper's probes):

- the instruction text `done` (or `I'm finished`) during a demonstration was acked "done: success" but
  finished nothing, so the next `start` was refused; it now finishes the demonstration as the
  Finished button does, and outside a demonstration it is refused saying to start one;
- a data query whose payload is JSON but not an object (`5`, `[]`) was answered as if it were `{}`.
"""

from __future__ import annotations

import pytest

from daemon_helpers import DaemonProcess

pytestmark = pytest.mark.daemon

SOLUTION = ("move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg")


@pytest.mark.parametrize("said", ["done", "Done.", "I'm finished", "finished", "that's it"])
def test_done_as_an_instruction_finishes_the_demonstration(tmp_path, said):
    daemon = DaemonProcess(tmp_path / "lib.sqlite", speed=0)
    try:
        client = daemon.client()
        fb = client.feedback()
        refused = client.instruction(said, "p01", timeout=10)
        assert not refused["ok"] and "none is open" in refused["error"], refused
        start = client.demonstration("start", "hanoi", "p01", timeout=30)
        assert start["ok"], start
        for text in SOLUTION:
            v = client.instruction(text, "p01", timeout=10)
            assert v["ok"], v
            fb.wait(lambda m: m["ref"] == v["id"] and m["kind"] in ("success", "error"), 60)
        verdict = client.instruction(said, "p01", timeout=10)
        assert verdict["ok"], verdict
        assert verdict["id"] == start["id"], "the verdict of a finishing 'done' names the demonstration's record"
        finished = fb.wait(lambda m: m["ref"] == start["id"] and m["kind"] == "success" and "goal_reached" in m["data"], 30)
        assert finished["data"]["goal_reached"] is False  # one disk moved: kept, marked failed
        again = client.demonstration("start", "hanoi", "p01", timeout=30)
        assert again["ok"], f"after {said!r} the demonstration was still open: {again}"
    finally:
        daemon.close()


@pytest.mark.parametrize("payload", [b"5", b"[]", b'"view"', b"true"])
def test_a_query_payload_that_is_not_an_object_is_refused(tmp_path, payload):
    daemon = DaemonProcess(tmp_path / "lib.sqlite", speed=0)
    try:
        client = daemon.client()
        for name in ("view", "library", "vocabulary"):
            answer = client._query(client.keys.query(name), payload, 10)  # raw bytes: ask() sends a dict
            assert answer["ok"] is False and "JSON object" in answer["error"], (name, payload, answer)
        assert client.ask("view", {}, timeout=10)["ok"]
    finally:
        daemon.close()
