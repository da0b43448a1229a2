"""Issue 5 acceptance 5: `executive demonstrate risotto|table_setting --script` records like Hanoi."""

import pytest
import json
import os
import subprocess
import sys

from studies import risotto, table_setting

pytestmark = pytest.mark.slow


def executive(*args, library):
    cmd = [sys.executable, "-m", "executive", "--library", str(library), *map(str, args)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]


def test_demonstrate_risotto_records_with_the_seeds_measures(tmp_path):
    body = risotto.figure_6_10()
    # an instructor's slips: an amount the language does not know, a command refused, a wait undone
    instructions = ["pour olive oil into sauce pan 2 gallons", "pick up rice", "wait 1 min", "undo"] + body
    script = tmp_path / "risotto.jsonl"
    script.write_text(json.dumps({"task": "risotto", "instructor": "p01", "instructions": instructions}) + "\n"
                      + risotto.script_line("wine before rice", "p02") + "\n")
    lib = tmp_path / "lib"
    first, second = executive("demonstrate", "risotto", "--script", script, "--json", library=lib)
    assert {k: first[k] for k in ("task", "instructor", "instructions", "valid", "bad", "undo", "goal_reached")} == \
        {"task": "risotto", "instructor": "p01", "instructions": len(body) + 3, "valid": len(body) + 1, "bad": 2,
         "undo": 1, "goal_reached": True}
    assert second["goal_reached"] is False and second["bad"] == 0
    assert first["sim_time"] > 600
    listing = [r for r in executive("library", "--json", library=lib) if r["kind"] == "demonstration"]
    assert [(r["task"], r["instructor"], r["complete"]) for r in listing] == [("risotto", "p01", True),
                                                                             ("risotto", "p02", True)]
    assert listing[0]["steps"] == len(body) + 2 + 1  # executed + refused, the undone wait gone, + done


def test_demonstrate_table_setting(tmp_path):
    script = tmp_path / "table.jsonl"
    script.write_text(table_setting.script_line("place by place", "p11") + "\n")
    (out,) = executive("demonstrate", "table_setting", "--script", script, "--json", library=tmp_path / "lib")
    n = len(table_setting.place_by_place())
    assert (out["instructions"], out["valid"], out["bad"], out["undo"], out["goal_reached"]) == (n, n, 0, 0, True)
