"""Issue 11: matching in the product. During a demonstration over Zenoh the robot offers known
subtasks from the first matching instruction, unbound parameters shown as `?`."""

import pytest

from daemon_helpers import DaemonProcess, control, get, instruct

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


def next_offer(fb, timeout=5.0):
    msg = get(fb, timeout)
    while msg is not None and msg["kind"] != "suggestions":
        msg = get(fb, 1.0)
    return msg


def test_offers_start_at_the_first_matching_instruction_with_unbound_parameters(lib):
    d = DaemonProcess(lib)
    try:
        c = d.client()
        fb = c.feedback()
        assert control(c, "start", "hanoi", "p40")["ok"]
        verdict, msgs = instruct(c, "move to blue disk", "p40")
        assert msgs[-1]["kind"] == "success"
        offer = next_offer(fb)
        assert offer is not None, "nothing offered after the first instruction of a known subtask"
        first = offer["data"]["suggestions"][0]
        assert (first["call"], first["name"], first["parameters"], first["unbound"]) == \
            ("fetch_put(blue disk, ?)", "fetch_put", {"A": "blue disk"}, ["B"])
        assert first["tasks"] == ["hanoi"]

        refused = c.demonstration("select", name="fetch_put(blue disk, ?)", timeout=30)
        assert not refused["ok"] and "choose B" in refused["error"]
        v = c.demonstration("select", name="fetch_put", args=["blue disk", "right peg"], timeout=30)
        assert v["ok"], v
        done = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error"), 60)
        assert done["kind"] == "success", done
        state = c.wait_state(lambda s: s["running"] is None and s["state"]["blue disk"] == "right peg", 10)
        assert state["state"]["right gripper"] == "empty"

        # the whole pattern typed by hand is one step at the task level: the tasks are ranked
        for text in ["move to green disk", "pick up green disk", "move to middle peg", "put green disk on middle peg"]:
            verdict, msgs = instruct(c, text, "p40")
            assert msgs[-1]["kind"] == "success"
        verdict, msgs = instruct(c, "move to blue disk", "p40")
        offer = next_offer(fb)
        while offer is not None and offer["data"]["suggestions"][0]["call"] != "fetch_put(blue disk, ?)":
            offer = next_offer(fb)
        assert offer is not None
        assert [t["task"] for t in offer["data"]["tasks"]] == ["hanoi"]
        assert control(c, "abort")["ok"]
    finally:
        d.close()

