"""`executive demo hanoi`: the daemon and a scripted instructor in two processes, end to end.

The instructor (this process) teaches the 20 study demonstrations of section 6.1.4 over Zenoh,
learns, runs autonomously from all 27 start states, answers each help request with one
correction, and runs the 27 again. Everything goes through the public interfaces: Zenoh for the
robot, the library file for learning.
"""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Callable

from executive.link import LinkClient, make_config
from executive.memory import Library
from executive.session.learning import learn_task
from executive.session.hanoi_codes import (
    ALL_CODES, CODE_LEGEND, SIZE, code_from_state, disk_move, initial_for, shortest_path, study_script_lines,
)

Say = Callable[[str], None]


def free_endpoint() -> str:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


def next_instruction(state: dict, disk: str, peg: str) -> str:
    """The primitive instruction that advances the disk move (disk → peg) from `state`."""
    holding = state.get("right gripper") == disk or state.get("left gripper") == disk
    at = state.get("robot", "")
    if holding:
        return f"put {disk} on {peg}" if at == f"at {peg}" else f"move to {peg}"
    return f"pick up {disk}" if at == f"at {disk}" else f"move to {disk}"


def correction_for(help_data: dict) -> str:
    """What a knowledgeable instructor answers: the optimal move, as a call if the level offers one."""
    state = help_data["state"]
    held = next((state[g] for g in ("right gripper", "left gripper") if state.get(g, "empty") != "empty"), None)
    if held is not None:  # finish the move under way: put the disk where the shortest solution continues
        peg = min(_legal_pegs(state, held), key=lambda p: len(shortest_path(code_from_state({**state, held: p}))))
        return next_instruction(state, held, peg)
    code = code_from_state(state)
    path = shortest_path(code)
    if len(path) < 2:
        return "done"
    disk, peg = disk_move(path[0], path[1])
    offered = list(help_data.get("options") or []) + list(help_data.get("choices") or [])
    calls = [o for o in offered if "(" in o and o.endswith(")")]
    for option in calls:
        args = [a.strip() for a in option[option.index("(") + 1:-1].split(",")]
        if args[:2] == [disk, peg]:
            return option
    for option in calls:  # the same subtask with this move's arguments, even if never demonstrated
        if option.count(",") == 1:
            return f"{option[:option.index('(')]}({disk}, {peg})"
    return next_instruction(state, disk, peg)


def _legal_pegs(state: dict, disk: str) -> list[str]:
    pegs = []
    for peg in ("left peg", "middle peg", "right peg"):
        on = [d for d in SIZE if state.get(d) == peg]
        if all(SIZE[d] > SIZE[disk] for d in on):
            pegs.append(peg)
    return pegs


class Instructor:
    def __init__(self, client: LinkClient, say: Say) -> None:
        self.client = client
        self.fb = client.feedback()
        self.say = say

    def wait(self, ref: str, kinds: tuple[str, ...], timeout: float = 300.0) -> dict:
        return self.fb.wait(lambda m: m.get("ref") == ref and m["kind"] in kinds, timeout)

    def teach(self, line: dict) -> None:
        v = self.client.demonstration("start", line["task"], line["instructor"], timeout=60)
        if not v["ok"]:
            raise RuntimeError(f"demonstration start refused: {v['error']}")
        for text in line["instructions"]:
            v = self.client.instruction(text, line["instructor"], timeout=30)
            if not v["ok"]:
                raise RuntimeError(f"instruction '{text}' refused: {v['error']}")
            result = self.wait(v["id"], ("success", "error"))
            if result["kind"] != "success":
                raise RuntimeError(f"instruction '{text}' failed: {result['text']}")
        v = self.client.demonstration("finish", timeout=60)
        if not v["ok"]:
            raise RuntimeError(f"finish refused: {v['error']}")

    def run(self, code: str, correct: bool) -> tuple[str, int, dict]:
        """One autonomous run from `code`: (first help reason or 'solved', corrections given, done data)."""
        v = self.client.execute("hanoi", initial_for(code), timeout=60)
        if not v["ok"]:
            raise RuntimeError(f"execute refused: {v['error']}")
        first, corrections = "solved", 0
        while True:
            msg = self.wait(v["id"], ("help", "done"))
            if msg["kind"] == "done":
                return first, corrections, msg["data"]
            if first == "solved":
                first = msg["data"]["reason"]
            if not correct or corrections >= 40:
                self.client.interrupt("stop", timeout=30)
                continue
            answer = correction_for(msg["data"])
            cv = self.client.correction(answer, "demo-corrector", timeout=30)
            corrections += 1
            if not cv["ok"]:
                raise RuntimeError(f"correction '{answer}' refused: {cv['error']}")


