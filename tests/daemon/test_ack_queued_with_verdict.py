"""A client holds a command's `ack` by the time its verdict returns (the daemon sends the ack first).

Why a user notices: a script or page that waits for "the verdict, then the ack" (bench/link.py's
instruction -> ack, the CLI's teach prompt) used to wait for a second thread to wake up after the
verdict: the client decoded feedback in a Python thread of its own, which queued the ack only after
the verdict had arrived in most commands. It now decodes in Zenoh's receiving thread, in the order
the daemon sent them."""

from __future__ import annotations

import itertools

import pytest

from daemon_helpers import DaemonProcess

pytestmark = pytest.mark.daemon


def test_the_ack_is_queued_when_the_verdict_returns(tmp_path):
    daemon = DaemonProcess(tmp_path / "lib.sqlite", speed=0)
    try:
        client = daemon.client()
        fb = client.feedback()
        assert client.demonstration("start", "hanoi", "p01", timeout=30)["ok"]
        late = []
        moves = itertools.cycle(("move to left peg", "move to right peg"))
        for _ in range(40):
            verdict = client.instruction(next(moves), "p01", timeout=10)
            assert verdict["ok"], verdict
            queued = fb.drain()  # no waiting: what the client holds as the verdict returns
            if not any(m["ref"] == verdict["id"] and m["kind"] == "ack" for m in queued):
                late.append(verdict["id"])
            if not any(m["ref"] == verdict["id"] and m["kind"] in ("success", "error") for m in queued):
                fb.wait(lambda m: m["ref"] == verdict["id"] and m["kind"] in ("success", "error"), 60)
        assert not late, f"{len(late)} of 40 acks were not yet queued when their verdict returned: {late}"
    finally:
        daemon.close()
