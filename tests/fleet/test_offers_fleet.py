"""Fleet offers inside the session layer (offers.offers_for with a stand-in for the daemon's FleetQueryables:
the documents are real ones, served by fleet.document from a real learned library; the end-to-end run over
real processes is in test_fleet.py)."""

from __future__ import annotations

import shutil

import pytest

from executive.memory import Library
from executive.session import fleet
from executive.session.offers import offers_for

pytestmark = pytest.mark.slow  # the session fixture `taught` demonstrates and learns 20 Hanoi studies (~40 s)


class _Fleet:
    """What offers_for reads of the daemon's FleetQueryables: remote() and feedback()."""

    def __init__(self, remote: dict) -> None:
        self._remote, self.said = remote, []

    def remote(self) -> dict:
        return self._remote

    def feedback(self, kind, ref, text, data) -> None:
        self.said.append((kind, text, data))


@pytest.fixture
def served(taught, tmp_path):
    """Robot pr2a's fetch_put and hanoi as its daemon serves them (a copy of the taught library)."""
    shutil.copytree(taught, tmp_path / "a")
    with Library(tmp_path / "a") as a:
        return {"subtasks": {"fetch_put": fleet.document(a, "pr2a", "subtask", "fetch_put")},
                "tasks": {"hanoi": fleet.document(a, "pr2a", "task", "hanoi")}}


STATE = {"blue disk": "left peg", "green disk": "left peg", "red disk": "left peg", "robot": "at middle peg",
         "left gripper": "empty", "right gripper": "empty"}


def test_a_remote_subtask_is_offered_with_its_origin_and_pulled_once_when_accepted(served, tmp_path):
    seen = _Fleet({"pr2a": served})
    with Library(tmp_path / "b") as b:
        assert offers_for(b) == (None, None)  # fleet offers off: an empty library offers nothing
        live, runner = offers_for(b, seen)
        live.observe(STATE, "move to blue disk")
        (offer,) = [o.to_json() for o in live.suggestions() if o.name == "fetch_put"]
        assert offer["remote"] is True and offer["origin"]["robot"] == "pr2a" and "hanoi@pr2a" in offer["tasks"]
        assert b.diagram_names() == []  # offering stores nothing
        frame = runner.frame_for_call("fetch_put(blue disk, right peg)")
        assert frame.diagram == "fetch_put"
        (entry,) = b.diagram_versions("fetch_put")
        assert entry["meta"]["origin"]["robot"] == "pr2a" and entry["meta"]["source"] == "pull"
        assert [k for k, _t, d in seen.said] == ["success"] and seen.said[0][2]["pulled"]["stored"] is True
        runner.frame_for_call("fetch_put(green disk, right peg)")  # accepted again: already here, no second pull
        assert len(b.diagram_versions("fetch_put")) == 1 and len(seen.said) == 1
        (again,) = [o.to_json() for o in live.suggestions() if o.name == "fetch_put"]
        assert again["remote"] is False and again["origin"]["robot"] == "pr2a"


def test_a_local_subtask_of_the_same_name_wins(served, taught, tmp_path):
    shutil.copytree(taught, tmp_path / "b")
    other = {**served["subtasks"]["fetch_put"], "origin": {**served["subtasks"]["fetch_put"]["origin"], "robot": "pr2x"}}
    with Library(tmp_path / "b") as b:
        live, runner = offers_for(b, _Fleet({"pr2x": {"subtasks": {"fetch_put": other}, "tasks": {}}}))
        live.observe(STATE, "move to blue disk")
        (offer,) = [o.to_json() for o in live.suggestions() if o.name == "fetch_put"]
        assert "remote" not in offer and "origin" not in offer  # learned here
        before = len(b.diagram_versions("fetch_put"))
        runner.frame_for_call("fetch_put(blue disk, right peg)")
        assert len(b.diagram_versions("fetch_put")) == before


def test_accepting_a_remote_offer_that_can_no_longer_be_stored_is_refused_with_why(served, tmp_path):
    seen = _Fleet({"pr2a": served})
    with Library(tmp_path / "b") as b:
        live, runner = offers_for(b, seen)
        # meanwhile this robot learned a skill of that name itself: the pull must not replace it
        b.save_diagram("fetch_put", served["subtasks"]["fetch_put"]["blob"], kind="subtask", meta={"learned_in": "x"})
        with pytest.raises(KeyError, match="already has a subtask named 'fetch_put' \\(learned here\\); rename it"):
            runner.frame_for_call("fetch_put(blue disk, right peg)")
        assert len(b.diagram_versions("fetch_put")) == 1 and seen.said == []


def test_a_malformed_call_is_refused_before_any_pull(served, tmp_path):
    with Library(tmp_path / "b") as b:
        _live, runner = offers_for(b, _Fleet({"pr2a": served}))
        with pytest.raises((KeyError, ValueError)):
            runner.frame_for_call("fetch_put(blue disk)")
        assert b.diagram_names() == []
