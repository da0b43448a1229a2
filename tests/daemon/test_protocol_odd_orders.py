"""The raw protocol driven the way a newcomer drives it: commands in odd orders (finish with nothing open,
undo at the start, execute during a demonstration, a correction with no run, start twice, resume when not
paused), fields of the wrong type, an instructor key that disagrees with the body — against a real daemon
process over Zenoh. Every query gets one verdict; a refusal says why; nothing is half-applied.

Found with my own probes: a second `start` was refused as "a demonstration of hanoi by None is in
progress", and `finish` / `undo` / `abort` / `select` naming another task (`{"action": "finish", "task":
"box_sorting"}` while hanoi was open) finished or undid the hanoi demonstration without a word."""

from __future__ import annotations

import json
import time

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from daemon_helpers import DaemonProcess, get

pytestmark = [pytest.mark.daemon, pytest.mark.slow]

SCENARIO_TASK = "hanoi"


@pytest.fixture(scope="module")
def daemon(tmp_path_factory):
    d = DaemonProcess(tmp_path_factory.mktemp("odd") / "lib")
    client = d.client(60)
    yield d, client
    d.close()


def _demonstration_open(client) -> bool:
    """Whether a demonstration is open, read from the daemon itself: with no diagram learned, `execute`
    is refused for the open demonstration first, otherwise for the missing diagram."""
    verdict = client.send("execute", {"task": SCENARIO_TASK}, 10)
    assert not verdict["ok"], verdict
    return "demonstration is in progress" in verdict["error"]


def _settle(client, verdict: dict, fb) -> None:
    """Wait for an accepted instruction's result, so the next command does not meet a busy robot by chance."""
    deadline = time.time() + 60
    while verdict.get("ok") and verdict["id"].startswith("cmd-") and time.time() < deadline:
        msg = get(fb, deadline - time.time())
        if msg is None or (msg.get("ref") == verdict["id"] and msg["kind"] in ("success", "error")):
            return


def _reset(client) -> None:
    client.send("interrupt", {"action": "resume"}, 10)
    client.send("demonstration", {"action": "abort"}, 10)  # the plain key names no one: anyone's to abort
    assert not _demonstration_open(client)


def _check_shape(verdict: dict) -> None:
    assert set(verdict) == {"ok", "id", "error"}, verdict
    if verdict["ok"]:
        assert isinstance(verdict["id"], str) and verdict["id"] and verdict["error"] is None, verdict
    else:
        assert verdict["id"] is None and isinstance(verdict["error"], str) and len(verdict["error"]) > 10, verdict
        assert " by None" not in verdict["error"] and "None's" not in verdict["error"], verdict


def test_an_action_naming_another_task_changes_nothing(daemon):
    _, client = daemon
    _reset(client)
    started = client.send("demonstration", {"action": "start", "task": "hanoi", "instructor": "p01"}, 10)
    assert started["ok"], started
    fb = client.feedback()
    moved = client.send("instruction", {"text": "move to blue disk", "instructor": "p01"}, 10)
    _settle(client, moved, fb)
    for action in ("undo", "finish", "abort", "select"):
        body = {"action": action, "task": "box_sorting", "instructor": "p01"}
        if action == "select":
            body["name"] = "fetch_put(blue disk, right peg)"
        verdict = client.send("demonstration", body, 10)
        _check_shape(verdict)
        assert not verdict["ok"], (action, verdict)
        assert "'hanoi'" in verdict["error"] and "'box_sorting'" in verdict["error"], verdict
        assert "nothing was done" in verdict["error"], verdict
        assert _demonstration_open(client), action
    # the demonstration is as it was: the step before the refusals is still there to undo, then finish
    undone = client.send("demonstration", {"action": "undo", "task": "hanoi", "instructor": "p01"}, 10)
    assert undone["ok"], undone
    finished = client.send("demonstration", {"action": "finish", "instructor": "p01"}, 10)
    assert finished["ok"] and finished["id"] == started["id"], finished


def test_a_second_start_names_who_holds_the_demonstration(daemon):
    _, client = daemon
    _reset(client)
    assert client.send("demonstration", {"action": "start"}, 10)["ok"]  # plain key, nobody named
    again = client.send("demonstration", {"action": "start", "instructor": "p02"}, 10)
    _check_shape(again)
    assert not again["ok"] and "an unnamed instructor" in again["error"], again
    assert '{"action": "abort"}' in again["error"], again
    mine = client.send("demonstration", {"action": "start", "instructor": "p02"}, 10, instructor="p02")
    assert not mine["ok"] and "finish or abort it first" in mine["error"], mine
    _reset(client)


