"""The daemon's on-line learner computes what batch learning computes.

The worker (session/online.py) runs learning.compute_update on what learning.read_update read
on the main thread, and the main thread stores it with learning.store_update: the same three
steps as `update_with` and `executive learn`. Here one more demonstration (and a correction in
force) goes through the real OnlineLearner (its background thread, a real SQLite library), and
the stored shared policy and the demonstrator's own equal, text for text, what `learn_task`
(`executive learn`) stores from an identical library.
"""

from __future__ import annotations

import time

from executive.memory import Library
from executive.session.learning import learn_task, load_policy, update_with
from executive.session.online import OnlineLearner
from executive.vocabulary import Step
from studies import hanoi, hanoi_symbolic


def _store(lib: Library, path, instructor: str) -> str:
    rid = lib.start_record("demonstration", task="hanoi", instructor=instructor, scenario="hanoi")
    rows = hanoi_symbolic.demonstration(path)
    for i, (state, text) in enumerate(rows):
        after = rows[i + 1][0] if i + 1 < len(rows) else state
        lib.append_step(rid, Step(index=i, instruction=text, instructor=instructor, state_before=state,
                                  state_after=after))
    lib.finish(rid, {"goal_reached": True})
    return rid


def _correction(lib: Library, instructor: str) -> None:
    """A correction in force, stored as a running daemon stores one (an execution record's event)."""
    state, wrong = hanoi_symbolic.demonstration(hanoi.OPTIMAL_PATH)[2]
    rid = lib.start_record("execution", task="hanoi", instructor=instructor, scenario="hanoi")
    lib.add_event(rid, "correction", {"text": "move to right peg", "instructor": instructor, "replaces": wrong,
                                      "state": state, "stack": None})
    lib.finish(rid, {})


def _library(path) -> tuple[Library, str]:
    lib = Library(str(path))
    for i in range(3):
        _store(lib, hanoi.OPTIMAL_PATH, f"p{i}")
    learn_task(lib, "hanoi")
    rid = _store(lib, hanoi.DETOUR_PATH, "p9")
    _correction(lib, "p9")
    return lib, rid


def _newest(lib: Library, instructor: str | None) -> str:
    versions = [v["version"] for v in lib.diagram_versions("hanoi") if v["instructor"] == instructor]
    return lib.load_diagram("hanoi", version=max(versions), instructor=instructor)[1]


def test_an_online_update_stores_what_batch_learning_stores(tmp_path):
    online, rid = _library(tmp_path / "online")
    batch, _ = _library(tmp_path / "batch")
    single, rid_single = _library(tmp_path / "update_with")
    with online, batch, single:
        learner = OnlineLearner(online)
        learner.request("hanoi", "p9", "demonstration", rid)
        announced = []
        deadline = time.monotonic() + 120
        while not learner.idle and time.monotonic() < deadline:
            announced += learner.poll()
            time.sleep(0.01)
        learner.close()
        assert [m["kind"] for m in announced] == ["learned"], announced
        data = announced[0]["data"]
        assert data["demonstrations"] == 4 and data["corrections"] == 1 and data["instructor_version"] is not None

        report = learn_task(batch, "hanoi")  # `executive learn`: every instructor
        assert report.corrections == 1
        one = update_with(single, "hanoi", rid_single)
        for lib in (batch, single):
            assert _newest(online, None) == _newest(lib, None)
            assert _newest(online, "p9") == _newest(lib, "p9")
        # and the policy stored on line is the one that solves from the detour's state
        assert hanoi_symbolic.run_policy(load_policy(online, "hanoi"), "LLM")["outcome"] == "solved"
        assert list(one.instructors) == ["p9"]
        # only the demonstrator's own policy was relearned on line; batch relearned everyone's
        p0 = [v["version"] for v in online.diagram_versions("hanoi") if v["instructor"] == "p0"]
        assert len(p0) == 1