def run_demo(library_dir: str, *, say: Say = print, speed: float = 0.0, kept: bool = False) -> int:
    """Teach, learn, run, correct, run again; says each phase's wall time and the total at the end.

    `kept`: the caller keeps `library_dir` afterwards (`--keep`), so the last line says where it is.
    """
    started = time.monotonic()
    phases: list[tuple[str, float]] = []
    mark = started

    def phase(name: str) -> None:
        nonlocal mark
        now = time.monotonic()
        phases.append((name, now - mark))
        mark = now

    endpoint = free_endpoint()
    cmd = [sys.executable, "-m", "executive", "--library", library_dir, "run", "hanoi", "--listen", endpoint,
           "--speed", str(speed), "--quiet"]
    daemon = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    client = None
    try:
        client = LinkClient("pr2", make_config("client", connect=endpoint))
        if not client.wait_for_daemon(120):
            raise RuntimeError(f"the daemon did not come up: {daemon.poll()}")
        say(f"daemon up on {endpoint} (pid {daemon.pid}); library {library_dir}")
        say(CODE_LEGEND)
        phase("daemon start")
        who = Instructor(client, say)
        lines = [json.loads(line) for line in study_script_lines()]
        for i, line in enumerate(lines, 1):
            who.teach(line)
            path = "-".join(_codes_of(line))
            say(f"taught demonstration {i:2d}/{len(lines)} ({line['instructor']}, {len(line['instructions'])} "
                f"instructions: {path})")
        phase("teach 20 demonstrations")
        with Library(library_dir) as lib:
            report = learn_task(lib, "hanoi")
        say(f"learned hanoi v{report.version} from {report.demonstrations} demonstrations")
        phase("learn")
        first = {code: who.run(code, correct=False)[0] for code in ALL_CODES}
        counts = Counter(first.values())
        say(_table("learned diagram, robot at home", first))
        say(f"first pass: {counts.get('solved', 0)}/27 solved, {counts.get('ambiguous', 0)} ambiguous, "
            f"{counts.get('unknown_state', 0)} unknown (seed 6.1.4: 11 solved, LLM ambiguous, unseen states unknown)")
        phase("first pass (27 runs)")
        total_corrections = 0
        for code in ALL_CODES:
            if first[code] == "solved":
                continue
            outcome, corrections, data = who.run(code, correct=True)
            total_corrections += corrections
            say(f"  correcting from {code}: {corrections} help request(s) answered, then {data['outcome']}")
        say(f"{total_corrections} corrections given over Zenoh")
        phase("corrections")
        second = {code: who.run(code, correct=False)[0] for code in ALL_CODES}
        say(_table("second pass", second))
        solved = sum(1 for v in second.values() if v == "solved")
        phase("second pass (27 runs)")
        say(f"second pass: {solved}/27 solved ({time.monotonic() - started:.0f} s)")
        say("wall time: " + ", ".join(f"{name} {secs:.1f} s" for name, secs in phases)
            + f"; demo total {time.monotonic() - started:.1f} s")
        if kept:
            say(f"library kept in {library_dir} (look at it with: executive --library {library_dir} library)")
        return 0 if solved == 27 else 4
    finally:
        if client is not None:
            client.close()
        if daemon.poll() is None:
            daemon.send_signal(signal.SIGTERM)
            try:
                daemon.wait(timeout=30)
            except subprocess.TimeoutExpired:
                daemon.kill()


def _codes_of(line: dict) -> list[str]:
    """The state codes a demonstration script passes through (start, then after each `put`)."""
    state = dict(line["initial"])
    codes = [code_from_state(state)]
    for text in line["instructions"]:
        if text.startswith("put ") and " on " in text:
            disk, peg = text[len("put "):].split(" on ", 1)
            state[disk] = peg
            codes.append(code_from_state(state))
    return codes


def _table(title: str, results: dict[str, str]) -> str:
    rows = [f"{title} (start = state code: pegs of red, green, blue):", "  start  result"]
    rows += [f"  {code}    {result}" for code, result in results.items()]
    return "\n".join(rows)
