"""Issue 11: a demonstration that did not reach the goal is kept, marked, and not learned from
unless asked (`executive learn --include-failed`)."""

import json
import subprocess
import sys

import pytest

from studies.hanoi_instructions import solving_script

pytestmark = pytest.mark.slow


def executive(lib, *args):
    proc = subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def lines(out):
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def test_failed_demonstrations_are_kept_marked_and_left_out_of_learning(tmp_path):
    lib = tmp_path / "lib"
    script = tmp_path / "demos.jsonl"
    full = solving_script("LLL")
    script.write_text("\n".join(json.dumps({"task": "hanoi", "instructor": who, "instructions": steps}) for who, steps in
                                [("p01", full), ("p02", full[:6]), ("p03", full)]) + "\n")
    shown = lines(executive(lib, "demonstrate", "hanoi", "--script", str(script), "--json"))
    assert [d["goal_reached"] for d in shown] == [True, False, True]

    listed = [r for r in lines(executive(lib, "library", "--json")) if r["kind"] == "demonstration"]
    assert [(r["instructor"], r["complete"], r["failed"]) for r in listed] == \
        [("p01", True, False), ("p02", True, True), ("p03", True, False)]
    text = executive(lib, "library", "--kind", "demonstration")
    failed_line = next(line for line in text.splitlines() if " p02 " in line)
    assert "FAILED" in failed_line and "goal not reached" in failed_line

    learned = lines(executive(lib, "learn", "hanoi", "--json"))[0]
    assert learned["demonstrations"] == 2 and "p02" not in learned["instructors"]
    everything = lines(executive(lib, "learn", "hanoi", "--include-failed", "--json"))[0]
    assert everything["demonstrations"] == 3 and "p02" in everything["instructors"]
