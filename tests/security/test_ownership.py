"""Who may command (PROTOCOL): instructor keys bind identity; a demonstration belongs to its instructor."""

from __future__ import annotations

import pytest
import zenoh

from daemon_helpers import DaemonProcess, library_json
from executive.link import LinkClient, make_config

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


@pytest.fixture(scope="module")
def daemon(tmp_path_factory):
    d = DaemonProcess(tmp_path_factory.mktemp("own") / "lib")
    d.client()  # waits until it is alive
    yield d
    d.close()


def as_(daemon: DaemonProcess, who: str | None) -> LinkClient:
    c = LinkClient("pr2", make_config("client", connect=daemon.endpoint), instructor=who)
    daemon.clients.append(c)
    assert c.wait_for_daemon(30)
    return c


def wait_connected(session: zenoh.Session, timeout: float = 30.0) -> None:
    import time
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if any(r.ok is not None for r in session.liveliness().get("l3d/pr2/alive", timeout=1)):
            return
    raise AssertionError("the daemon's liveliness token was never seen")


def test_demonstration_belongs_to_the_instructor_who_started_it(daemon):
    p01, p02 = as_(daemon, "p01"), as_(daemon, "p02")
    start = p01.demonstration("start", "hanoi", timeout=30)
    assert start["ok"], start
    rid = start["id"]
    try:
        v = p02.instruction("move to red disk", timeout=10)
        assert not v["ok"] and "the demonstration belongs to p01" in v["error"], v
        for action in ("undo", "finish", "abort"):
            v = p02.demonstration(action, timeout=10)
            assert not v["ok"] and "belongs to p01" in v["error"], (action, v)
        v = p02.demonstration("select", name="fetch_put", args=["red disk", "right peg"], timeout=10)
        assert not v["ok"] and "belongs to p01" in v["error"], v
        # the same refusals on the plain keys when the body names another instructor
        plain = as_(daemon, None)
        v = plain.instruction("move to red disk", "p02", timeout=10)
        assert not v["ok"] and "belongs to p01" in v["error"], v
        v = plain.demonstration("finish", instructor="p02", timeout=10)
        assert not v["ok"] and "belongs to p01" in v["error"], v
        # the owner still teaches and finishes
        v = p01.instruction("move to blue disk", timeout=10)
        assert v["ok"], v
        p01.wait_feedback(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error"), 60)
        assert p01.demonstration("finish", timeout=30)["ok"]
    finally:
        p01.demonstration("abort", timeout=30)
    rows = {r["id"]: r for r in library_json(daemon.library)}
    assert rows[rid]["instructor"] == "p01" and rows[rid]["complete"]
    from executive.memory import Library
    with Library(daemon.library) as lib:
        steps = lib.record(rid).steps
    assert [s.instruction for s in steps] == ["move to blue disk", "done"]
    assert {s.instructor for s in steps} == {"p01"}


def test_instructor_key_refuses_a_body_naming_someone_else(daemon):
    p02 = as_(daemon, "p02")
    v = p02.instruction("move to red disk", "p01", timeout=10)  # on l3d/pr2/instruction/p02, body says p01
    assert not v["ok"] and "names instructor 'p01'" in v["error"] and "l3d/pr2/instruction/p02" in v["error"], v
    v = p02.send("demonstration", {"action": "start", "task": "hanoi", "instructor": "p01"}, 10)
    assert not v["ok"] and "'p01'" in v["error"], v
    v = p02.send("correction", {"text": "move to red disk", "instructor": "p01"}, 10)
    assert not v["ok"] and "names instructor 'p01'" in v["error"], v
    v = p02.send("execute", {"task": "hanoi", "instructor": "p01"}, 10)
    assert not v["ok"] and "names instructor 'p01'" in v["error"], v


def test_instructor_key_fills_in_a_missing_name(daemon):
    p03 = as_(daemon, "p03")
    v = p03.send("demonstration", {"action": "start", "task": "hanoi"}, 30)  # no instructor field in the body
    assert v["ok"], v
    try:
        other = as_(daemon, "p04")
        refused = other.demonstration("abort", timeout=10)
        assert not refused["ok"] and "belongs to p03" in refused["error"], refused
    finally:
        assert p03.send("demonstration", {"action": "abort"}, 30)["ok"]
    rows = {r["id"]: r for r in library_json(daemon.library)}
    assert rows[v["id"]]["instructor"] == "p03"


def test_same_verdict_on_plain_and_instructor_keys(daemon):
    plain, mine = as_(daemon, None), as_(daemon, "p05")
    for kind, body in [("instruction", {"text": "fly to the moon", "instructor": "p05"}),
                       ("interrupt", {"action": "resume", "instructor": "p05"}),
                       ("demonstration", {"action": "undo", "instructor": "p05"}),
                       ("correction", {"text": "move to red disk", "instructor": "p05"})]:
        a, b = plain.send(kind, body, 10), mine.send(kind, body, 10)
        assert a["ok"] is b["ok"] is False and a["error"] == b["error"], (kind, a, b)


def test_wildcard_and_malformed_instructor_keys_are_refused(daemon):
    c = as_(daemon, None)
    with zenoh.open(make_config("client", connect=daemon.endpoint)) as s:
        wait_connected(s)
        for key in ("l3d/pr2/instruction/*", "l3d/pr2/instruction/p$*"):
            replies = list(s.get(key, payload=b'{"text": "move to red disk", "instructor": "p01"}', timeout=10))
            assert replies, key
            for r in replies:
                body = r.ok.payload.to_string()
                assert '"ok": false' in body and "concrete key" in body, (key, body)
    with pytest.raises(ValueError, match="one key"):
        c.send("instruction", {"text": "x", "instructor": "a/b"}, 5, instructor="a/b")


@pytest.fixture(scope="module")
def taught(tmp_path_factory):
    import subprocess
    import sys
    from studies.hanoi_instructions import study_script_lines
    lib = tmp_path_factory.mktemp("taught") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    for args in (["demonstrate", "hanoi", "--script", str(script)], ["learn", "hanoi"]):
        subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args],
                       check=True, capture_output=True, text=True, timeout=600)
    return lib


