"""The head camera renders only while someone watches it (a subscriber to l3d/<robot>/camera).

Why a user notices: a frame costs the renderer 25-90 ms of a core; a daemon that rendered one after
every step for nobody slowed every command's verdict on a 2-core machine. A page or `watch` that
subscribes later must still get its first frame at once, and frames while the robot moves."""

from __future__ import annotations

import queue
import time

import pytest

from daemon_helpers import DaemonProcess

pytestmark = pytest.mark.daemon

STEPS = ("move to left peg", "move to right peg", "move to middle peg")


def _teach(client, texts):
    fb = client.feedback()
    for text in texts:
        verdict = client.instruction(text, "p01", timeout=10)
        assert verdict["ok"], verdict
        fb.wait(lambda m: m["ref"] == verdict["id"] and m["kind"] in ("success", "error"), 60)


def test_no_frames_for_nobody_and_a_viewer_gets_them_at_once(tmp_path):
    daemon = DaemonProcess(tmp_path / "lib.sqlite", speed=0)
    try:
        client = daemon.client()
        assert client.demonstration("start", "hanoi", "p01", timeout=30)["ok"]
        _teach(client, STEPS)  # three steps ended, each of which would have wanted a frame
        deadline = time.monotonic() + 8  # a watched daemon's renderer is up and has drawn these steps by then
        while time.monotonic() < deadline:
            rendered = client.ask("view", {}, timeout=10)["render"]["frames"]
            assert rendered == 0, f"{rendered} frames were rendered while nobody subscribed to the camera"
            time.sleep(0.5)

        frames: queue.Queue = queue.Queue()
        client.listen("camera", lambda png, encoding, stamp: frames.put((png, time.monotonic())), raw=True)
        png, _ = frames.get(timeout=20)  # generous: the renderer's first frame builds its world
        assert png[:8] == b"\x89PNG\r\n\x1a\n", "the first frame to a new viewer is not a PNG"
        while not frames.empty():
            frames.get_nowait()
        _teach(client, ("move to left peg",))  # motion while watched: frames keep coming
        png, _ = frames.get(timeout=20)
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        assert client.ask("view", {}, timeout=10)["render"]["frames"] >= 2
    finally:
        daemon.close()
