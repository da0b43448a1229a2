"""Real faults for a real SQLite library: another process holding the write lock, a full file system
(a small tmpfs in a private mount namespace), damaged files, a read-only mount."""

from __future__ import annotations

import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

from executive.memory import Library
from executive.vocabulary import Step


def can_unshare() -> bool:
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "-m", "sh", "-c", "mount -t tmpfs -o size=64k tmpfs /mnt && echo ok"],
                           capture_output=True, text=True)
    return probe.stdout.strip() == "ok"


class LockHolder:
    """Another process that takes the library's write lock (BEGIN IMMEDIATE) and keeps it until released."""

    def __init__(self, path: Path, seconds: float) -> None:
        code = textwrap.dedent(f"""
            import sqlite3, sys, time
            conn = sqlite3.connect({str(path)!r}, isolation_level=None, timeout=30)
            conn.execute("BEGIN IMMEDIATE")
            print("locked", flush=True)
            sys.stdin.readline() if {seconds} < 0 else time.sleep({seconds})
            conn.execute("ROLLBACK")
            print("released", flush=True)
        """)
        self.proc = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     text=True)
        assert self.proc.stdout.readline().strip() == "locked"

    def release(self) -> None:
        if self.proc.poll() is None:
            self.proc.stdin.write("\n")
            self.proc.stdin.flush()
        self.proc.wait(timeout=60)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait(timeout=30)


def step(i: int, text: str = "move to red disk") -> Step:
    return Step(index=i, instruction=text, chosen_by="instructor", instructor="p01", result="success",
                state_before={"red disk": "left peg"}, state_after={"red disk": "left peg"})


def filled_library(directory: Path, steps: int = 400) -> str:
    """A library big enough to span many pages; returns the demonstration's id."""
    with Library(directory, durable=False) as lib:
        rid = lib.start_record("demonstration", "hanoi", "hanoi", "p01", {"red disk": "left peg"})
        for i in range(steps):
            lib.append_step(rid, step(i, f"move to red disk {'x' * 200} {i}"))
        lib.finish(rid, {"goal_reached": True})
    return rid
