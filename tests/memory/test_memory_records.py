"""Demonstrations and executions survive a round trip through the file exactly as they were written."""

from __future__ import annotations

import pytest

from executive.memory import Library, Record, RecordInfo
from executive.vocabulary import State, Step


def step(i: int, text: str = "move to blue disk", result: str = "success", **kw) -> Step:
    return Step(index=i, instruction=text, result=result, instructor="p01",
                state_before={"blue disk": "left peg", "right gripper": "empty", "count": i, "on": False},
                state_after={"blue disk": "left peg", "right gripper": "empty", "count": i + 1, "on": True},
                sim_time=1.5, wall_time=0.01, started_at=1000.0 + i, **kw)


@pytest.fixture
def lib(tmp_path):
    with Library(tmp_path / "lib", durable=False) as library:
        yield library


def test_creates_missing_directory_and_file(tmp_path):
    target = tmp_path / "a" / "b"
    with Library(target) as lib:
        assert lib.path == target / "library.sqlite"
    assert (target / "library.sqlite").is_file()


def test_record_round_trip_keeps_steps_state_types_and_meta(lib):
    rid = lib.start_record("demonstration", "hanoi", "hanoi", "p01",
                           State({"blue disk": "left peg", "n": 2, "on": True}), meta={"seed": 7})
    written = [step(0), step(1, "pick up blue disk", chosen_by="instructor", reason=None, retries=2),
               step(2, "put blue disk on right peg", parent="fetch(blue disk, right peg)")]
    for s in written:
        lib.append_step(rid, s)
    rec = lib.record(rid)
    assert isinstance(rec, Record)
    assert rec.steps == written
    assert rec.initial_state == {"blue disk": "left peg", "n": 2, "on": True}
    assert type(rec.initial_state["n"]) is int and type(rec.initial_state["on"]) is bool
    assert type(rec.steps[0].state_after["on"]) is bool
    assert rec.meta == {"seed": 7}
    assert (rec.id, rec.kind, rec.task, rec.scenario, rec.instructor) == (rid, "demonstration", "hanoi", "hanoi", "p01")
    assert rec.complete is False and rec.finished is None
    assert rec.info.steps == 3


def test_ids_are_readable_monotonic_and_per_kind(lib):
    ids = [lib.start_record("demonstration", "hanoi") for _ in range(3)]
    ex = lib.start_record("execution", "hanoi")
    ids.append(lib.start_record("demonstration", "risotto"))
    assert ids == ["demo-000001", "demo-000002", "demo-000003", "demo-000004"]
    assert ex == "exec-000001"


def test_ids_keep_counting_after_reopen(tmp_path):
    with Library(tmp_path) as lib:
        lib.start_record("demonstration", "hanoi")
        lib.start_record("demonstration", "hanoi")
    with Library(tmp_path) as lib:
        assert lib.start_record("demonstration", "hanoi") == "demo-000003"
        assert [r.id for r in lib.records()] == ["demo-000001", "demo-000002", "demo-000003"]


def test_finish_marks_complete_with_summary(lib):
    rid = lib.start_record("execution", "hanoi", instructor="p02")
    lib.append_step(rid, step(0, chosen_by="diagram"))
    lib.finish(rid, {"goal_reached": True, "outcome": "success", "measures": {"instructions": 1}})
    rec = lib.record(rid)
    assert rec.complete is True and rec.finished is not None and rec.finished >= rec.created
    assert rec.summary == {"goal_reached": True, "outcome": "success", "measures": {"instructions": 1}}
    assert rec.steps[0].chosen_by == "diagram"


def test_refused_steps_are_stored_and_counted_but_not_learnable(lib):
    rid = lib.start_record("demonstration", "hanoi")
    lib.append_step(rid, step(0))
    lib.append_step(rid, step(1, "pick up left peg", result="refused", reason="left peg is a fixture"))
    lib.append_step(rid, step(2))
    rec = lib.record(rid)
    assert [s.result for s in rec.steps] == ["success", "refused", "success"]
    assert rec.steps[1].reason == "left peg is a fixture"
    assert [s.index for s in rec.learnable_steps] == [0, 2]
    assert (lib.records()[0].steps, lib.records()[0].bad, rec.bad) == (3, 1, 1)


def test_undo_drops_newest_executed_step_skipping_refusals(lib):
    rid = lib.start_record("demonstration", "hanoi")
    lib.append_step(rid, step(0))
    lib.append_step(rid, step(1, "put blue disk on right peg"))
    lib.append_step(rid, step(2, "pick up nothing", result="refused", reason="no such object"))
    dropped = lib.drop_last_step(rid)
    assert dropped == step(1, "put blue disk on right peg")
    rec = lib.record(rid)
    assert [s.index for s in rec.steps] == [0, 2]
    assert rec.undo == 1
    lib.append_step(rid, step(3))
    assert [s.index for s in lib.record(rid).steps] == [0, 2, 3]
    assert lib.drop_last_step(rid).index == 3
    assert lib.drop_last_step(rid).index == 0
    assert lib.drop_last_step(rid) is None  # only the refusal is left: nothing to undo, nothing counted
    assert lib.record(rid).undo == 3
    assert [(s.index, s.result) for s in lib.dropped_steps(rid)] == [(1, "undone"), (3, "undone"), (0, "undone")]


