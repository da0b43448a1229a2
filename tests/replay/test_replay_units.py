"""Fast checks of the replay and report bookkeeping on a real SQLite library, without a simulator."""

from __future__ import annotations

import pytest

from executive.memory import Library
from executive.scenario import load_scenario
from executive.session.hanoi_codes import state_from_code
from executive.session.poses import POSE_EVENT
from executive.session.replay import ReplayError, _poses_by_step, check_frame, start_settings
from executive.session.report import corrections_per_run, hanoi_states, instruction_graph
from executive.vocabulary import Step


def _step(i, text, state=None, result="success", who="instructor"):
    return Step(index=i, instruction=text, result=result, chosen_by=who, state_before=state or {},
                state_after=state or {}, started_at=float(i))


def _run(lib, code, *, helps=(), corrections=0, outcome="success", task="hanoi"):
    state = {**state_from_code(code), "robot": "home"}
    rid = lib.start_record("execution", task, "hanoi", None, state, {"initial": state_from_code(code), "seed": 0})
    lib.append_step(rid, _step(0, "done", state, who="diagram"))
    for reason in helps:
        lib.add_event(rid, "help", {"reason": reason, "options": []})
    for _ in range(corrections):
        lib.add_event(rid, "correction", {"text": "done", "state": state, "stack": []})
    lib.finish(rid, {"outcome": outcome, "goal_reached": outcome == "success"})
    return rid


def test_newest_matching_pose_event_wins(tmp_path):
    with Library(tmp_path) as lib:
        rid = lib.start_record("execution", "hanoi", "hanoi", None, {}, {})
        lib.add_event(rid, POSE_EVENT, {"after_step": None, "objects": {"a": [0] * 7}, "base": [0, 0, 0]})
        lib.append_step(rid, _step(0, "move to blue disk"))
        lib.add_event(rid, POSE_EVENT, {"after_step": 0, "instruction": "move to green disk", "objects": {"a": [1] * 7}})
        lib.add_event(rid, POSE_EVENT, {"after_step": 0, "instruction": "move to blue disk", "objects": {"a": [2] * 7}})
        lib.add_event(rid, POSE_EVENT, {"after_step": 0, "instruction": "move to red disk", "objects": {"a": [3] * 7}})
        poses = _poses_by_step(lib.record(rid))
    assert poses[0]["objects"]["a"][0] == 2  # the stale events of other (withdrawn) steps are not used
    assert poses[None]["objects"]["a"][0] == 0


def test_old_records_start_from_their_initial_state(tmp_path):
    hanoi = load_scenario("hanoi")
    with Library(tmp_path) as lib:
        state = {**state_from_code("LLM"), "robot": "home", "right gripper": "empty"}
        rid = lib.start_record("demonstration", "hanoi", "hanoi", "p1", state, {})
        record = lib.record(rid)
    settings = start_settings(record, hanoi)
    assert settings == {"initial": state_from_code("LLM"), "seed": 0, "goal": None}
    with pytest.raises(ReplayError, match=r"valid are 1\.\.0 .* and 1"):
        check_frame(record, 2)
    check_frame(record, 1)


def test_hanoi_states_first_and_last_run_per_start(tmp_path):
    with Library(tmp_path) as lib:
        _run(lib, "LLM", helps=["ambiguous"], outcome="stopped")
        _run(lib, "MMM", helps=["unknown_state"], outcome="stopped")
        _run(lib, "LLM", helps=["ambiguous"], corrections=2)        # corrected
        _run(lib, "LLM")                                           # after repair
        _run(lib, "RRR")
        data = hanoi_states(lib)
        per_run = corrections_per_run(lib)
    assert data["before"]["LLM"] == "ambiguous" and data["after"]["LLM"] == "solved"
    assert data["before"]["MMM"] == data["after"]["MMM"] == "unknown_state"
    assert data["before"]["LLL"] == "not run"
    assert data["counts_before"] == {"ambiguous": 1, "unknown_state": 1, "solved": 1, "not run": 24}
    assert [r["corrections"] for r in per_run["hanoi"]] == [0, 0, 2, 0, 0]


def test_instruction_graph_counts_and_common_path(tmp_path):
    with Library(tmp_path) as lib:
        for who, seq in (("a", ["x", "y", "z"]), ("b", ["x", "y", "w"]), ("c", ["x", "q", "z"])):
            rid = lib.start_record("demonstration", "risotto", "risotto", who, {}, {})
            for i, text in enumerate(seq):
                lib.append_step(rid, _step(i, text))
            lib.append_step(rid, _step(len(seq), "bad", result="refused"))
            lib.finish(rid, {})
        g = instruction_graph(lib, "risotto", first=3)
    assert g["instructors"] == 3
    edges = {(a, b): n for a, b, n in g["edges"]}
    assert edges[("start", "x")] == 3 and edges[("x", "y")] == 2 and edges[("x", "q")] == 1
    assert g["common_path"] == ["x", "y", "w"]  # ties go to the first name
