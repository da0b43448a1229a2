"""Issue 2 acceptance 7 and the PROTOCOL `--json` outputs of demonstrate and library."""

import json

from studies.hanoi_instructions import solving_script

from cli_helpers import executive, json_lines


def write_script(path, *lines):
    path.write_text("\n".join(line if isinstance(line, str) else json.dumps(line) for line in lines) + "\n")
    return path


def test_demonstrate_json_and_library_listing(tmp_path, library):
    script = write_script(tmp_path / "s.jsonl",
                          {"task": "hanoi", "instructor": "p07", "instructions": solving_script("LLL")},
                          {"task": "hanoi", "instructor": "p08", "initial": {"blue disk": "middle peg"},
                           "instructions": ["move to unicorn", "move to blue disk", "pick up blue disk", "undo"]})
    proc = executive("demonstrate", "hanoi", "--script", script, "--json", library=library, check=True)
    out = json_lines(proc.stdout)
    assert len(out) == 2
    first, second = out
    assert {k: first[k] for k in ("task", "instructor", "instructions", "valid", "bad", "undo", "goal_reached")} == \
        {"task": "hanoi", "instructor": "p07", "instructions": 28, "valid": 28, "bad": 0, "undo": 0, "goal_reached": True}
    assert (second["instructions"], second["valid"], second["bad"], second["undo"], second["goal_reached"]) == \
        (3, 2, 1, 1, False)
    listing = json_lines(executive("library", "--json", library=library, check=True).stdout)
    demos = [r for r in listing if r["kind"] == "demonstration"]
    assert [set(r) for r in demos] == [{"id", "kind", "task", "instructor", "steps", "complete", "failed"}] * 2
    assert [r["failed"] for r in demos] == [False, True]  # p08 finished without reaching the goal
    assert demos[0]["steps"] == 29 and demos[0]["complete"] is True  # 28 + the terminal done
    # p08: unicorn (refused, kept as a bad command), move to blue disk, then done; the undone pick is gone
    assert demos[1]["steps"] == 3


def test_bad_script_line_exit_2_with_line_number_earlier_lines_kept(tmp_path, library):
    good = {"task": "hanoi", "instructor": "a", "instructions": ["move to blue disk"]}
    script = write_script(tmp_path / "s.jsonl", good, '{"task": "hanoi", "instructions": [', good)
    proc = executive("demonstrate", "hanoi", "--script", script, library=library)
    assert proc.returncode == 2
    assert ":2:" in proc.stderr and "invalid JSON" in proc.stderr
    listing = json_lines(executive("library", "--json", library=library, check=True).stdout)
    assert len([r for r in listing if r["kind"] == "demonstration"]) == 1

    script = write_script(tmp_path / "t.jsonl", good, good, {"task": "hanoi", "instructer": "typo"})
    proc = executive("demonstrate", "hanoi", "--script", script, library=library)
    assert proc.returncode == 2
    assert ":3:" in proc.stderr and "unknown field 'instructer'" in proc.stderr and "instructor" in proc.stderr
    listing = json_lines(executive("library", "--json", library=library, check=True).stdout)
    assert len([r for r in listing if r["kind"] == "demonstration"]) == 3


def test_unknown_scenario_and_bad_initial_are_input_errors(tmp_path, library):
    script = write_script(tmp_path / "s.jsonl", {"task": "hanoi", "instructions": []})
    proc = executive("demonstrate", "atlantis", "--script", script, library=library)
    assert proc.returncode == 2 and "atlantis" in proc.stderr and "hanoi" in proc.stderr
    script = write_script(tmp_path / "b.jsonl", {"task": "hanoi", "initial": {"blue disk": "moon"}, "instructions": []})
    proc = executive("demonstrate", "hanoi", "--script", script, library=library)
    assert proc.returncode == 2 and "moon" in proc.stderr and "right peg" in proc.stderr


def test_box_sorting_sheet_2_via_script_goal(tmp_path, library):
    from executive.scenario import load_scenario
    goal = load_scenario("box_sorting").goal("sheet 2").on
    instructions = [t for box, b in goal.items() for t in (f"pick up {box}", f"put {box} in {b}")]
    script = write_script(tmp_path / "s.jsonl", {"task": "box_sorting", "goal": "sheet 2", "instructions": instructions})
    out = json_lines(executive("demonstrate", "box_sorting", "--script", script, "--json", library=library,
                               check=True).stdout)
    assert out[0]["goal_reached"] is True and out[0]["valid"] == 12
