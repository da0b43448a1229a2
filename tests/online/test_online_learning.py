"""Issue 11 acceptance 1: taught over Zenoh, the daemon learns on its own; no `executive learn`.

A real `executive run` process, real Zenoh between processes, a real SQLite library.
"""

import json

import pytest

from executive.memory import Library
from executive.session.demo import Instructor
from studies.hanoi import ALL_CODES, code_from_state, study_demonstrations
from studies.hanoi_instructions import initial_for, study_script_lines

from daemon_helpers import DaemonProcess

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


def run_from(client, fb, code):
    v = client.execute("hanoi", initial_for(code), timeout=30)
    assert v["ok"], v
    ack = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "ack", 30)
    end = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] in ("done", "help"), 120)
    return ack, end


def test_taught_over_zenoh_the_next_run_uses_what_was_learned(tmp_path):
    lib = tmp_path / "lib"
    lines = [json.loads(line) for line in study_script_lines()]
    seen = {code_from_state(state) for demo in study_demonstrations() for state, _ in demo}
    unseen = next(code for code in ALL_CODES if code not in seen)
    d = DaemonProcess(lib)
    try:
        c = d.client()
        fb = c.feedback()
        announcements = d.client().feedback()  # a second client: the teacher consumes c's feedback
        v = c.execute("hanoi", None, timeout=30)
        assert not v["ok"] and "no diagram" in v["error"]  # nothing taught yet
        teacher = Instructor(c, lambda _text: None)
        for line in lines:
            teacher.teach(line)
        announced = []
        while not announced or announced[-1]["data"]["demonstrations"] < len(lines):
            announced.append(announcements.wait(lambda m: m["kind"] in ("learned", "error") and m["ref"] is None, 120))
            assert announced[-1]["kind"] == "learned", announced[-1]
        # one announcement per demonstration, unless two coalesced while the worker was busy
        assert len(lines) // 2 <= len(announced) <= len(lines)
        assert [m["data"]["demonstrations"] for m in announced] == sorted(m["data"]["demonstrations"] for m in announced)
        last = announced[-1]["data"]
        assert set(last) >= {"task", "instructor", "version", "seconds"}
        assert (last["task"], last["instructor"]) == ("hanoi", lines[-1]["instructor"])
        assert last["seconds"] > 0 and isinstance(last["version"], int)
        versions = [m["data"]["version"] for m in announced]
        assert versions == sorted(versions) and len(set(versions)) == len(versions)

        ack, end = run_from(c, fb, "LLL")
        assert ack["data"]["version"] == last["version"]  # the run decides with the announced version
        assert end["kind"] == "done", end
        assert end["data"]["outcome"] == "success" and end["data"]["goal_reached"] is True
        assert all(s["chosen_by"] != "instructor" for s in end["data"]["steps"])

        _ack, end = run_from(c, fb, unseen)
        assert end["kind"] == "help" and end["data"]["reason"] == "unknown_state", (unseen, end)
        assert c.interrupt("stop")["ok"]
    finally:
        d.close()
    with Library(lib) as library:
        saved = library.diagram_versions("hanoi")
    # a shared version per announcement, and each instructor's own policy
    assert sum(1 for v in saved if v["instructor"] is None) == len(announced)
    assert {v["instructor"] for v in saved} - {None} == {line["instructor"] for line in lines}
