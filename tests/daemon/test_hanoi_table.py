"""Issue 4 acceptance 3 and 8, issue 6 acceptance 1: the section 6.1.4 table at the robot's level.

The 20 study demonstrations are taught at the level of the robot's instructions (four per disk
move, the robot starting at home); `executive learn` finds the four-step subtask; `executive
execute` runs through the tree in simulation from every start with the robot at home.
"""

import json
import subprocess
import sys

import pytest

from executive.memory import Library
from studies.hanoi import ALL_CODES, OPTIMAL_PATH
from studies.hanoi_instructions import initial_for, script_line, study_script_lines

pytestmark = [pytest.mark.daemon, pytest.mark.slow]

ALTERNATIVE_SOLVED = ("LRM", "LRL", "LML")


def executive(lib, *args, check=True):
    proc = subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *map(str, args)],
                          capture_output=True, text=True, timeout=600)
    if check and proc.returncode not in (0, 3, 4):
        raise AssertionError(f"{args}: exit {proc.returncode}: {proc.stderr}")
    return proc


def execute(lib, code):
    proc = executive(lib, "execute", "hanoi", "--initial", json.dumps(initial_for(code)), "--json")
    return proc.returncode, json.loads(proc.stdout)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    lib = tmp_path_factory.mktemp("study") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    executive(lib, "demonstrate", "hanoi", "--script", script)
    learned = json.loads(executive(lib, "learn", "hanoi", "--json").stdout)
    return lib, learned


def test_identification_finds_the_four_step_disk_move(study):
    _, learned = study
    assert learned["subtasks"] == ["fetch_put(A, B)"]
    assert sorted(learned["decision_parents"]) == ["blue disk", "green disk", "red disk"]
    lib, _ = study
    # the subtask's own diagram is stored (and versioned) under its name, and it chooses the four steps
    version, blob = Library(lib).load_diagram("fetch_put")
    assert version >= 1
    stored = json.loads(blob)
    assert stored["subtask"]["flat"] == ["move to A", "pick up A", "move to B", "put A on B"]
    assert set(stored["diagram"]["decision"]["options"]) == {"done", "move to A", "pick up A", "move to B", "put A on B"}


def test_the_table_through_the_tree_with_the_robot_at_home(study):
    lib, _ = study
    from studies.hanoi import code_from_state, study_demonstrations
    seen = {code_from_state(state) for demo in study_demonstrations() for state, _ in demo}
    for code in ALL_CODES:
        rc, out = execute(lib, code)
        if code in OPTIMAL_PATH or code in ALTERNATIVE_SOLVED:
            assert (rc, out["outcome"], out["goal_reached"]) == (0, "success", True), (code, out)
            assert out["steps"][-1]["instruction"] == "done"
            assert out["final_state"] == {"red disk": "right peg", "green disk": "right peg", "blue disk": "right peg"}
        elif code == "LLM":
            assert (rc, out["outcome"], out["reason"]) == (3, "needs_help", "ambiguous"), out
            assert sorted(out["options"]) == ["fetch_put(blue disk, left peg)", "fetch_put(green disk, right peg)"]
        else:
            assert code not in seen
            assert (rc, out["outcome"], out["reason"], out["steps"]) == (3, "needs_help", "unknown_state", []), (code, out)


def path_of(code, steps):
    """The Hanoi codes a run passed through, from its `put` steps."""
    from studies.hanoi import code_from_state, state_from_code
    state, path = state_from_code(code), [code]
    for s in steps:
        words = s["instruction"].split(" on ")
        if s["instruction"].startswith("put ") and len(words) == 2:
            state = {**state, words[0][len("put "):]: words[1]}
            path.append(code_from_state(state))
    return path


def test_repair_demonstrations_then_all_27_solved(study, tmp_path):
    """One repair demonstration from each bad state (helper's rule: from the ambiguous state the first
    tied option, so the repair breaks the tie rather than adding a third choice; otherwise the shortest
    way to a solved state, then as the robot would), taught with `executive demonstrate`, then relearn."""
    from studies.hanoi_symbolic import repair_paths
    lib, _ = study
    outcomes = {}
    for code in ALL_CODES:
        rc, out = execute(lib, code)
        outcomes[code] = {"outcome": {"success": "solved"}.get(out["outcome"], out["reason"]),
                          "options": out["options"], "path": path_of(code, out["steps"])}
    repairs = repair_paths(outcomes)
    assert len(repairs) == 16
    script = tmp_path / "repairs.jsonl"
    script.write_text("\n".join(script_line(path, f"r{i:02d}") for i, path in enumerate(repairs.values())) + "\n")
    executive(lib, "demonstrate", "hanoi", "--script", script)
    learned = json.loads(executive(lib, "learn", "hanoi", "--json").stdout)
    assert learned["hidden"] == ["right gripper", "robot"]
    results = {code: execute(lib, code) for code in ALL_CODES}
    failures = {c: out["outcome"] for c, (rc, out) in results.items() if out["outcome"] != "success" or rc != 0}
    assert failures == {}
    assert all(out["goal_reached"] for _, out in results.values())


def test_executive_demo_hanoi_ends_27_of_27(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "executive", "--library", str(tmp_path / "lib"), "demo", "hanoi"],
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "first pass: 11/27 solved, 1 ambiguous, 15 unknown" in proc.stdout
    assert "second pass: 27/27 solved" in proc.stdout
