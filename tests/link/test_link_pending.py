"""LinkServer with `submit`: the deciding thread answers each command itself, exactly once.

Server and client are two Zenoh sessions in this process (one layer's unit test); the daemon's use of
it runs across processes in tests/daemon and tests/security."""

from __future__ import annotations

import queue
import threading
import time

import pytest

from executive.link import LinkClient, LinkServer, Pending, Verdict, make_config
from link_daemon import free_endpoint


@pytest.fixture
def served():
    """A server whose commands wait in `taken` for the test (the 'main thread') to answer them."""
    taken: queue.Queue[Pending] = queue.Queue()
    ep = free_endpoint()
    server = LinkServer("pend", make_config("daemon", listen=ep), submit=taken.put, verdict_timeout=1.5)
    client = LinkClient("pend", make_config("client", connect=ep))
    assert client.wait_for_daemon(20)
    yield server, client, taken
    client.close()
    server.close()


def ask(client, text, out):
    out.append(client.instruction(text, "p01", timeout=20))


def test_the_deciding_thread_answers_and_the_caller_gets_that_verdict(served):
    server, client, taken = served
    out: list = []
    t = threading.Thread(target=ask, args=(client, "pick up red disk", out))
    t.start()
    pending = taken.get(timeout=20)
    assert pending.kind == "instruction" and pending.request.text == "pick up red disk"
    assert pending.request.instructor == "p01"
    assert pending.claim() and not pending.claim(), "a command is claimed once"
    assert pending.answer(Verdict.accept("cmd-1"))
    assert not pending.answer(Verdict.reject("twice")), "a second answer is not sent"
    t.join(20)
    assert out == [{"ok": True, "id": "cmd-1", "error": None}]
    assert server.stats()["accepted"] == 1 and server.pending() == 0


def test_invalid_requests_are_refused_in_the_callback_and_never_submitted(served):
    server, client, taken = served
    verdict = client.send("instruction", b'{"text": "pick up red disk"}', timeout=20)
    assert not verdict["ok"] and "'instructor' is missing" in verdict["error"]
    assert taken.empty() and server.stats()["invalid"] == 1


def test_a_command_nobody_claims_in_time_is_refused_and_then_cannot_be_claimed(served):
    server, client, taken = served
    t0 = time.monotonic()
    verdict = client.instruction("pick up red disk", "p01", timeout=20)
    waited = time.monotonic() - t0
    assert not verdict["ok"] and "did not answer the instruction" in verdict["error"]
    assert "not carried out" in verdict["error"]
    assert 1.0 < waited < 15, waited  # the watchdog's time-out, not the caller's
    late = taken.get(timeout=1)
    assert not late.claim(), "a command already refused must not be carried out"
    assert not late.answer(Verdict.accept("cmd-9"))


def test_close_refuses_what_is_still_waiting(served):
    server, client, taken = served
    out: list = []
    t = threading.Thread(target=ask, args=(client, "pick up red disk", out))
    t.start()
    taken.get(timeout=20)
    server.close()
    t.join(20)
    assert out and not out[0]["ok"] and "shutting down" in out[0]["error"]


def test_a_submitter_that_raises_still_answers():
    ep = free_endpoint()

    def broken(pending):
        raise RuntimeError("on purpose")

    with LinkServer("boom", make_config("daemon", listen=ep), submit=broken) as server, \
            LinkClient("boom", make_config("client", connect=ep)) as client:
        assert client.wait_for_daemon(20)
        verdict = client.instruction("pick up red disk", "p01", timeout=20)
        assert not verdict["ok"] and "internal error" in verdict["error"] and "on purpose" in verdict["error"]
        assert server.stats()["failed"] == 1


def test_exactly_one_of_handler_and_submit():
    with pytest.raises(TypeError, match="exactly one of handler"):
        LinkServer("x", make_config("daemon", listen=free_endpoint()))
