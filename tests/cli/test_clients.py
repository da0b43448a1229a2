"""Issue 15 items 1, 2, 5, 6, 7, 8 and 12: the Zenoh client commands against a real daemon process.

Every command runs as `python -m executive …` in its own process; the daemon is a real `executive run`
on a free loopback port; the library is a real SQLite file taught by `executive demonstrate` + `learn`.
"""

from __future__ import annotations

import json
import os
import re
import queue
import signal
import subprocess
import sys
import threading

import pytest

from cli_helpers import executive
from daemon_helpers import DaemonProcess, free_endpoint

from executive.session.hanoi_codes import initial_for

pytestmark = [pytest.mark.daemon, pytest.mark.slow]

#: one step from the goal: red and green on the right peg, blue on the left (code LLR reversed: RRL)
NEAR = {"red disk": "right peg", "green disk": "right peg", "blue disk": "left peg"}
FINISH = ["move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"]
#: LLM: the study's two demonstrations from here disagree, so the learned diagram asks (ambiguous)
LLM = initial_for("LLM")
ANSWER = "fetch_put(blue disk, right peg)"  # the shortest way on


@pytest.fixture
def daemon(taught, tmp_path):
    import shutil
    lib = tmp_path / "lib"
    shutil.copytree(taught, lib)  # each test's own copy: corrections write new diagram versions
    d = DaemonProcess(lib)
    d.client(60)
    yield d
    d.close()


def cli(d: DaemonProcess, *args, stdin: str | None = None, timeout: float = 180):
    cmd = [sys.executable, "-m", "executive", *args, "--connect", d.endpoint]
    return subprocess.run(cmd, input=stdin if stdin is not None else "", capture_output=True, text=True,
                          timeout=timeout)


def test_execute_on_the_daemon_follows_the_run_to_done(daemon):
    proc = cli(daemon, "execute", "--task", "hanoi", "--initial", json.dumps(NEAR))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("autonomous run run-") and "started on l3d/pr2" in lines[0]
    steps = [m.groups() for m in (re.match(r"^\s*(\d+)\. \[(\w+)\] (.*)$", line) for line in lines) if m]
    assert steps == [(str(i + 1), "subtask", f"{t}: success") for i, t in enumerate(FINISH)] + \
        [("5", "diagram", "done: success")], lines
    assert lines[-1] == "outcome: success; goal reached"


def test_execute_on_the_daemon_json_is_one_document(daemon):
    proc = cli(daemon, "execute", "--task", "hanoi", "--initial", json.dumps(NEAR), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)  # the whole of stdout is one JSON object
    assert out["outcome"] == "success" and out["goal_reached"] is True
    assert [s["instruction"] for s in out["steps"]][:4] == FINISH


def test_help_request_is_printed_and_answered_at_the_prompt(daemon):
    # typed as people type: articles, a full stop; a first answer that is refused, then a good one
    answers = "fetch_put(the unicorn, right peg)\nfetch_put(the Blue Disk, the right peg).\n"
    proc = cli(daemon, "execute", "--task", "hanoi", "--initial", json.dumps(LLM), stdin=answers)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    out = proc.stdout
    assert "help: ambiguous: the best options tie: " in out
    assert "  options: fetch_put(blue disk, left peg) | fetch_put(green disk, right peg)" in out
    assert out.count("correction (empty line: leave the robot waiting)>") == 2
    assert "refused: unknown argument 'unicorn'. Valid names: blue disk" in out
    assert f"correction by operator: {ANSWER}" in out  # the canonical form the daemon understood
    assert out.rstrip().endswith("outcome: success; goal reached")


def test_no_answer_leaves_the_robot_waiting_exit_3_then_correct_follows_the_run(daemon):
    first = cli(daemon, "execute", "--task", "hanoi", "--initial", json.dumps(LLM), stdin="")
    assert first.returncode == 3, first.stdout + first.stderr
    assert "the robot waits for a correction" in first.stdout
    # a correction that is not an instruction is refused: bad input, exit 2, the robot still waits
    bad = cli(daemon, "correct", "fly to the moon")
    assert bad.returncode == 2 and "refused" in bad.stderr and "Valid verbs: move to" in bad.stderr
    moved = cli(daemon, "correct", "fetch_put(the blue disk, right peg).")
    assert "correction accepted (cmd-" in moved.stdout and f": {ANSWER}" in moved.stdout
    assert moved.returncode == 0, moved.stdout + moved.stderr  # it followed the run to its success
    assert moved.stdout.rstrip().endswith("outcome: success; goal reached")
    # no run in progress any more: a correction is refused, exit 2
    none = cli(daemon, "correct", "move to red disk")
    assert none.returncode == 2 and "no autonomous run in progress" in none.stderr


def test_correct_that_the_world_refuses_exits_2_and_a_run_that_then_fails_exits_4(daemon):
    assert cli(daemon, "execute", "--task", "hanoi", "--initial", json.dumps(LLM), "--max-steps", "1",
               "--no-prompt").returncode == 3
    refused = cli(daemon, "correct", "put the blue disk on the left peg")  # nothing is held: nothing moves
    assert refused.returncode == 2, refused.stdout + refused.stderr
    assert "not holding blue disk" in refused.stderr
    failed = cli(daemon, "correct", ANSWER)  # accepted, then the run ends at its one-step limit
    assert failed.returncode == 4, failed.stdout + failed.stderr
    assert "outcome: failed (max_steps); goal not reached" in failed.stdout


