"""When an instruction ends, the state that shows its end is published before its `success`.

Why a user notices: a script (or a page) that reads the robot's state when `success` arrives saw the
state from before the step; and the daemon did that publication after `success`, just when the
script's next command arrived, delaying its verdict. One subscriber on l3d/pr2/** sees the daemon's
publications in the order they were sent."""

from __future__ import annotations

import json
import queue

import pytest

from daemon_helpers import DaemonProcess

pytestmark = pytest.mark.daemon

STEPS = ("move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg",
         "move to green disk", "pick up green disk", "move to middle peg", "put green disk on middle peg")


def test_the_end_of_step_state_comes_before_success(tmp_path):
    daemon = DaemonProcess(tmp_path / "lib.sqlite", speed=0)
    try:
        client = daemon.client()
        arrived: queue.Queue = queue.Queue()
        sub = client._session.declare_subscriber(
            "l3d/pr2/**", lambda s: arrived.put((str(s.key_expr), json.loads(s.payload.to_bytes()))))
        assert client.demonstration("start", "hanoi", "p01", timeout=30)["ok"]
        for text in STEPS:
            verdict = client.instruction(text, "p01", timeout=10)
            assert verdict["ok"], verdict
            latest_state = None
            while True:
                key, msg = arrived.get(timeout=60)
                if key.endswith("/state"):
                    latest_state = msg
                elif msg.get("ref") == verdict["id"] and msg["kind"] in ("success", "error"):
                    break
            assert msg["kind"] == "success", msg
            assert latest_state is not None and latest_state["running"] is None, (
                f"when {text!r} succeeded the latest state still said {latest_state}")
        assert latest_state["state"]["blue disk"] == "right peg"
        assert latest_state["state"]["green disk"] == "middle peg"
        sub.undeclare()
    finally:
        daemon.close()
