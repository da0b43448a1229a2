"""Hypothesis against the real daemon process: every query of every kind gets a verdict, the daemon
stays alive, and a verdict says what happened (a refused start opens no record, an accepted one does)."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from daemon_helpers import DaemonProcess
from executive.link import COMMANDS, NoReply

pytestmark = [pytest.mark.daemon, pytest.mark.slow]

WORDS = ["move to", "pick up", "put", "on", "red disk", "green disk", "blue disk", "left peg", "middle peg",
         "right peg", "done", "undo", "fetch_put(red disk, right peg)", "with left gripper"]
nasty_text = st.one_of(
    st.text(max_size=40),
    st.lists(st.sampled_from(WORDS), min_size=1, max_size=5).map(" ".join),
    st.sampled_from(["\ud800", "p01\x1b[31m", "\u202eevil", "x" * 1001, "a/b", "*", "  ", "p01\x00"]),
)
names = st.one_of(st.sampled_from(["p01", "p02", "p03"]), nasty_text)
scalars = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), nasty_text,
                    st.integers(min_value=10**30, max_value=10**40))
initials = st.dictionaries(st.sampled_from(["red disk", "blue disk", "green disk", "sofa"]) | nasty_text,
                           st.sampled_from(["left peg", "middle peg", "right peg", "bin A"]) | scalars, max_size=3)

BODIES = {
    "instruction": st.fixed_dictionaries({"text": nasty_text, "instructor": names}),
    "correction": st.fixed_dictionaries({"text": nasty_text, "instructor": names}),
    "interrupt": st.fixed_dictionaries({"action": st.sampled_from(["pause", "resume", "stop", "jump"])},
                                       optional={"instructor": names}),
    "demonstration": st.fixed_dictionaries(
        {"action": st.sampled_from(["start", "undo", "finish", "abort", "select", "explode"])},
        optional={"task": st.sampled_from(["hanoi"]) | nasty_text, "instructor": names, "initial": initials,
                  "name": st.sampled_from(["fetch_put"]) | nasty_text, "args": st.lists(nasty_text, max_size=3)}),
    "execute": st.fixed_dictionaries({"task": st.sampled_from(["hanoi"]) | nasty_text},
                                     optional={"initial": initials | st.none(), "instructor": names,
                                               "max_steps": scalars}),
}
#: structure-aware bodies, a few extra or mistyped fields, and whole payloads of arbitrary shape
body_of = {kind: st.one_of(strat, st.builds(lambda b, k, v: {**b, k: v}, strat, st.text(max_size=8), scalars))
           for kind, strat in BODIES.items()}
raw_payloads = st.one_of(
    st.binary(max_size=200),
    st.integers(min_value=1, max_value=3000).map(lambda n: b"[" * n + b"]" * n),
    st.integers(min_value=1, max_value=6000).map(lambda n: b'{"text": ' + b"7" * n + b"}"),
    st.text(max_size=100).map(lambda t: t.encode("utf-8", "surrogatepass")),
)


@pytest.fixture(scope="module")
def daemon(tmp_path_factory):
    d = DaemonProcess(tmp_path_factory.mktemp("fuzz") / "lib")
    d.client()
    yield d
    d.close()


@pytest.fixture(scope="module")
def client(daemon):
    return daemon.client()


def records(daemon) -> int:
    path = daemon.library / "library.sqlite"
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as conn:
        return conn.execute("SELECT COUNT(*) FROM records").fetchone()[0]


def answer(client, kind, payload) -> dict:
    try:
        verdict = client.send(kind, payload, timeout=30)
    except NoReply as exc:
        pytest.fail(f"{kind} {payload!r:.200} went unanswered: {exc}")
    assert set(verdict) == {"ok", "id", "error"} and (verdict["ok"] is True) == (verdict["error"] is None), verdict
    return verdict


def tidy(client):
    """Leave no demonstration, run or pause behind, so that the next example starts from idle."""
    client.send("interrupt", {"action": "stop"}, 30)
    for who in ("p01", "p02", "p03", None):
        client.send("demonstration", {"action": "abort", **({"instructor": who} if who else {})}, 30)


@settings(max_examples=120, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.sampled_from(COMMANDS).flatmap(lambda k: st.tuples(st.just(k), body_of[k])))
@example(("demonstration", {"action": "start", "task": "hanoi", "instructor": "\ud800"}))  # issue 13: half-applied
@example(("instruction", {"text": "move to red disk", "instructor": "\udfff"}))
def test_structured_requests_are_all_answered_and_verdicts_match_the_library(daemon, client, case):
    kind, body = case
    before = records(daemon)
    payload = json.dumps(body, default=str).encode("utf-8", "surrogatepass")
    verdict = answer(client, kind, payload)
    opened = records(daemon) - before
    if kind == "demonstration" and body["action"] == "start":
        assert opened == (1 if verdict["ok"] else 0), (body, verdict, opened)
    elif kind != "execute":
        assert opened == 0, (body, verdict, opened)
    if not verdict["ok"]:
        assert "internal error" not in verdict["error"], verdict
    tidy(client)


@settings(max_examples=150, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.sampled_from(COMMANDS), raw_payloads)
@example("instruction", b'{"text": ' + b"[" * 1000 + b"]" * 1000 + b', "instructor": "p01"}')  # issue 13: no reply
@example("demonstration", b'{"action": "start", "task": "hanoi", "n": ' + b"1" * 5000 + b"}")
@example("execute", b'{"task": "hanoi", "max_steps": ' + b"9" * 5000 + b"}")
@example("correction", b'{"text": "move to red disk", "instructor": "p01\xed\xa0\x80"}')
def test_raw_payloads_are_all_answered(daemon, client, kind, raw):
    verdict = answer(client, kind, raw)
    assert "internal error" not in (verdict["error"] or ""), verdict


def test_daemon_alive_and_library_readable_after_the_fuzz(daemon, client):
    assert daemon.proc.poll() is None and client.daemon_alive
    assert answer(client, "interrupt", b'{"action": "resume"}')["ok"] in (True, False)
    for args in (["library", "--json"],):
        out = subprocess.run([sys.executable, "-m", "executive", "--library", str(daemon.library), *args],
                             capture_output=True, text=True, timeout=120)
        assert out.returncode == 0, out.stderr
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.strip()]
    for row in rows:
        log = subprocess.run([sys.executable, "-m", "executive", "--library", str(daemon.library), "log", row["id"]],
                             capture_output=True, text=True, timeout=120)
        assert log.returncode == 0, log.stderr
        assert "\x1b" not in log.stdout