def test_only_the_runs_instructor_corrects_their_own_diagram(taught):
    from executive.memory import Library
    from studies.hanoi_instructions import initial_for
    with Library(taught) as lib:
        before = [v for v in lib.diagram_versions("hanoi") if v["instructor"] == "p01"]
    assert before, "learn made no diagram of p01's own"
    d = DaemonProcess(taught)
    try:
        d.client()
        p01, p02 = as_(d, "p01"), as_(d, "p02")
        v = p01.execute("hanoi", initial_for("LLM"))
        assert v["ok"], v
        p01.wait_feedback(lambda m: m.get("ref") == v["id"] and m["kind"] in ("help", "done"), 120)
        wrong = p02.correction("move to red disk", timeout=10)
        assert not wrong["ok"] and "belongs to p01" in wrong["error"], wrong
        p01.interrupt("stop", timeout=10)
    finally:
        d.close()
    with Library(taught) as lib:
        after = [v for v in lib.diagram_versions("hanoi") if v["instructor"] == "p01"]
        run = [r for r in lib.records("hanoi", "execution")][-1]
        events = lib.record(run.id).events
    assert after == before  # p01's diagram untouched
    assert not any(e["kind"] == "correction" and e["data"].get("instructor") == "p02" for e in events)


def test_a_second_daemon_with_the_same_robot_name_refuses_to_start(daemon, tmp_path):
    import subprocess
    import sys
    from daemon_helpers import free_endpoint
    cmd = [sys.executable, "-m", "executive", "--library", str(tmp_path / "lib2"), "run", "hanoi",
           "--listen", free_endpoint(), "--connect", daemon.endpoint, "--quiet"]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and "another daemon already serves robot 'pr2'" in out.stderr, out.stderr
    other = subprocess.Popen([*cmd[:-1], "--robot", "pr2b", "--quiet"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)  # another name on the same network is fine
    try:
        c = LinkClient("pr2b", make_config("client", connect=daemon.endpoint))
        try:
            assert c.wait_for_daemon(60), other.stderr.read() if other.poll() is not None else "not seen"
        finally:
            c.close()
    finally:
        other.terminate()
        other.communicate(timeout=60)
