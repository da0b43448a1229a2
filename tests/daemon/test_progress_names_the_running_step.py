"""Regression: the first progress cue of every instruction after the first said "success" — the
previous step's leaf, still the tree's tip before the new step's first tick, lent it its final
message. A person watching (`executive teach`, the page) read "progress [cmd-2] success" while the
pick-up had not started. Found teaching hanoi one command at a time with `executive teach`."""

from __future__ import annotations

import pytest

from daemon_helpers import DaemonProcess

pytestmark = pytest.mark.daemon

STEPS = ("move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg")


@pytest.mark.parametrize("in_demonstration", [False, True])
def test_each_instructions_progress_names_that_instruction(tmp_path, in_demonstration):
    daemon = DaemonProcess(tmp_path / "lib.sqlite", speed=0)
    try:
        client = daemon.client()
        fb = client.feedback()
        if in_demonstration:
            assert client.demonstration("start", "hanoi", "p01", timeout=30)["ok"]
        for text in STEPS:
            verdict = client.instruction(text, "p01", timeout=10)
            assert verdict["ok"], verdict
            seen = fb.collect(lambda m: m["ref"] == verdict["id"] and m["kind"] in ("success", "error"), 60)
            progress = [m["text"] for m in seen if m["ref"] == verdict["id"] and m["kind"] == "progress"]
            assert progress, f"no progress cue for {text!r}: {seen}"
            for said in progress:
                assert text in said, f"the progress of {text!r} said {said!r}"
            assert seen[-1]["kind"] == "success", seen[-1]
    finally:
        daemon.close()
