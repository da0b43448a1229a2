"""`executive teach` fed a newcomer's session on stdin (a file of lines piped in): comments and blank lines
are skipped as in a script file, odd case and spacing are understood, a mistake is refused and undone, and
the demonstration lands in the library as taught. Found with `printf '# my hanoi session\\n…' | executive
teach hanoi`: the comment went to the daemon as an instruction and came back refused ('unknown verb')."""

from __future__ import annotations

import subprocess
import sys

import pytest

from cli_helpers import executive, json_lines

pytestmark = [pytest.mark.daemon]

SESSION = """\
# my first hanoi demonstration, typed by hand
   # (indented comment)

:start hanoi
Move To The Blue Disk.
  PICK UP   the blue disk
move to the left peg
:undo
move to right peg
# a mistake: the red disk is under the green one
pick up red disk
put blue disk on right peg
:finish
:quit
"""


def test_a_piped_session_with_comments_is_taught_as_written(daemon):
    proc = subprocess.run([sys.executable, "-m", "executive", "teach", "hanoi", "--connect", daemon.endpoint,
                           "--instructor", "newcomer"], input=SESSION, capture_output=True, text=True,
                          timeout=240)
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout + proc.stderr
    assert "#" not in "".join(line for line in out.splitlines() if "refused" in line), out
    assert "unknown verb" not in out, out
    refusals = [line for line in proc.stdout.splitlines() if line.startswith("teach> refused") or "refused:" in line]
    assert len(refusals) == 1 and "red disk" in refusals[0], refusals  # only the mistake
    assert "ack: move to blue disk" in proc.stdout and "ack: pick up blue disk" in proc.stdout
    records = json_lines(executive("library", "--json", library=daemon.library, check=True).stdout)
    demos = [r for r in records if r["kind"] == "demonstration"]
    assert [(d["instructor"], d["complete"]) for d in demos] == [("newcomer", True)], records
    log = executive("log", demos[0]["id"], "--json", library=daemon.library, check=True)
    import json
    steps = [(s["instruction"], s["result"]) for s in json.loads(log.stdout)["steps"]]
    assert steps == [("move to blue disk", "success"), ("pick up blue disk", "success"),
                     ("move to right peg", "success"), ("pick up red disk", "refused"),
                     ("put blue disk on right peg", "success"), ("done", "success")], steps