def test_events_are_ordered_timestamped_and_placed_among_steps(lib):
    rid = lib.start_record("execution", "hanoi")
    lib.append_step(rid, step(0, chosen_by="diagram"))
    first = lib.add_event(rid, "help", {"reason": "ambiguous", "options": ["move to left peg", "done"]})
    second = lib.add_event(rid, "correction", {"text": "move to left peg", "instructor": "p01"})
    lib.append_step(rid, step(1))
    lib.add_event(rid, "interrupt", {"action": "pause"})
    events = lib.record(rid).events
    assert [e["kind"] for e in events] == ["help", "correction", "interrupt"]
    assert [e["seq"] for e in events] == [0, 1, 2]
    assert [e["step_count"] for e in events] == [1, 1, 2]
    assert events[0]["data"]["options"] == ["move to left peg", "done"]
    assert events[0] == first and events[1] == second
    assert events[0]["at"] <= events[1]["at"] <= events[2]["at"]


def test_listing_filters_and_protocol_json(lib):
    a = lib.start_record("demonstration", "hanoi", instructor="p01")
    lib.append_step(a, step(0))
    lib.finish(a, {})
    b = lib.start_record("demonstration", "risotto", instructor="p02")
    c = lib.start_record("execution", "hanoi")
    lib.save_diagram("hanoi", "{}", instructor="p01")
    everything = lib.records()
    assert all(isinstance(r, RecordInfo) for r in everything)
    assert [r.id for r in everything] == [a, b, c, "diag-hanoi@p01-v1"]
    assert [r.id for r in lib.records(task="hanoi", kind="demonstration")] == [a]
    assert [r.id for r in lib.records(kind="execution")] == [c]
    assert [r.id for r in lib.records(task="risotto")] == [b]
    assert everything[0].protocol_json() == {"id": a, "kind": "demonstration", "task": "hanoi",
                                             "instructor": "p01", "steps": 1, "complete": True, "failed": False}
    assert everything[1].protocol_json()["complete"] is False
    assert everything[3].protocol_json() == {"id": "diag-hanoi@p01-v1", "kind": "diagram", "task": "hanoi",
                                             "instructor": "p01", "steps": 0, "complete": True,
                                             "version": 1, "versions": 1, "diagram_kind": "task"}


def test_demonstrations_for_learning(lib):
    done = lib.start_record("demonstration", "hanoi", instructor="p01")
    lib.append_step(done, step(0))
    lib.finish(done, {"goal_reached": True})
    open_ = lib.start_record("demonstration", "hanoi", instructor="p02")
    lib.append_step(open_, step(0))
    lib.start_record("execution", "hanoi")
    lib.start_record("demonstration", "risotto")
    assert [r.id for r in lib.demonstrations("hanoi")] == [done, open_]
    assert [r.id for r in lib.demonstrations("hanoi", complete_only=True)] == [done]
    assert lib.demonstrations("hanoi")[0].steps == [step(0)]
    assert lib.demonstrations("table_setting") == []
    assert [r.kind for r in lib.executions("hanoi")] == ["execution"]


def test_step_given_as_dict_is_validated(lib):
    rid = lib.start_record("demonstration", "hanoi")
    lib.append_step(rid, {"index": 0, "instruction": "done"})
    assert lib.record(rid).steps[0].instruction == "done"


def test_tasks_and_instructors(lib):
    lib.start_record("demonstration", "hanoi", instructor="p01")
    lib.start_record("demonstration", "risotto", instructor="p01")
    lib.start_record("execution", "hanoi", instructor="p02")
    lib.save_diagram("fetch(A, B)", "{}", instructor="p02", kind="subtask")
    assert lib.tasks() == ["fetch(A, B)", "hanoi", "risotto"]
    assert lib.instructors() == [{"id": "p01", "demonstrations": 2, "executions": 0, "diagrams": 0},
                                 {"id": "p02", "demonstrations": 0, "executions": 1, "diagrams": 1}]


def test_one_library_shared_by_threads(lib):
    import threading
    rids = [lib.start_record("demonstration", f"t{k}") for k in range(4)]

    def work(rid):
        for i in range(50):
            lib.append_step(rid, step(i))
            lib.records()

    threads = [threading.Thread(target=work, args=(r,)) for r in rids]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for rid in rids:
        assert [s.index for s in lib.record(rid).steps] == list(range(50))