def test_correct_no_wait_returns_once_accepted(daemon):
    assert cli(daemon, "execute", "--task", "hanoi", "--initial", json.dumps(LLM), "--no-prompt").returncode == 3
    proc = cli(daemon, "correct", "move to blue disk", "--no-wait")
    assert proc.returncode == 0 and "correction: accepted (cmd-" in proc.stdout


def test_teach_one_shot_exit_codes(daemon):
    ok = cli(daemon, "teach", "Move to the blue disk.")
    assert ok.returncode == 0, ok.stderr
    assert "ack: move to blue disk" in ok.stdout and "move to blue disk: success" in ok.stdout
    unknown = cli(daemon, "teach", "pick up the unicorn")
    assert unknown.returncode == 2 and "unknown object 'unicorn'" in unknown.stderr
    impossible = cli(daemon, "teach", "put blue disk on right peg")  # holds nothing: refused, nothing moved
    assert impossible.returncode == 2 and "refused" in impossible.stderr


def test_teach_prompt_start_says_the_world_is_reset_and_here_keeps_it(daemon):
    lines = ["move to the blue disk.", ":start", ":abort", ":here", ":abort", ":quit"]
    proc = cli(daemon, "teach", "hanoi", stdin="\n".join(lines) + "\n")
    assert proc.returncode == 0, proc.stderr
    assert "ack: move to blue disk" in proc.stdout
    assert "the world was reset to hanoi's start state" in proc.stdout and ":here starts one" in proc.stdout
    assert "the demonstration starts from the world as it was: " in proc.stdout
    assert ":here [TASK]" in proc.stderr  # the banner offers it


def _stream_lines(pipe, into: queue.Queue) -> None:
    for line in pipe:
        into.put(line)


def _wait_line(lines: queue.Queue, needle: str, timeout: float = 60.0) -> str:
    seen = []
    while True:
        try:
            line = lines.get(timeout=timeout)
        except queue.Empty:
            raise AssertionError(f"no line with {needle!r}; saw {seen}") from None
        seen.append(line)
        if needle in line:
            return line


@pytest.mark.parametrize("command", [["watch"], ["teach", "hanoi"]])
def test_a_vanished_daemon_is_reported_without_waiting_for_a_timeout(taught, command):
    d = DaemonProcess(taught)
    d.client(60)
    proc = subprocess.Popen([sys.executable, "-m", "executive", *command, "--connect", d.endpoint, "--timeout", "600"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        lines: queue.Queue = queue.Queue()
        threading.Thread(target=_stream_lines, args=(proc.stderr, lines), daemon=True).start()
        _wait_line(lines, "watching" if command[0] == "watch" else ":start")
        d.kill()  # SIGKILL: no goodbye from the daemon, only its liveliness token disappears
        line = _wait_line(lines, "went away")
        assert "the daemon for robot 'pr2' went away" in line
        assert proc.poll() is None  # it keeps waiting for the daemon to come back
    finally:
        proc.kill()
        proc.communicate(timeout=30)
        d.close()


def test_the_daemon_terminal_shows_one_line_per_command(taught, tmp_path):
    ep = free_endpoint()
    daemon = subprocess.Popen([sys.executable, "-m", "executive", "--library", str(taught), "run", "hanoi",
                               "--listen", ep, "--speed", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        client = [sys.executable, "-m", "executive"]
        teach = subprocess.run(client + ["teach", "move to the blue disk.", "--connect", ep, "--timeout", "60",
                                         "--instructor", "p05"], capture_output=True, text=True, timeout=120)
        assert teach.returncode == 0, teach.stderr
        subprocess.run(client + ["interrupt", "resume", "--connect", ep], capture_output=True, timeout=120)
    finally:
        daemon.send_signal(signal.SIGTERM)
        _, err = daemon.communicate(timeout=60)
    lines = err.splitlines()
    assert any(l.endswith('p05 instruction "move to the blue disk." (move to blue disk): accepted cmd-1')
               for l in lines), err
    assert any('operator interrupt "resume": refused: not paused' in l for l in lines), err
    # developer diagnostics and logger names stay behind -v
    assert not any("executive.link" in l or "WARNING" in l or "callback thread" in l for l in lines), err
    assert lines[0].startswith("executive: serving hanoi") and lines[-1] == "executive: stopped cleanly"


def test_daemon_verbose_shows_diagnostics(taught):
    ep = free_endpoint()
    daemon = subprocess.Popen([sys.executable, "-m", "executive", "--library", str(taught), "run", "hanoi",
                               "--listen", ep, "--speed", "0", "-v"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, env={**os.environ})
    try:
        subprocess.run([sys.executable, "-m", "executive", "interrupt", "resume", "--connect", ep, "--timeout", "60"],
                       capture_output=True, timeout=120)
    finally:
        daemon.send_signal(signal.SIGTERM)
        _, err = daemon.communicate(timeout=60)
    assert "executive.daemon.commands INFO" in err, err
