"""`executive teach :start`, `:undo`, `:finish WORDS`, `:abort` work one-shot, so a shell script can teach a
whole demonstration one command at a time; and `:start` at a prompt opened without SCENARIO starts one of
the daemon's own scenario. Found as a newcomer: `executive teach :start` sent ':start' to the daemon as
an instruction (refused, 'unknown verb'), and `executive teach` then `:start` answered ':start needs a
task name' although the daemon knows its scenario."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from cli_helpers import executive, json_lines
from daemon_helpers import DaemonProcess

pytestmark = [pytest.mark.daemon]


def teach(d: DaemonProcess, *args: str, stdin: str = ""):
    return subprocess.run([sys.executable, "-m", "executive", "teach", *args, "--connect", d.endpoint,
                           "--instructor", "shell"], input=stdin, capture_output=True, text=True, timeout=180)


def test_a_shell_script_teaches_a_demonstration_one_command_at_a_time(daemon):
    steps = [([":start"], 0, "the world was reset"), (["move to the blue disk"], 0, "move to blue disk: success"),
             (["pick up blue disk"], 0, "pick up blue disk: success"), ([":undo"], 0, "undone: pick up blue disk"),
             ([":undo now"], 2, ":undo takes nothing after it"), ([":jump"], 2, "unknown command :jump"),
             ([":here"], 2, "works at the prompt"), ([":finish toys, stacking"], 0, "finished"),
             ([":abort"], 2, "no demonstration in progress")]
    for args, code, words in steps:
        proc = teach(daemon, *args)
        assert proc.returncode == code, (args, proc.returncode, proc.stdout, proc.stderr)
        assert words in proc.stdout + proc.stderr, (args, proc.stdout, proc.stderr)
        assert "unknown verb" not in proc.stderr, (args, proc.stderr)
    [demo] = [r for r in json_lines(executive("library", "--json", library=daemon.library, check=True).stdout)
              if r["kind"] == "demonstration"]
    assert (demo["instructor"], demo["complete"]) == ("shell", True), demo
    log = json.loads(executive("log", demo["id"], "--json", library=daemon.library, check=True).stdout)
    assert [s["instruction"] for s in log["steps"]] == ["move to blue disk", "done"], log["steps"]
    assert log["info"]["summary"]["keywords"] == ["toys", "stacking"], log["info"]


def test_start_at_a_prompt_without_scenario_uses_the_daemons(daemon):
    proc = teach(daemon, stdin=":start\nmove to blue disk\n:abort\n:quit\n")
    assert proc.returncode == 0, proc.stderr
    assert "needs a task name" not in proc.stderr, proc.stderr
    assert "move to blue disk: success" in proc.stdout and "aborted" in proc.stdout, proc.stdout
    [demo] = [r for r in json_lines(executive("library", "--json", library=daemon.library, check=True).stdout)
              if r["kind"] == "demonstration"]
    assert demo["task"] == "hanoi", demo
