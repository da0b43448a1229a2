"""What the page-probe session found typing the commands a newcomer types (the real entry point in a
subprocess; the run on a daemon against a real `executive run` process). Each test failed before its fix."""

from __future__ import annotations

import json

import pytest

from cli_helpers import executive

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def short_of_the_goal(tmp_path_factory):
    """A hanoi diagram learned from one demonstration that stopped after one move: it says `done` early."""
    lib = tmp_path_factory.mktemp("short") / "lib"
    script = lib.parent / "short.jsonl"
    script.write_text(json.dumps({"task": "hanoi", "instructor": "p01", "instructions": ["move to blue disk"]}) + "\n")
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True)
    executive("learn", "hanoi", "--include-failed", library=lib, check=True)
    return lib


def test_execute_short_of_the_goal_exits_4(short_of_the_goal):
    """Found: `executive execute hanoi` whose run said done with the goal not reached exited 0, so a
    script (`executive execute hanoi && echo done`) could not tell it from a success."""
    proc = executive("execute", "hanoi", "--json", library=short_of_the_goal)
    out = json.loads(proc.stdout)
    assert out["outcome"] == "success" and out["goal_reached"] is False, out
    assert proc.returncode == 4, (proc.returncode, proc.stderr)
    text = executive("execute", "hanoi", library=short_of_the_goal)
    assert text.returncode == 4 and "goal not reached" in text.stdout, (text.returncode, text.stdout)


@pytest.mark.daemon
def test_execute_on_a_daemon_short_of_the_goal_exits_4(short_of_the_goal):
    from daemon_helpers import DaemonProcess
    daemon = DaemonProcess(short_of_the_goal, speed=0.0)
    try:
        daemon.client(60)
        proc = executive("execute", "--connect", daemon.endpoint, "--task", "hanoi", "--no-prompt", "--json",
                         "--initial", '{"Blue Disk": "Left Peg"}', library=short_of_the_goal, timeout=120)
    finally:
        daemon.close()
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["goal_reached"] is False, out
    assert proc.returncode == 4, (proc.returncode, proc.stdout, proc.stderr)


def test_initial_names_are_case_insensitive(short_of_the_goal):
    """Found: `--initial '{"Blue Disk": "Middle Peg"}'` was refused ('unknown object'), while the
    language takes `pick up the Blue Disk`."""
    proc = executive("execute", "hanoi", "--json", "--initial", '{"Blue Disk": "Middle  Peg"}', library=short_of_the_goal)
    assert "unknown" not in proc.stderr, proc.stderr
    out = json.loads(proc.stdout)
    assert out["final_state"]["blue disk"] == "middle peg", out
    # a name that is no object is still refused, naming the valid ones
    bad = executive("execute", "hanoi", "--initial", '{"Purple Disk": "middle peg"}', library=short_of_the_goal)
    assert bad.returncode == 2 and "blue disk" in bad.stderr, bad.stderr


def test_log_takes_the_number_a_newcomer_types(short_of_the_goal):
    """Found: `executive log demo-1` was refused; `library` lists demo-000001. The short form is read as
    it; an id that is not there names the ids `library` lists, diagram versions too."""
    proc = executive("log", "demo-1", library=short_of_the_goal)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("demo-000001: demonstration of hanoi by p01")
    missing = executive("log", "demo-7", library=short_of_the_goal)
    assert missing.returncode == 2
    assert "'demo-7'" in missing.stderr and "demo-000001" in missing.stderr, missing.stderr
    assert "diag-hanoi-v1" in missing.stderr, missing.stderr
