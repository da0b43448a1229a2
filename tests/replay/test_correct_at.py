"""Acceptance 2 of issue 14: a run that reached the goal by a worse route is corrected at step K after
the fact; the next execution from the same start follows the correction.

Through the real CLI and a real SQLite library: the learned Hanoi policy goes LLL → LLM (the detour,
9 disk moves); `correct-at exec-000001 1 "fetch_put(blue disk, right peg)"` says the first move should
have put the blue disk on the right peg. Refused corrections store nothing.
"""

from __future__ import annotations

import json
import sqlite3

import pytest

from replay_helpers import executive, hanoi_detour_library, replay_json

pytestmark = pytest.mark.slow

BETTER = "fetch_put(blue disk, right peg)"


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    lib = hanoi_detour_library(tmp_path_factory.mktemp("correct_at"))
    run = json.loads(executive("execute", "hanoi", "--json", library=lib, check=True).stdout)
    assert run["goal_reached"] and len(run["steps"]) == 37  # the worse route
    assert run["steps"][2]["instruction"] == "move to middle peg"
    return lib


def _stored(lib):
    db = next(lib.glob("*.sqlite*"))
    with sqlite3.connect(db) as conn:
        return (conn.execute("SELECT COUNT(*) FROM events WHERE kind = 'correction'").fetchone()[0],
                conn.execute("SELECT COUNT(*) FROM diagrams").fetchone()[0],
                conn.execute("SELECT COUNT(*) FROM records").fetchone()[0])


@pytest.mark.parametrize("k, text, reason", [
    (1, "pick up blue disk", "must be at blue disk first"),          # precondition fails at step 1's world
    (5, "put blue disk on right peg", "not holding blue disk"),        # the blue disk is already down there
    (1, "move to the moon", "moon"),                                  # unknown word, named
    (1, "fetch_put(blue disk, middle peg)", "already did"),           # what the robot did anyway
    (38, "move to right peg", "1..37"),                               # out of range
    (0, "move to right peg", "1..37"),
])
def test_refused_corrections_store_nothing(lib, k, text, reason):
    before = _stored(lib)
    proc = executive("correct-at", "exec-000001", k, text, library=lib)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "nothing stored" in proc.stderr and reason in proc.stderr
    assert _stored(lib) == before


def test_a_demonstration_is_not_corrected_after_the_fact(lib):
    before = _stored(lib)
    proc = executive("correct-at", "demo-000001", 1, "move to right peg", library=lib)
    assert proc.returncode == 2 and "demonstration" in proc.stderr
    assert _stored(lib) == before


def test_corrected_at_step_k_then_the_next_run_follows(lib):
    corrections, diagrams, records = _stored(lib)
    proc = executive("correct-at", "exec-000001", 1, BETTER, "--instructor", "p09", "--json", library=lib)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["text"] == BETTER and out["replaces"] == "fetch_put(blue disk, middle peg)"
    assert _stored(lib) == (corrections + 1, diagrams + 1, records + 1)  # correction, new version, the new run
    # the run from step 1's world shows the effect: the optimal route, 7 moves + done
    run = out["run"]
    assert run["outcome"] == "success" and run["goal_reached"] and len(run["steps"]) == 29
    assert [s["instruction"] for s in run["steps"][:4]] == [
        "move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"]
    # stored like a live correction: an event of the execution, with the state and stack it applies to
    record = json.loads(executive("log", "exec-000001", "--json", library=lib, check=True).stdout)
    (event,) = [e for e in record["events"] if e["kind"] == "correction"]
    assert event["data"]["text"] == BETTER and event["data"]["at_step"] == 1 and event["data"]["instructor"] == "p09"
    assert event["data"]["state"] == record["steps"][0]["state_before"]
    # the next execution from the same start follows the correction
    nxt = json.loads(executive("execute", "hanoi", "--json", library=lib, check=True).stdout)
    assert nxt["goal_reached"] and len(nxt["steps"]) == 29
    assert nxt["steps"][2]["instruction"] == "move to right peg"
    # relearning from the demonstrations keeps it (corrections are replayed through Algorithm 4.1)
    learned = json.loads(executive("learn", "hanoi", "--json", library=lib, check=True).stdout)
    assert learned["corrections"] == 1
    again = json.loads(executive("execute", "hanoi", "--json", library=lib, check=True).stdout)
    assert [s["instruction"] for s in again["steps"]] == [s["instruction"] for s in nxt["steps"]]
    # the run that continued from step 1 replays too (from the restored world of exec-000001)
    doc = replay_json(lib, run["record"])
    assert doc["matches"] and len(doc["frames"]) == 30
