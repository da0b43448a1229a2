"""`library stats TASK` (Figure 4.3) and `library rename OLD NEW` (issue 6 acceptance 5)."""

import json

import pytest

from studies.hanoi_instructions import initial_for, study_script_lines

from cli_helpers import executive, json_lines

pytestmark = pytest.mark.slow


def taught(tmp_path, library):
    script = tmp_path / "study.jsonl"
    script.write_text("\n".join(study_script_lines()[:6]) + "\n")
    executive("demonstrate", "hanoi", "--script", script, library=library, check=True)
    executive("learn", "hanoi", library=library, check=True)


def test_stats_prints_instances_per_series_length(tmp_path, library):
    taught(tmp_path, library)
    proc = executive("library", "stats", "hanoi", "--json", library=library, check=True)
    rows = json_lines(proc.stdout)
    assert [r["length"] for r in rows][:4] == [1, 2, 3, 4]
    four = rows[3]
    assert four["top_pattern"] == ["move to A", "pick up A", "move to B", "put A on B"]
    assert four["top"] >= 6 * 7 - 1  # one per disk move of each demonstration, at least


def test_rename_keeps_decisions_and_survives_relearning(tmp_path, library):
    taught(tmp_path, library)
    executive("library", "rename", "fetch_put", "move_disk", library=library, check=True)
    out = json.loads(executive("execute", "hanoi", "--json", library=library).stdout)
    assert out["outcome"] == "success"
    executive("learn", "hanoi", library=library, check=True)
    learned = json.loads(executive("learn", "hanoi", "--json", library=library, check=True).stdout)
    assert learned["subtasks"] == ["move_disk(A, B)"]
    proc = executive("execute", "hanoi", "--initial", json.dumps(initial_for("LLR")), "--json", library=library)
    assert json.loads(proc.stdout)["outcome"] == "success"
    listing = [r for r in json_lines(executive("library", "--json", library=library, check=True).stdout)
               if r["kind"] == "diagram"]
    assert any(r["task"] == "move_disk" for r in listing) and not any(r["task"] == "fetch_put" for r in listing)


def test_rename_and_stats_errors(tmp_path, library):
    taught(tmp_path, library)
    proc = executive("library", "rename", "nothing", "x", library=library)
    assert proc.returncode == 2 and "fetch_put" in proc.stderr
    proc = executive("library", "rename", "fetch_put", "bad name!", library=library)
    assert proc.returncode == 2
    proc = executive("library", "frobnicate", library=library)
    assert proc.returncode == 2 and "stats TASK" in proc.stderr
    proc = executive("library", "stats", "atlantis", library=library)
    assert proc.returncode == 2 and "atlantis" in proc.stderr
