"""The daemon's `library` query, action `pull` (the page's pull button), refused clearly over a real daemon
process: the request's shape, pulling from itself, a robot nobody serves, and a client that tries to hand
the daemon a document of its own (provenance is only ever what the other robot served)."""

import sys
from pathlib import Path

import pytest

from executive.memory import Library

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "daemon"))
from daemon_helpers import DaemonProcess  # noqa: E402

pytestmark = pytest.mark.daemon


def test_bad_pull_requests_are_refused_naming_what_is_valid_and_store_nothing(tmp_path):
    daemon = DaemonProcess(tmp_path / "lib", "hanoi")
    try:
        c = daemon.client()
        cases = [({"action": "pull", "from": "pr2a"}, 'send {"action": "pull", "from": ROBOT, "name": NAME}'),
                 ({"action": "pull", "from": "pr2a", "name": "fetch", "document": {"ok": True, "kind": "subtask"}},
                  "unknown fields: document"),
                 ({"action": "pull", "from": "a/b", "name": "fetch"}, "library pull: from: "),
                 ({"action": "pull", "from": "pr2", "name": "fetch"}, "'pr2' is this robot; pull from another robot"),
                 ({"action": "pull", "from": "pr2z", "name": "fetch"}, "robot 'pr2z' did not answer within 3 s")]
        for request, expected in cases:
            answer = c.ask("library", request, timeout=20)
            assert answer["ok"] is False and expected in answer["error"], (request, answer)
        assert c.ask("library", {"action": "jump"})["error"].endswith("valid: list, rename, pull")
    finally:
        daemon.close()
    with Library(tmp_path / "lib") as library:
        assert library.diagram_names() == []
