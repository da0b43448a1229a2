"""On-line learning's entry point (session.learning.update_with): one more demonstration in a real
SQLite library gives new stored versions that decide the new demonstration's states, without a
full relearn of every instructor's policy."""

from __future__ import annotations

from executive.memory import Library
from executive.session.learning import learn_task, load_policy, update_with
from executive.vocabulary import Step
from studies import hanoi, hanoi_symbolic


def _store(lib: Library, path, instructor: str) -> str:
    """One instruction-level Hanoi demonstration along `path` as a complete record."""
    rid = lib.start_record("demonstration", task="hanoi", instructor=instructor, scenario="hanoi")
    rows = hanoi_symbolic.demonstration(path)
    for i, (state, text) in enumerate(rows):  # the last one is `done`, as a teaching session stores it
        after = rows[i + 1][0] if i + 1 < len(rows) else state
        lib.append_step(rid, Step(index=i, instruction=text, instructor=instructor, state_before=state,
                                  state_after=after))
    lib.finish(rid, {"goal_reached": True})
    return rid


def test_update_with_stores_the_shared_and_the_demonstrators_policy(tmp_path):
    with Library(str(tmp_path)) as lib:
        for i in range(3):
            _store(lib, hanoi.OPTIMAL_PATH, f"p{i}")
        first = learn_task(lib, "hanoi")
        assert sorted(first.instructors) == ["p0", "p1", "p2"]
        # LLM is off the optimal path: the robot cannot go on from there before the detour is shown
        assert hanoi_symbolic.run_policy(load_policy(lib, "hanoi"), "LLM")["outcome"] != "solved"
        rid = _store(lib, hanoi.DETOUR_PATH, "p9")
        report = update_with(lib, "hanoi", rid)
        assert report.demonstrations == 4 and list(report.instructors) == ["p9"]
        assert hanoi_symbolic.run_policy(load_policy(lib, "hanoi"), "LLM")["outcome"] == "solved"
        assert hanoi_symbolic.run_policy(load_policy(lib, "hanoi", instructor="p9"), "LLM")["outcome"] == "solved"
        # the other instructors' policies kept their version
        assert {v["version"] for v in lib.diagram_versions("hanoi") if v["instructor"] == "p0"} == {first.instructors["p0"]}