# ---- generated sequences ----------------------------------------------------------------------------

INSTRUCTORS = st.sampled_from([None, "p01", "p02"])
TASKS = st.sampled_from([None, "hanoi", "box_sorting"])


@st.composite
def commands(draw):
    """One command: (kind, body, key instructor or None for the plain key)."""
    kind = draw(st.sampled_from(["demonstration"] * 4 + ["instruction"] * 2 + ["interrupt", "correction",
                                                                                "execute", "junk"]))
    who = draw(INSTRUCTORS)
    if kind == "demonstration":
        action = draw(st.sampled_from(["start", "undo", "finish", "abort", "select"]))
        body = {"action": action, "task": draw(TASKS), "instructor": who}
        if action == "select":
            body["name"] = "fetch_put"
            body["args"] = ["blue disk", "right peg"]
    elif kind == "instruction":
        body = {"text": draw(st.sampled_from(["move to blue disk", "Pick up the blue disk.", "move to right peg",
                                              "put blue disk on right peg", "undo", "done", "fly away", 5])),
                "instructor": who or "p01"}
    elif kind == "interrupt":
        body = {"action": draw(st.sampled_from(["pause", "resume", "stop", "jump"]))}
    elif kind == "correction":
        body = {"text": "move to red disk", "instructor": who or "p01"}
    elif kind == "execute":
        body = {"task": draw(st.sampled_from(["hanoi", "nosuch"])), "max_steps": draw(st.sampled_from([5, 0, "5"]))}
    else:
        kind = draw(st.sampled_from(["instruction", "demonstration", "interrupt", "execute", "correction"]))
        body = draw(st.sampled_from(["", "[]", "{", '{"action": "start", "bogus": 1}', '"start"']))
    if isinstance(body, dict):
        body = {k: v for k, v in body.items() if v is not None}
    key_who = draw(st.sampled_from([None, "p01", "p02"]))
    return kind, body, key_who


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(sequence=st.lists(commands(), min_size=1, max_size=8))
def test_every_odd_sequence_gets_verdicts_and_the_demonstration_follows_them(daemon, sequence):
    d, client = daemon
    _reset(client)
    fb = client.feedback()
    fb.drain()
    open_task, owner = None, None  # the model: which demonstration is open, and whose
    for kind, body, key_who in sequence:
        verdict = client.send(kind, body, 10, instructor=key_who)
        _check_shape(verdict)
        _settle(client, verdict, fb)
        named = body.get("instructor") if isinstance(body, dict) else None
        if key_who is not None and named is not None and named != key_who:
            assert not verdict["ok"], (kind, body, key_who, verdict)  # (a malformed body is refused first)
            assert "names instructor" in verdict["error"] or "invalid" in verdict["error"], verdict
            continue
        who = named if named is not None else key_who
        if kind != "demonstration" or not isinstance(body, dict) or not verdict["ok"]:
            if kind == "demonstration" and isinstance(body, dict) and open_task is not None \
                    and body.get("action") != "start" and body.get("task") not in (None, open_task):
                assert not verdict["ok"], (body, verdict)  # another task's, or (checked first) another owner's
                assert "nothing was done" in verdict["error"] or "belongs to" in verdict["error"], verdict
            assert _demonstration_open(client) == (open_task is not None), (kind, body, verdict)
            continue
        action = body["action"]
        if open_task is not None and action != "start":  # accepted on the open demonstration: its own task,
            assert body.get("task") in (None, open_task), (body, verdict)  # and its owner (or no one named)
            assert owner is None or who is None or who == owner, (body, key_who, owner, verdict)
        if action == "start":
            assert open_task is None, (body, verdict)
            open_task, owner = body.get("task") or SCENARIO_TASK, who
        elif action in ("finish", "abort") and open_task is not None:
            open_task, owner = None, None
        assert _demonstration_open(client) == (open_task is not None), (kind, body, verdict)
    assert d.proc.poll() is None, d.stderr()
    assert client.wait_for_daemon(5)
