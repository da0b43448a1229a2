"""Replay of records whose history was edited while they were made: undo and refused commands in a
demonstration, a correction that answered a help request and one that replaced the step just taken
in an execution. Every frame must still equal the record (the stale pose events of withdrawn steps
are not used)."""

from __future__ import annotations

import json

import pytest

from replay_helpers import executive, replay_json

pytestmark = pytest.mark.slow


def test_demonstration_with_undo_and_bad_commands(tmp_path):
    script = tmp_path / "s.jsonl"
    script.write_text(json.dumps({"task": "hanoi", "instructor": "p01", "instructions": [
        "move to blue disk", "pick up red disk", "pick up blue disk", "move to middle peg", "undo",
        "move to right peg", "put blue disk on right peg", "move to green disk", "undo", "undo",
        "put blue disk on right peg", "move to the moon"]}) + "\n")
    lib = tmp_path / "lib"
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True)
    doc = replay_json(lib, "demo-000001")
    log = json.loads(executive("log", "demo-000001", "--json", library=lib, check=True).stdout)
    results = [s["result"] for s in log["steps"]]
    assert "refused" in results and log["info"]["undo"] == 3
    assert doc["matches"], [f for f in doc["frames"] if not f["restored_matches"]]
    assert all(f["pose_error"] is not None and f["pose_error"] <= 1e-6 for f in doc["frames"])


def test_execution_with_help_answered_and_step_replaced(tmp_path):
    from executive.hw.world import World
    from executive.memory import Library
    from executive.scenario import load_scenario
    from executive.session.execution import ExecutionSession
    from executive.session.hanoi_codes import OPTIMAL_PATH, script_line
    from executive.session.learning import load_policy

    script = tmp_path / "s.jsonl"
    script.write_text(script_line(OPTIMAL_PATH, "p1") + "\n")
    lib = tmp_path / "lib"
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True)
    executive("learn", "hanoi", library=lib, check=True)
    with Library(lib) as library:
        policy = load_policy(library, "hanoi")
        with World(load_scenario("hanoi"), initial={"blue disk": "middle peg"}) as world:  # LLM: never demonstrated
            run = ExecutionSession(world, policy, library, task="hanoi", scenario="hanoi", wait_for_help=True,
                                   meta={"initial": {"blue disk": "middle peg"}, "seed": 0})
            run.start()
            for _ in range(200):
                run.tick()
                if run.waiting:
                    break
            assert run.waiting
            assert run.correct("move to blue disk") is None          # answers the help request
            for _ in range(200):                                      # until that step has been taken
                run.tick()
                if run.steps:
                    break
            assert run.correct("move to green disk") is None         # replaces the step just taken
            for _ in range(5000):                                     # on until it ends or asks again
                if run.tick() != "running" or run.waiting:
                    break
            run.stop()
            rid = run.record_id
    doc = replay_json(lib, rid)
    record = json.loads(executive("log", rid, "--json", library=lib, check=True).stdout)
    kinds = [e["kind"] for e in record["events"]]
    assert kinds.count("correction") == 2 and "help" in kinds
    assert record["steps"][0]["instruction"] == "move to green disk"
    assert doc["matches"], [f for f in doc["frames"] if not f["restored_matches"]]
