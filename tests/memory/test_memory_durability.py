"""Nothing is lost: a SIGKILLed writer leaves every committed step readable, other processes see commits."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
from pathlib import Path

from executive.memory import Library

ROOT = Path(__file__).resolve().parents[2]

WRITER = """
import sys
from executive.memory import Library
from executive.vocabulary import Step
lib = Library(sys.argv[1])
rid = lib.start_record("demonstration", "hanoi", "hanoi", "p01", {"blue disk": "left peg"})
print(rid, flush=True)
i = 0
while True:
    lib.append_step(rid, Step(index=i, instruction="move to right peg", state_before={"i": i},
                              state_after={"i": i + 1}))
    print(i, flush=True)  # reported only once committed, as the daemon reports success
    i += 1
"""

STARTER = """
import sys
from executive.memory import Library
from executive.vocabulary import Step
with Library(sys.argv[1]) as lib:
    for k in range(int(sys.argv[2])):
        rid = lib.start_record("demonstration", "hanoi", instructor=sys.argv[3])
        lib.append_step(rid, Step(index=0, instruction="done"))
        lib.finish(rid, {"goal_reached": True})
        print(rid, flush=True)
"""


def _python(code: str, *args: str, **kw) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.Popen([sys.executable, "-c", code, *args], env=env, stdout=subprocess.PIPE, text=True, **kw)


def test_sigkilled_writer_keeps_every_committed_step(tmp_path):
    writer = _python(WRITER, str(tmp_path))
    try:
        rid = writer.stdout.readline().strip()
        reported = -1
        while reported < 40:
            reported = int(writer.stdout.readline())
        # another process (this one) reads while the writer is still running: committed steps are visible
        with Library(tmp_path) as reader:
            live = reader.record(rid)
            assert live.complete is False
            assert len(live.steps) >= 41
        while reported < 80:
            reported = int(writer.stdout.readline())
        writer.send_signal(signal.SIGKILL)
        writer.wait(timeout=30)
        tail = writer.stdout.read()  # read(), not communicate(): lines already buffered by readline count too
    finally:
        if writer.poll() is None:
            writer.kill()
            writer.wait()
        writer.stdout.close()
    assert writer.returncode == -signal.SIGKILL
    reported = max([reported, *map(int, tail.split())])

    conn = sqlite3.connect(tmp_path / "library.sqlite")
    assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    conn.close()
    with Library(tmp_path) as lib:
        rec = lib.record(rid)
        stored = [s.index for s in rec.steps]
        assert stored == list(range(len(stored)))  # no holes, no torn step
        assert reported + 1 <= len(stored) <= reported + 2  # at most the step in flight is unreported
        assert rec.complete is False and rec.finished is None
        assert rec.initial_state == {"blue disk": "left peg"}
        assert rec.steps[-1].state_after == {"i": len(stored)}
        assert lib.records()[0].protocol_json() == {"id": rid, "kind": "demonstration", "task": "hanoi",
                                                    "instructor": "p01", "steps": len(stored), "complete": False,
                                                    "failed": False}
        # the library stays writable after the crash and ids keep counting
        assert lib.start_record("demonstration", "hanoi") == "demo-000002"


def test_two_processes_writing_get_unique_ids(tmp_path):
    Library(tmp_path).close()
    procs = [_python(STARTER, str(tmp_path), "15", name) for name in ("p01", "p02")]
    outputs = [p.communicate(timeout=60)[0].split() for p in procs]
    assert [p.returncode for p in procs] == [0, 0]
    ids = outputs[0] + outputs[1]
    assert sorted(ids) == [f"demo-{n:06d}" for n in range(1, 31)]
    with Library(tmp_path) as lib:
        infos = lib.records(kind="demonstration")
        assert len(infos) == 30 and all(r.complete and r.steps == 1 for r in infos)
        assert {r.instructor for r in infos} == {"p01", "p02"}
