"""Finishing a demonstration while another process takes the library's write lock (real SQLite).

The bug (issue 13): finish stored its terminal `done` step, then gave up on a later write of the same
finish (the lock was taken in between), so the instructor was told the finish failed although half of
it was stored; finishing again stored a second `done`. A finish is now one transaction: whatever
moment the lock is taken, a finish either stored everything or nothing, and finishing again after a
refusal stores it exactly once.
"""

from __future__ import annotations

import contextlib

import pytest

from daemon_helpers import DaemonProcess, instruct
from executive.hw.world import World
from executive.memory import Library, LibraryUnavailable
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession
from faults_helpers import LockHolder


@contextlib.contextmanager
def lock_taken_after_writes(lib: Library, writes: int):
    """Another process takes the write lock right after `writes` more library writes have committed."""
    store = lib._store  # the one place every write goes through
    original = store.write
    holders: list[LockHolder] = []
    count = 0

    @contextlib.contextmanager
    def write():
        nonlocal count
        if count == writes and not holders:
            holders.append(LockHolder(lib.path, -1))
        with original() as conn:
            yield conn
        count += 1
        if count == writes and not holders:
            holders.append(LockHolder(lib.path, -1))

    store.write = write
    try:
        yield holders
    finally:
        store.write = original
        for h in holders:
            h.kill()


def done_steps(lib: Library, rid: str) -> list[int]:
    return [s.index for s in lib.record(rid).steps if s.instruction == "done"]


@pytest.mark.slow
@pytest.mark.parametrize("writes_before_lock", [0, 1, 2])
def test_a_finish_refused_by_a_held_lock_stores_nothing_and_the_retry_stores_one_done(tmp_path, writes_before_lock):
    lib = Library(tmp_path, durable=False, timeout=0.5)  # a held lock: given up after ~0.5 s, as the daemon does
    world = World(load_scenario("hanoi"), seed=0)
    try:
        teach = TeachingSession(world, lib, task="hanoi", instructor="p01", scenario="hanoi")
        rid = teach.start()
        assert teach.command("move to red disk").status == "success"
        steps_before = [s.instruction for s in lib.record(rid).steps]
        events_before = len(lib.record(rid).events)
        with lock_taken_after_writes(lib, writes_before_lock) as holders:
            try:
                summary = teach.finish()
            except LibraryUnavailable:
                refused = True
            else:
                refused = False
            if refused:  # what a refusal means: nothing of the finish is in the library
                holders[0].release()
                record = lib.record(rid)
                assert not record.info.complete
                assert [s.instruction for s in record.steps] == steps_before, "a refused finish stored a step"
                assert len(record.events) == events_before, "a refused finish stored an event"
                assert not teach.finished
                summary = teach.finish()  # the instructor presses Finished again
        record = lib.record(rid)
        assert record.info.complete and teach.finished
        assert len(done_steps(lib, rid)) == 1, [s.instruction for s in record.steps]
        assert [s.instruction for s in record.steps] == steps_before + ["done"]
        assert record.info.summary["instructions"] == summary["instructions"] == 1
        assert [e["data"]["after_step"] for e in record.events if e["kind"] == "pose"][-1] == done_steps(lib, rid)[0]
    finally:
        world.close()
        lib.close()


@pytest.mark.daemon
@pytest.mark.slow
def test_a_finish_retried_after_the_demonstration_ended_gets_the_same_answer_and_stores_nothing(tmp_path):
    """The client may never see a finish's verdict (its time-out ran out during a long library stall)
    and press Finished again: the daemon answers as the first time, and stores no second `done`."""
    d = DaemonProcess(tmp_path / "lib")
    try:
        c = d.client()
        start = c.demonstration("start", "hanoi", "p01", timeout=30)
        assert start["ok"], start
        verdict, _ = instruct(c, "move to red disk")
        assert verdict["ok"], verdict
        fb = c.feedback()
        first = c.demonstration("finish", "hanoi", "p01", timeout=30)
        assert first == {"ok": True, "id": start["id"], "error": None}
        said = fb.wait(lambda m: m["ref"] == start["id"] and m["kind"] == "success", 30)
        again = c.demonstration("finish", "hanoi", "p01", timeout=30)
        assert again == first
        repeated = fb.wait(lambda m: m["ref"] == start["id"] and m["kind"] == "success", 30)
        assert repeated["data"]["repeated"] is True and "already finished" in repeated["text"]
        assert {k: v for k, v in repeated["data"].items() if k != "repeated"} == said["data"]
        other = c.demonstration("finish", "hanoi", "p02", timeout=30)  # not p02's demonstration to finish
        assert not other["ok"] and "no demonstration in progress" in other["error"], other
    finally:
        d.close()
    with Library(tmp_path / "lib") as lib:
        record = lib.record(start["id"])
        assert [s.instruction for s in record.steps] == ["move to red disk", "done"]
        assert record.info.complete
