"""LinkClient's asyncio path (send_async / ask_async, used by the page server) against the toy daemon
in its own process: the same verdicts, refusals and NoReply texts as the blocking path, each await
gets its own reply, and a caller that gives up leaves nothing behind in the event loop."""

from __future__ import annotations

import asyncio
import concurrent.futures
import re

import pytest
import zenoh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from executive.link import LinkClient, NoReply, make_config

from link_daemon import free_endpoint


def run(coro, errors: list | None = None):
    """Run `coro` in a fresh event loop; exceptions the loop saw (a callback that failed) go to `errors`.

    The loop runs in a thread of its own: a test in the same process before this one (Playwright's sync
    API, the page tests) may have left an event loop running in the main thread, where asyncio.run()
    refuses to start (found by the clean-clone CI run)."""
    async def main():
        if errors is not None:
            asyncio.get_running_loop().set_exception_handler(lambda _loop, ctx: errors.append(ctx))
        return await coro
    with concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="test-loop") as pool:
        return pool.submit(asyncio.run, main()).result()


def same_shape(a: dict, b: dict) -> None:
    """Two verdicts for the same request: equal, except for the id an accepted command is given."""
    assert set(a) == set(b) == {"ok", "id", "error"}
    assert a["ok"] == b["ok"] and a["error"] == b["error"]
    if a["ok"]:
        assert re.fullmatch(r"c\d+", a["id"]) and re.fullmatch(r"c\d+", b["id"]) and a["id"] != b["id"]
    else:
        assert a["id"] is None and b["id"] is None


TEXTS = st.one_of(st.builds(lambda o: f"pick up {o}", st.sampled_from(["red disk", "blue disk", "cup"])),
                  st.sampled_from(["fly to the moon", "crash", "", "pick", "PICK UP red disk"]),
                  st.text(alphabet="abcdefghij klm", max_size=20))


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=TEXTS, own_key=st.booleans())
def test_send_async_gives_the_verdict_send_gives(client, text, own_key):
    kw = {"instructor": "p01"} if own_key else {}
    body = {"text": text, "instructor": "p01"}
    blocking = client.send("instruction", body, 20, **kw)
    awaited = run(client.send_async("instruction", body, 20, **kw))
    same_shape(blocking, awaited)


@pytest.mark.parametrize("payload,words", [
    (b'{"text": "pick up red disk"', ["malformed JSON"]),
    ('{"text": "pick up red disk"}', ["'instructor' is missing"]),
    ({"text": "pick up red disk", "instructor": "p01", "speed": 9}, ["unknown field 'speed'"]),
], ids=["bytes", "str", "mapping"])
def test_send_async_encodes_every_payload_type_as_send_does(client, payload, words):
    blocking = client.send("instruction", payload, 20)
    awaited = run(client.send_async("instruction", payload, 20))
    same_shape(blocking, awaited)
    for word in words:
        assert word in awaited["error"]


def test_concurrent_awaits_each_get_their_own_reply(client):
    async def many():
        texts = [f"pick up disk {i}" if i % 3 else f"jump {i}" for i in range(24)]
        verdicts = await asyncio.gather(*(client.send_async("instruction", {"text": t, "instructor": "p01"}, 20)
                                          for t in texts))
        return texts, verdicts
    texts, verdicts = run(many())
    for text, verdict in zip(texts, verdicts):
        if text.startswith("pick up"):
            assert verdict["ok"] is True and verdict["id"]
        else:
            assert verdict["ok"] is False and repr(text) in verdict["error"]
    ids = [v["id"] for v in verdicts if v["ok"]]
    assert len(ids) == len(set(ids)) == 16
    # and each id is the one of that instruction: its ack names the text that was sent
    acks = {}
    while len(acks) < 16:
        m = client.wait_feedback(lambda m: m["kind"] == "ack", timeout=20)
        acks[m["ref"]] = m["text"]
    for text, verdict in zip(texts, verdicts):
        if verdict["ok"]:
            assert acks[verdict["id"]] == f"ok: {text}"


def test_no_daemon_gives_the_same_no_reply_as_send(daemon):
    with LinkClient("r2d2", make_config("client", connect=daemon.endpoint), subscribe=False) as stranger:
        with pytest.raises(NoReply) as blocking:
            stranger.interrupt("pause", timeout=1)
        with pytest.raises(NoReply) as awaited:
            run(stranger.send_async("interrupt", {"action": "pause"}, 1))
        assert str(awaited.value) == str(blocking.value)
        assert "no reply on l3d/r2d2/interrupt within 1 s" in str(awaited.value)
        assert "robot 'r2d2' is not seen" in str(awaited.value)
        with pytest.raises(NoReply, match="no reply on l3d/r2d2/vocabulary within 1 s"):
            run(stranger.ask_async("vocabulary", {}, 1))


def test_a_caller_that_gives_up_leaves_no_error_in_the_loop():
    """A reply (and the query's end) that comes after its awaiting caller was cancelled is dropped quietly."""
    held: list[zenoh.Query] = []
    errors: list = []
    robot = "slowbot"  # answered by a peer here whose queryable holds each query until told to reply
    endpoint = free_endpoint()
    with zenoh.open(make_config("daemon", listen=endpoint)) as answerer:
        queryable = answerer.declare_queryable(f"l3d/{robot}/interrupt", held.append)
        with LinkClient(robot, make_config("client", connect=endpoint), subscribe=False) as client:
            async def give_up():
                deadline = asyncio.get_running_loop().time() + 20
                while True:  # until the queryable's declaration has reached the client's side
                    task = asyncio.ensure_future(client.send_async("interrupt", {"action": "pause"}, 10))
                    while not held and not task.done() and asyncio.get_running_loop().time() < deadline:
                        await asyncio.sleep(0.01)
                    if held:
                        break
                    assert asyncio.get_running_loop().time() < deadline, "the held queryable was never reached"
                    with pytest.raises(NoReply):  # nobody to answer yet: Zenoh ends the query at once
                        await task
                task.cancel()  # the caller gives up while the query is still open
                with pytest.raises(asyncio.CancelledError):
                    await task
                query = held.pop()
                query.reply(query.key_expr, b'{"ok": true, "id": "late", "error": null}')
                query.drop()
                await asyncio.sleep(0.5)  # the late reply and the query's end reach the loop meanwhile
                # and the client still works: the next command is answered as usual
                again = asyncio.ensure_future(client.send_async("interrupt", {"action": "pause"}, 10))
                while not held and asyncio.get_running_loop().time() < deadline:
                    await asyncio.sleep(0.01)
                query = held.pop()
                query.reply(query.key_expr, b'{"ok": true, "id": "i2", "error": null}')
                query.drop()
                return await again

            assert run(give_up(), errors) == {"ok": True, "id": "i2", "error": None}
        queryable.undeclare()
    assert errors == []
