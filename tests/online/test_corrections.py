"""Issue 11 acceptance 4: corrections that cannot hurt, over Zenoh with the real daemon.

A correction is checked like an instruction before it is accepted (a refused one changes no
diagram and stores nothing); every correction is listed and can be withdrawn, after which the
next run no longer follows it; a loop ends in `help` with reason `loop` at the first revisit.
"""

import json

import pytest

from executive.memory import Library
from studies.hanoi import ALL_CODES, code_from_state, study_demonstrations
from studies.hanoi_instructions import initial_for

from online_helpers import executive
from daemon_helpers import DaemonProcess, control

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


def unseen_code():
    seen = {code_from_state(state) for demo in study_demonstrations() for state, _ in demo}
    return next(code for code in ALL_CODES if code not in seen)


def until(fb, ref, kinds, timeout=120):
    return fb.wait(lambda m: m.get("ref") == ref and m["kind"] in kinds, timeout)


def test_a_correction_whose_precondition_fails_is_refused_and_changes_nothing(lib):
    with Library(lib) as library:
        versions_before = len(library.diagram_versions("hanoi"))
    d = DaemonProcess(lib)
    try:
        c = d.client()
        fb = c.feedback()
        v = c.execute("hanoi", initial_for(unseen_code()))
        helped = until(fb, v["id"], ("help", "done"))
        assert helped["kind"] == "help" and helped["data"]["state"]["robot"] == "home"
        refused = c.correction("pick up blue disk", "p09")
        assert not refused["ok"]
        assert "pick up blue disk" in refused["error"] and "move to blue disk" in refused["error"]
        assert c.interrupt("stop")["ok"]
        until(fb, v["id"], ("done",))
    finally:
        d.close()
    with Library(lib) as library:
        corrections = library.corrections("hanoi", include_withdrawn=True)
        assert all(cor.text != "pick up blue disk" for cor in corrections)
        stored = [e for r in library.executions("hanoi") for e in r.events if e["kind"] == "correction"]
        assert all(e["data"]["text"] != "pick up blue disk" for e in stored)
        if not corrections:
            assert len(library.diagram_versions("hanoi")) == versions_before


def test_a_withdrawn_correction_no_longer_affects_the_next_run(lib):
    d = DaemonProcess(lib)
    try:
        c = d.client()
        fb, announcements = c.feedback(), d.client().feedback()  # one subscription per client
        v = c.execute("hanoi", initial_for("LLM"))
        helped = until(fb, v["id"], ("help",))
        assert helped["data"]["reason"] == "ambiguous"
        # a legal but roundabout answer: blue disk back to the left peg (LLM → LLL), then on as learned
        assert c.correction("fetch_put(blue disk, left peg)", "p09")["ok"]
        done = until(fb, v["id"], ("done",))
        assert done["data"]["outcome"] == "success"
        learned = announcements.wait(lambda m: m["kind"] == "learned" and m["data"]["trigger"] == "correction", 60)
        assert learned["data"]["instructor"] == "p09" and learned["data"]["corrections"] == 1

        v = c.execute("hanoi", initial_for("LLM"))  # the correction is followed now: no help
        followed = until(fb, v["id"], ("help", "done"))
        assert followed["kind"] == "done" and followed["data"]["outcome"] == "success"
        assert followed["data"]["steps"][3]["instruction"] == "put blue disk on left peg"

        listed = [json.loads(line) for line in executive(lib, "library", "--kind", "correction", "--json").stdout.splitlines()]
        assert [(r["kind"], r["text"], r["withdrawn"], r["instructor"]) for r in listed] == \
            [("correction", "fetch_put(blue disk, left peg)", False, "p09")]
        out = executive(lib, "library", "withdraw", listed[0]["id"])
        assert out.returncode == 0, out.stderr
        assert "relearned hanoi" in out.stdout
        again = executive(lib, "library", "withdraw", listed[0]["id"])
        assert again.returncode == 2 and "already withdrawn" in again.stderr
        wrong = executive(lib, "library", "withdraw", "corr-999999-1")
        assert wrong.returncode == 2 and listed[0]["id"] in wrong.stderr  # names the valid ids

        v = c.execute("hanoi", initial_for("LLM"))
        after = until(fb, v["id"], ("help", "done"))
        assert after["kind"] == "help" and after["data"]["reason"] == "ambiguous"  # as before the correction
        assert c.interrupt("stop")["ok"]
    finally:
        d.close()
    listed = [json.loads(line) for line in executive(lib, "library", "--kind", "correction", "--json").stdout.splitlines()]
    assert [r["withdrawn"] for r in listed] == [True]
    text = executive(lib, "library", "--kind", "correction").stdout
    assert "WITHDRAWN" in text and "fetch_put(blue disk, left peg)" in text


def test_a_correction_loop_ends_in_help_with_reason_loop(lib):
    d = DaemonProcess(lib)
    try:
        c = d.client()
        fb = c.feedback()
        v = c.execute("hanoi", initial_for(unseen_code()), max_steps=200)
        assert until(fb, v["id"], ("help",))["data"]["reason"] == "unknown_state"
        # the task level decides on the disks alone: "move to blue disk" here is then chosen again and
        # again in the same state (the robot already stands at the blue disk)
        assert c.correction("move to blue disk", "p09")["ok"]
        helped = until(fb, v["id"], ("help", "done"))
        assert helped["kind"] == "help" and helped["data"]["reason"] == "loop", helped
        assert helped["data"]["options"] == ["move to blue disk"]
        assert c.interrupt("stop")["ok"]
        done = until(fb, v["id"], ("done",))
        ran = [s["instruction"] for s in done["data"]["steps"]]
        assert ran == ["move to blue disk", "move to blue disk"]  # the answer, then one revisit: no more
    finally:
        d.close()


def test_a_selected_subtask_that_would_loop_asks_for_help(lib):
    d = DaemonProcess(lib)
    try:
        c = d.client()
        fb = c.feedback()
        assert control(c, "start", "hanoi", "p31")["ok"]
        v = c.demonstration("select", name="fetch_put", args=["red disk", "red disk"], timeout=30)
        assert v["ok"], v
        about = [m for m in fb.collect(lambda m: m.get("ref") == v["id"] and m["kind"] == "help", 60)
                 if m.get("ref") == v["id"]]
        assert about[-1]["data"]["reason"] == "loop"
        ended = [m for m in about if m["kind"] == "error"]
        assert len(ended) == 1 and "loop" in ended[0]["text"]
        assert c.wait_state(lambda s: s["running"] is None and s["mode"] == "teach", 10)
        assert control(c, "abort")["ok"]
    finally:
        d.close()
    record = [r for r in Library(lib).demonstrations("hanoi") if r.instructor == "p31"][0]
    # home → at red disk, then "move to red disk" where it stands (nothing changes); the same choice
    # in that same state once more is the loop: two moves, never a third
    assert [s.instruction for s in record.steps if s.parent] == ["move to red disk", "move to red disk"]
