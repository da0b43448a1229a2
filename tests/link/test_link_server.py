"""The link across two processes: the toy daemon in its own process, clients in this one, loopback TCP."""

from __future__ import annotations

import json
import signal
import time

import pytest

from executive.link import NoReply

from link_daemon import Daemon


def is_ref(cid, kind):
    return lambda m: m["ref"] == cid and m["kind"] == kind


def test_an_accepted_instruction_gets_an_id_then_ack_progress_success(client):
    verdict = client.instruction("pick up red disk", "p01")
    assert verdict["ok"] is True and verdict["error"] is None and verdict["id"]
    cues = client.feedback().collect(is_ref(verdict["id"], "success"), timeout=20)
    mine = [m["kind"] for m in cues if m["ref"] == verdict["id"]]
    assert mine == ["ack", "progress", "progress", "success"]
    assert [m["data"]["fraction"] for m in cues if m["kind"] == "progress"] == [0.5, 1.0]
    state = client.wait_state(lambda s: s["mode"] == "idle", timeout=20)
    assert state == {"state": {"robot": "idle"}, "mode": "idle", "running": None}


BAD = [
    ("instruction", b'{"text": "pick up red disk"', ["malformed JSON"]),
    ("instruction", b'{"text": "pick up red disk"}', ["'instructor' is missing"]),
    ("instruction", b'{"text": "pick up red disk", "instructor": "p01", "speed": 9}', ["unknown field 'speed'"]),
    ("instruction", json.dumps({"text": "x" * 1_000_000, "instructor": "p01"}).encode(), ["64 KiB"]),
    ("interrupt", b'{"action": "jump"}', ["'jump'", "'pause', 'resume' or 'stop'"]),
    ("demonstration", b'{"action": "begin"}', ["'begin'", "'start'"]),
]


@pytest.mark.parametrize("kind,payload,words", BAD, ids=["json", "missing", "unknown", "1MB", "action", "demo"])
def test_invalid_input_gets_a_refusal_naming_the_problem_and_the_daemon_carries_on(client, kind, payload, words):
    verdict = client.send(kind, payload, timeout=20)
    assert verdict["ok"] is False and verdict["id"] is None
    for word in words:
        assert word in verdict["error"]
    after = client.instruction("pick up blue disk", "p01", timeout=20)
    assert after["ok"] is True


def test_handler_refusals_and_crashes_are_single_replies_and_not_fatal(client):
    refused = client.instruction("fly to the moon", "p01", timeout=20)
    assert refused["ok"] is False and "only does 'pick up X'" in refused["error"]
    err = client.wait_feedback(lambda m: m["kind"] == "error", timeout=20)
    assert err["ref"] is None and "fly to the moon" in err["text"]
    crashed = client.instruction("crash", "p01", timeout=20)
    assert crashed["ok"] is False and "internal error" in crashed["error"] and "on purpose" in crashed["error"]
    assert client.instruction("pick up green disk", "p01", timeout=20)["ok"] is True


def test_two_clients_see_every_feedback_message_in_the_same_order(daemon, client):
    other = daemon.client()
    try:
        assert other.wait_for_daemon(20)
        ids = [client.instruction(f"pick up disk {i}", "p01", timeout=20)["id"] for i in range(10)]
        assert all(ids)
        last = is_ref(ids[-1], "success")
        seen_a = client.feedback().collect(last, timeout=30)
        seen_b = other.feedback().collect(last, timeout=30)
        # the second client subscribed later, so compare from the first message both saw
        first_b = seen_b[0]["seq"]
        tail_a = [m for m in seen_a if m["seq"] >= first_b]
        assert [m["seq"] for m in tail_a] == [m["seq"] for m in seen_b]
        seqs = [m["seq"] for m in seen_b]
        assert seqs == list(range(seqs[0], seqs[0] + len(seqs))), "a feedback message was lost or reordered"
        for cid in ids:
            assert [m["kind"] for m in seen_b if m["ref"] == cid] == ["ack", "progress", "progress", "success"]
    finally:
        other.close()


def test_a_killed_daemon_disappears_from_liveliness_and_commands_then_fail_fast(fresh_daemon):
    c = fresh_daemon.client()
    try:
        assert c.wait_for_daemon(20) and c.daemon_alive
        assert c.instruction("pick up red disk", "p01", timeout=20)["ok"]
        fresh_daemon.signal(signal.SIGKILL)
        assert c.wait_for_daemon_gone(20), "the liveliness token outlived the killed daemon"
        assert not c.daemon_alive
        t0 = time.monotonic()
        with pytest.raises(NoReply, match="no reply on l3d/pr2/instruction"):
            c.instruction("pick up red disk", "p01", timeout=10)
        assert time.monotonic() - t0 < 10
        # a daemon restarted on the same endpoint is found again by the same client
        restarted = Daemon(endpoint=fresh_daemon.endpoint)
        try:
            assert c.wait_for_daemon(30), "the client did not reconnect to the restarted daemon"
            assert c.instruction("pick up red disk", "p01", timeout=20)["ok"]
        finally:
            restarted.stop()
    finally:
        c.close()


def test_sigterm_shuts_the_daemon_down_cleanly(fresh_daemon):
    c = fresh_daemon.client()
    try:
        assert c.wait_for_daemon(20)
        fresh_daemon.signal(signal.SIGTERM)
        assert fresh_daemon.proc.wait(timeout=20) == 0
        assert c.wait_for_daemon_gone(20)
        _, err = fresh_daemon.proc.communicate(timeout=20)
        assert "Traceback" not in err
    finally:
        c.close()


def test_clients_of_another_robot_do_not_reach_this_daemon(daemon):
    from executive.link import LinkClient, make_config
    with LinkClient("r2d2", make_config("client", connect=daemon.endpoint)) as stranger:
        assert not stranger.wait_for_daemon(0.5)
        with pytest.raises(NoReply, match="robot 'r2d2'"):
            stranger.interrupt("pause", timeout=2)


def test_feedback_published_from_four_threads_at_once_stays_gapless_and_ordered(client):
    verdict = client.execute("burst", max_steps=50)
    assert verdict["ok"]
    seen = []
    while len(seen) < 200:
        msg = client.feedback().get(timeout=20)
        if msg["ref"] == verdict["id"]:
            seen.append(msg)
    seqs = [m["seq"] for m in seen]
    assert seqs == list(range(seqs[0], seqs[0] + 200))
    for thread in range(4):  # each thread's own messages keep their order too
        assert [m["data"]["i"] for m in seen if m["data"]["thread"] == thread] == list(range(50))


def test_a_second_daemon_on_a_taken_endpoint_fails_with_a_clear_reason(daemon):
    from executive.link import LinkError, LinkServer, Verdict, make_config
    with pytest.raises(LinkError, match="Address already in use.*another daemon"):
        LinkServer("pr2", make_config("daemon", listen=daemon.endpoint), lambda k, r: Verdict.accept("x"))
