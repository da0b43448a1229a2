"""Regression (bug: the daemon published the end-of-step state twice): when an instruction ends, the
state that says so (nothing running, the new arrangement) is published once, not twice in a row.

Why a user notices: every page and client redraws on each state, and the duplicate sat on the critical
path right after `success`, when a script sends its next instruction."""

from __future__ import annotations

import time

import pytest

from daemon_helpers import DaemonProcess, get

pytestmark = pytest.mark.daemon


@pytest.mark.parametrize("texts", [("move to left peg", "move to right peg"),
                                   ("move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg")])
def test_each_end_of_step_state_is_published_once(tmp_path, texts):
    daemon = DaemonProcess(tmp_path / "lib.sqlite", speed=0)
    try:
        client = daemon.client()
        assert client.demonstration("start", "hanoi", "p01", timeout=30)["ok"]
        fb, states = client.feedback(), client.states()
        time.sleep(0.5)  # the start's own publications (the world reset) are in
        for text in texts:
            states.drain()
            verdict = client.instruction(text, "p01", timeout=10)
            assert verdict["ok"], verdict
            fb.wait(lambda m: m["ref"] == verdict["id"] and m["kind"] in ("success", "error"), 60)
            time.sleep(0.5)  # idle now: whatever the step's end publishes has arrived
            seen = []
            while (msg := get(states, 0.05)) is not None:
                seen.append(msg)
            assert seen and seen[-1]["running"] is None, f"no end-of-step state after {text!r}: {seen}"
            assert any(m["running"] == text for m in seen), f"no state while {text!r} ran: {seen}"
            tail = 1
            while tail < len(seen) and seen[-1 - tail] == seen[-1]:
                tail += 1
            assert tail == 1, f"after {text!r} its end state was published {tail} times in a row: {seen[-1]}"
    finally:
        daemon.close()
