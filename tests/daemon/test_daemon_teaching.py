"""Issue 4 acceptance 1, 2, 6, 7: teaching over Zenoh against the real daemon process."""

import json
import subprocess
import sys

import pytest

from executive.memory import Library
from studies.hanoi_instructions import solving_script

from daemon_helpers import DaemonProcess, control, get, instruct, library_json

pytestmark = pytest.mark.daemon


@pytest.fixture
def daemon(tmp_path):
    d = DaemonProcess(tmp_path / "lib")
    yield d
    d.close()


def comparable(steps):
    return [(s.instruction, s.result, s.reason, s.state_before, s.state_after, s.chosen_by) for s in steps]


def test_teach_optimal_demo_feedback_order_and_same_record_as_demonstrate(daemon, tmp_path):
    teacher, watcher = daemon.client(), daemon.client()
    watched = watcher.feedback()
    assert control(teacher, "start", "hanoi", "p07")["ok"]
    for text in solving_script("LLL"):
        verdict, msgs = instruct(teacher, text, "p07")
        assert verdict["ok"], verdict
        kinds = [m["kind"] for m in msgs]
        assert kinds[0] == "ack" and kinds[-1] == "success" and "progress" in kinds, (text, kinds)
        assert set(kinds[1:-1]) == {"progress"}
    assert control(teacher, "finish")["ok"]
    # the watcher saw every message, in order
    seqs = []
    while True:
        m = get(watched, 2.0)
        if m is None:
            break
        seqs.append(m["seq"])
    assert seqs == sorted(seqs) and len(seqs) == len(set(seqs)) and seqs[0] == 1 and seqs[-1] == len(seqs)
    teacher_seqs = [m["seq"] for m in teacher.feedback().drain()]
    assert set(teacher_seqs) <= set(seqs)

    script = tmp_path / "s.jsonl"
    script.write_text(json.dumps({"task": "hanoi", "instructor": "p07", "instructions": solving_script("LLL")}) + "\n")
    subprocess.run([sys.executable, "-m", "executive", "--library", str(tmp_path / "lib2"), "demonstrate", "hanoi",
                    "--script", str(script)], check=True, capture_output=True, timeout=300)
    daemon.terminate()
    over_zenoh = Library(tmp_path / "lib").demonstrations("hanoi")
    replayed = Library(tmp_path / "lib2").demonstrations("hanoi")
    assert len(over_zenoh) == len(replayed) == 1
    assert comparable(over_zenoh[0].steps) == comparable(replayed[0].steps)
    assert over_zenoh[0].complete and over_zenoh[0].initial_state == replayed[0].initial_state


def test_bad_input_never_stops_the_daemon(daemon):
    c = daemon.client()
    fb = c.feedback()
    assert control(c, "start", "hanoi", "p01")["ok"]
    bad = {
        "malformed JSON": b'{"text": "move to',
        "missing field": {"instructor": "p01"},
        "1 MB payload": {"text": "move to " + "x" * 1_000_000, "instructor": "p01"},
    }
    for what, payload in bad.items():
        v = c.send("instruction", payload, timeout=10)
        assert v["ok"] is False and v["id"] is None and v["error"], what
    assert "text" in c.send("instruction", bad["missing field"], timeout=10)["error"]
    v = c.instruction("jump to red disk", "p01")
    assert not v["ok"] and "unknown verb" in v["error"] and "move to" in v["error"]
    v = c.instruction("move to red disk", "p01")
    assert v["ok"]
    fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "success", 30)
    v = c.instruction("pick up red disk", "p01")
    assert not v["ok"] and "only the top disk moves" in v["error"]
    err = fb.wait(lambda m: m["kind"] == "error" and "only the top disk" in m["text"], 10)
    assert err["data"]["bad"] is True
    for kind, payload in [("interrupt", {"action": "explode"}), ("demonstration", {"action": "start", "task": "x", "bogus": 1}),
                          ("execute", {"initial": None}), ("correction", {"text": "move to left peg", "instructor": "p"})]:
        v = c.send(kind, payload, timeout=10)
        assert not v["ok"] and v["error"], kind
    verdict, msgs = instruct(c, "move to blue disk")
    assert verdict["ok"] and msgs[-1]["kind"] == "success"
    assert control(c, "finish")["ok"]
    daemon.terminate()
    demo = Library(daemon.library).demonstrations("hanoi")[0]
    assert demo.bad == 2  # the unknown verb and the failed precondition, counted as the seed counts them
    assert [s.instruction for s in demo.steps if s.result == "success"] == ["move to red disk", "move to blue disk", "done"]


