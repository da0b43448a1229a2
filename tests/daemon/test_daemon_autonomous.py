"""Issue 4 acceptance 4 and 5: corrections and interrupts over Zenoh, the daemon a separate process."""

import subprocess
import sys
import time

import pytest

from executive.memory import Library
from studies.hanoi_instructions import initial_for, solving_script, study_script_lines

from executive.session.demo import correction_for

from daemon_helpers import DaemonProcess, control, get, instruct

pytestmark = pytest.mark.daemon


@pytest.fixture(scope="module")
def taught_library(tmp_path_factory):
    lib = tmp_path_factory.mktemp("taught") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    run = lambda *a: subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *a],
                                    check=True, capture_output=True, text=True, timeout=600)
    run("demonstrate", "hanoi", "--script", str(script))
    run("learn", "hanoi")
    return lib


def wait_done(fb, ref, timeout=120):
    return fb.wait(lambda m: m.get("ref") == ref and m["kind"] in ("done", "help"), timeout)


def test_correction_answers_help_and_next_run_needs_none(taught_library):
    d = DaemonProcess(taught_library)
    try:
        c = d.client()
        fb = c.feedback()
        v = c.execute("hanoi", initial_for("LLM"))
        assert v["ok"], v
        helpmsg = wait_done(fb, v["id"])
        assert helpmsg["kind"] == "help" and helpmsg["data"]["reason"] in ("ambiguous", "unknown_state")
        state = c.wait_state(lambda s: s["mode"] == "autonomous", 10)
        assert state["running"] is None  # waiting, nothing moves
        assert helpmsg["data"]["reason"] == "ambiguous"  # LLM: the two study demonstrations disagree
        assert sorted(helpmsg["data"]["options"]) == ["fetch_put(blue disk, left peg)", "fetch_put(green disk, right peg)"]
        answer = correction_for(helpmsg["data"])
        assert answer == "fetch_put(blue disk, right peg)"  # the shortest way on: LLM → LLR, on the optimal path
        assert answer in helpmsg["data"]["choices"]
        cv = c.correction(answer, "p03")
        assert cv["ok"], cv
        done = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "done", 120)
        assert done["data"]["outcome"] == "success" and done["data"]["goal_reached"] is True
        assert done["data"]["steps"][0] == {"instruction": "move to blue disk", "chosen_by": "subtask",
                                            "result": "success"}
        v2 = c.execute("hanoi", initial_for("LLM"))
        again = wait_done(fb, v2["id"])
        assert again["kind"] == "done" and again["data"]["outcome"] == "success"
        assert all(s["chosen_by"] != "instructor" for s in again["data"]["steps"])
    finally:
        d.close()
    lib = Library(taught_library)
    runs = lib.executions("hanoi")
    corrected = [e for r in runs for e in r.events if e["kind"] == "correction"]
    assert corrected and corrected[0]["data"]["instructor"] == "p03"
    assert len(lib.diagram_versions("hanoi")) >= 2  # the on-line update was stored as a new version


def test_correction_replacing_a_step_backtracks_it(taught_library):
    d = DaemonProcess(taught_library, speed=2.0)
    try:
        c = d.client()
        fb = c.feedback()
        v = c.execute("hanoi", None)
        first = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "success", 60)
        assert first["data"]["instruction"] == "move to blue disk"
        fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "progress"
                and m["data"]["instruction"] == "pick up blue disk", 30)
        cv = c.correction("move to green disk", "p04")  # replaces the pick up in motion
        assert cv["ok"], cv
        nxt = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error"), 60)
        assert nxt["data"]["instruction"] == "move to green disk" and nxt["data"]["chosen_by"] == "instructor"
        assert c.interrupt("stop")["ok"]
        fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "done", 30)
    finally:
        d.close()
    run = Library(taught_library).executions("hanoi")[-1]
    steps = run.steps
    assert [s.instruction for s in steps[:2]] == ["move to blue disk", "move to green disk"]
    # the pick up was backtracked before the correction ran: nothing is held, the disk is back on its peg
    assert steps[1].state_before == steps[0].state_after
    assert steps[1].state_before["right gripper"] == "empty" and steps[1].state_before["blue disk"] == "left peg"
    assert any(e["kind"] == "correction" and e["data"]["replaces"] == "pick up blue disk" for e in run.events)


