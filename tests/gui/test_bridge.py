"""The page server's fan-out (executive.gui.server.Bridge), without Zenoh or a browser: what each open
page is sent for the publications the server's one Zenoh client receives."""

from __future__ import annotations

import json

from executive.gui.server import Bridge


class _PageSide:
    """A page's outgoing queue as the Bridge sees it: it records what it is sent."""

    def __init__(self) -> None:
        self.sent: list[dict] = []

    def text(self, msg) -> None:
        self.sent.append(json.loads(msg) if isinstance(msg, str) else msg)


def _bridge_with_pages(n: int) -> tuple[Bridge, list[_PageSide]]:
    bridge = Bridge("pr2", config=None)  # never started: no Zenoh session is opened
    pages = [_PageSide() for _ in range(n)]
    bridge.pages.update(pages)
    return bridge, pages


def test_an_unchanged_state_is_not_passed_on_again():
    # the daemon repeats an unchanged state about every other time while the robot moves
    bridge, (page,) = _bridge_with_pages(1)
    idle = {"state": {"robot": "home", "blue disk": "left peg"}, "mode": "teach", "running": None}
    moving = {**idle, "running": "move to left peg"}
    for msg in (idle, dict(idle), moving, json.loads(json.dumps(moving)), idle, idle):
        bridge._on_state(msg)
    assert [m["msg"]["running"] for m in page.sent] == [None, "move to left peg", None]
    assert all(m["type"] == "state" for m in page.sent)
    assert bridge.state == idle  # a page opened now is greeted with the newest state


def test_every_page_gets_every_feedback_in_order():
    bridge, pages = _bridge_with_pages(3)
    kinds = ["ack", "progress", "success", "ack", "error"]
    for seq, kind in enumerate(kinds):
        bridge._on_feedback({"seq": seq, "kind": kind, "ref": f"cmd-{seq // 3}", "text": kind, "data": {}})
    for page in pages:
        assert [(m["msg"]["seq"], m["msg"]["kind"]) for m in page.sent] == list(enumerate(kinds))
    assert [m["kind"] for m in bridge.history] == kinds