def test_sigkill_mid_demonstration_keeps_every_reported_step(tmp_path):
    d = DaemonProcess(tmp_path / "lib")
    try:
        c = d.client()
        assert control(c, "start", "hanoi", "p09")["ok"]
        done = []
        for text in solving_script("LLL")[:6]:
            verdict, msgs = instruct(c, text, "p09")
            assert msgs[-1]["kind"] == "success"
            done.append(text)
        c.instruction(solving_script("LLL")[6], "p09")  # in flight when killed
        d.kill()
    finally:
        d.close()
    listing = [r for r in library_json(tmp_path / "lib") if r["kind"] == "demonstration"]
    assert len(listing) == 1 and listing[0]["complete"] is False
    demo = Library(tmp_path / "lib").demonstrations("hanoi")[0]
    stored = [s.instruction for s in demo.steps]
    assert stored[:6] == done and len(stored) <= 7


def test_sigterm_shuts_down_cleanly(tmp_path):
    d = DaemonProcess(tmp_path / "lib")
    try:
        c = d.client()
        assert control(c, "start", "hanoi", "p01")["ok"]
        instruct(c, "move to blue disk")
        assert d.terminate() == 0
        assert c.wait_for_daemon_gone(10)
    finally:
        d.close()
    demo = Library(tmp_path / "lib").demonstrations("hanoi")[0]
    assert [s.instruction for s in demo.steps] == ["move to blue disk"]


def test_demonstration_start_with_initial_and_busy_refusal(daemon):
    c = daemon.client()
    v = c.send("demonstration", {"action": "start", "task": "hanoi", "instructor": "p02",
                                 "initial": {"blue disk": "middle peg"}}, timeout=30)
    assert v["ok"], v
    state = c.wait_state(lambda s: s["mode"] == "teach", 10)
    assert state["state"]["blue disk"] == "middle peg"
    bad = c.send("demonstration", {"action": "start", "task": "hanoi", "initial": {"blue disk": "moon"}}, timeout=30)
    assert not bad["ok"] and "in progress" in bad["error"]
    assert not c.send("demonstration", {"action": "undo", "initial": {}}, timeout=10)["ok"]
    assert control(c, "abort")["ok"]
    bad = c.send("demonstration", {"action": "start", "task": "hanoi", "initial": {"blue disk": "moon"}}, timeout=30)
    assert not bad["ok"] and "moon" in bad["error"] and "right peg" in bad["error"]


def test_cli_clients_teach_prompt_watch_interrupt(daemon):
    import subprocess
    import sys
    c = daemon.client()  # waits until the daemon is up
    base = [sys.executable, "-m", "executive"]
    conn = ["--connect", daemon.endpoint, "--instructor", "p05"]
    watch = subprocess.Popen(base + ["watch", "--count", "4", "--no-state", *conn], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    while "watching" not in watch.stderr.readline():  # subscribed: it will see everything from here on
        assert watch.poll() is None
    prompt = subprocess.run(base + ["teach", "hanoi", *conn], input=":start hanoi\nmove to blue disk\njump\n:finish\n",
                            capture_output=True, text=True, timeout=120)
    assert prompt.returncode == 0, prompt.stderr
    assert "ack: move to blue disk" in prompt.stdout and "move to blue disk: success" in prompt.stdout
    assert "refused: unknown verb" in prompt.stdout
    out, _ = watch.communicate(timeout=60)
    assert "ack" in out and "success" in out
    one = subprocess.run(base + ["teach", "hanoi", "move to red disk", *conn], capture_output=True, text=True, timeout=120)
    assert one.returncode == 0 and "success" in one.stdout
    bad = subprocess.run(base + ["teach", "hanoi", "pick up red disk", *conn], capture_output=True, text=True, timeout=120)
    # a refused command moved nothing: an input error, exit 2 (issue 15 item 8; 4 is for a task that failed)
    assert bad.returncode == 2 and "only the top disk moves" in bad.stderr
    nothing = subprocess.run(base + ["interrupt", "stop", *conn], capture_output=True, text=True, timeout=120)
    assert nothing.returncode == 2 and "nothing is running" in nothing.stderr
    gone = subprocess.run(base + ["teach", "hanoi", "done", "--connect", "tcp/127.0.0.1:1", "--timeout", "1"],
                          capture_output=True, text=True, timeout=120)
    assert gone.returncode == 2 and "no daemon" in gone.stderr