def test_pause_halts_a_running_put_resume_finishes_stop_ends(tmp_path):
    d = DaemonProcess(tmp_path / "lib", speed=1.0)
    try:
        c = d.client()
        states = c.states()
        for text in solving_script("LLL")[:3]:
            verdict, msgs = instruct(c, text)
            assert msgs[-1]["kind"] == "success"
        latencies = []
        fb = c.feedback()
        v = c.instruction("put blue disk on right peg", "p01")
        assert v["ok"]
        fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "progress", 10)
        time.sleep(0.3)  # let the put get under way (this is the scenario, not synchronisation)
        states.drain()
        t0 = time.perf_counter()
        assert c.interrupt("pause")["ok"]
        paused = states.wait(lambda s: s["mode"] == "paused" and s["running"] is None, 5)
        latencies.append(time.perf_counter() - t0)
        assert latencies[0] < 1.0  # generous; bench/link.py reports the figure
        frozen = paused["state"]
        assert frozen["blue disk"] == "right gripper"
        # while paused the halted put neither progresses nor completes (what it said before is drained)
        drained_by = time.time() + 0.2
        while get(fb, drained_by - time.time()) is not None:
            pass
        quiet_until, while_paused = time.time() + 0.5, []
        while (msg := get(fb, quiet_until - time.time())) is not None:
            while_paused.append(msg)
        assert not [m for m in while_paused if m.get("ref") == v["id"] and m["kind"] in ("progress", "success")]
        assert c.interrupt("resume")["ok"]
        ok = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error"), 30)
        assert ok["kind"] == "success"
        final = c.wait_state(lambda s: s["state"]["blue disk"] == "right peg", 10)
        assert final["mode"] == "idle"
        v = c.instruction("move to green disk", "p01")
        assert v["ok"]
        assert c.interrupt("stop")["ok"]
        stopped = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "error", 10)
        assert "stopped" in stopped["text"]
        assert c.wait_state(lambda s: s["state"]["robot"] == "at right peg" and s["running"] is None, 10)
    finally:
        d.close()


def test_stop_ends_autonomous_run_with_outcome_stopped(taught_library):
    d = DaemonProcess(taught_library, speed=1.0)
    try:
        c = d.client()
        fb = c.feedback()
        v = c.execute("hanoi", None)
        fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "progress", 30)
        assert c.interrupt("pause")["ok"]
        c.wait_state(lambda s: s["mode"] == "paused", 5)
        assert c.interrupt("stop")["ok"]
        done = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "done", 10)
        assert done["data"]["outcome"] == "stopped"
        assert c.wait_state(lambda s: s["mode"] == "idle", 5)
    finally:
        d.close()


def test_known_subtask_is_offered_and_selected_during_a_demonstration(taught_library, tmp_path):
    """Issue 6 (section 5.6): the daemon offers a known subtask; `select` lets the robot complete it."""
    import shutil
    lib = tmp_path / "lib"
    shutil.copytree(taught_library, lib)
    d = DaemonProcess(lib)
    try:
        c = d.client()
        fb = c.feedback()
        assert control(c, "start", "hanoi", "p30")["ok"]
        offers = []
        for text in ["move to blue disk", "pick up blue disk", "move to right peg"]:
            verdict, msgs = instruct(c, text, "p30")
            assert msgs[-1]["kind"] == "success"
            got = get(fb, 2.0)
            while got is not None and got["kind"] != "suggestions":
                got = get(fb, 0.5)
            offers.append(got)
        assert offers[-1] is not None, "no suggestions after three matching instructions"
        first = offers[-1]["data"]["suggestions"][0]
        assert first["call"] == "fetch_put(blue disk, right peg)"
        assert first["parameters"] == {"A": "blue disk", "B": "right peg"} and first["likelihood"] > 0
        v = c.demonstration("select", name="fetch_put", args=["blue disk", "right peg"], timeout=30)
        assert v["ok"], v
        done = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error"), 60)
        assert done["kind"] == "success"
        state = c.wait_state(lambda s: s["running"] is None and s["state"]["blue disk"] == "right peg", 10)
        assert state["state"]["right gripper"] == "empty"
        v = c.demonstration("select", name="no_such_skill", args=["x"], timeout=30)
        assert not v["ok"] and "fetch_put" in v["error"]
        assert control(c, "finish")["ok"]
    finally:
        d.close()
    from executive.session.learning import demonstrations
    # one disk moved, then Finished: the goal was not reached, so the record is kept but not learned from
    assert not [x for x in demonstrations(Library(lib), "hanoi") if x["instructor"] == "p30"]
    demo = [x for x in demonstrations(Library(lib), "hanoi", include_failed=True) if x["instructor"] == "p30"][0]
    texts = [t for _, t in demo["steps"]]
    assert texts == ["move to blue disk", "pick up blue disk", "move to right peg", "fetch_put(blue disk, right peg)", "done"]
    record = [r for r in Library(lib).demonstrations("hanoi") if r.instructor == "p30"][0]
    inside = [s for s in record.steps if s.parent]
    assert [s.instruction for s in inside] == ["put blue disk on right peg"] and inside[0].chosen_by == "subtask"
