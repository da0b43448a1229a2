"""The daemon under real library faults: a write lock held by another process for 40 s during a step,
a full file system (tmpfs in a private mount namespace). It survives, pauses the robot and says why,
answers interrupts within 1 s, refuses other commands meanwhile, resumes, and loses nothing."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from daemon_helpers import DaemonProcess, free_endpoint
from executive.link import LinkClient, make_config
from faults_helpers import LockHolder, can_unshare

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


def library_steps(path, rid):
    with sqlite3.connect(path) as conn:  # a reader beside the daemon (WAL: it never blocks the writer)
        return [r[0] for r in conn.execute("SELECT instruction FROM steps WHERE record_id = ? ORDER BY position",
                                           (rid,))]


def library_steps_in(pid, path, rid):
    """library_steps read inside the daemon's mount namespace (SQLite resolves /proc/PID/root away)."""
    code = (f"import sqlite3, json; c = sqlite3.connect({str(path)!r}); print(json.dumps([r[0] for r in c.execute("
            f"'SELECT instruction FROM steps WHERE record_id = ? ORDER BY position', ({rid!r},))]))")
    out = subprocess.run(["nsenter", "-t", str(pid), "-m", sys.executable, "-c", code], capture_output=True,
                         text=True, timeout=60, check=True)
    return json.loads(out.stdout)


def fill(path):
    """Write zeros until the file system has no block left (unbuffered, so nothing is pending at close)."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT)
    try:
        for size in (1 << 20, 65536, 4096, 512, 1):
            try:
                while True:
                    os.write(fd, b"\0" * size)
            except OSError:
                pass
    finally:
        os.close(fd)


def is_library_error(rid):
    return lambda m: m["kind"] == "error" and m["data"].get("reason") == "library" and m["data"]["during"] == rid


def interrupt_answered_at_once(client, action):
    """The verdict of an interrupt within 1 s (NoReply otherwise), while the library write is stalled."""
    verdict = client.interrupt(action, "p01", timeout=1.0)
    assert verdict["ok"], verdict
    return verdict


def test_write_lock_held_40_s_during_a_step(tmp_path):
    d = DaemonProcess(tmp_path / "lib", speed=1.0)
    try:
        c = d.client()
        fb = c.feedback()
        start = c.demonstration("start", "hanoi", "p01", timeout=30)
        assert start["ok"], start
        holder = LockHolder(d.library / "library.sqlite", 40)
        v = c.instruction("move to red disk", "p01", timeout=10)  # runs, then its step must be committed
        assert v["ok"], v
        err = fb.wait(is_library_error(v["id"]), 60)
        assert "write lock" in err["text"] and err["data"]["paused"] is True
        assert c.wait_state(lambda s: s["mode"] == "paused", 10)
        refused = c.instruction("move to blue disk", "p01", timeout=5)
        assert not refused["ok"] and "library cannot be written" in refused["error"], refused
        answered = 0
        while holder.proc.poll() is None:
            interrupt_answered_at_once(c, "pause")
            interrupt_answered_at_once(c, "resume")
            answered += 2
            time.sleep(2)
        assert answered >= 20  # interrupts kept being answered through the whole 40 s
        success = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error")
                          and m["data"].get("reason") != "library", 60)
        assert success["kind"] == "success", success
        assert library_steps(d.library / "library.sqlite", start["id"]) == ["move to red disk"]
        assert d.proc.poll() is None
        fin = c.demonstration("finish", "hanoi", "p01", timeout=30)
        assert fin["ok"], fin
        assert library_steps(d.library / "library.sqlite", start["id"]) == ["move to red disk", "done"]
    finally:
        d.close()


def test_a_command_whose_own_write_is_locked_is_refused_with_nothing_stored(tmp_path):
    d = DaemonProcess(tmp_path / "lib")
    try:
        c = d.client()
        holder = LockHolder(d.library / "library.sqlite", -1)
        try:
            v = c.demonstration("start", "hanoi", "p01", timeout=30)
            assert not v["ok"] and "write lock" in v["error"] and "nothing of it was stored" in v["error"], v
        finally:
            holder.release()
        with sqlite3.connect(d.library / "library.sqlite") as conn:
            assert conn.execute("SELECT COUNT(*) FROM records").fetchone()[0] == 0
        again = c.demonstration("start", "hanoi", "p01", timeout=30)
        assert again["ok"], again
    finally:
        d.close()


@pytest.mark.skipif(not can_unshare(), reason="needs unshare -m and tmpfs (root)")
def test_disk_full_when_a_step_ends(tmp_path):
    mnt = tmp_path / "mnt"
    mnt.mkdir()
    endpoint = free_endpoint()
    script = (f'mount -t tmpfs -o size=16m tmpfs "{mnt}" && exec "{sys.executable}" -m executive --library'
              f' "{mnt}/lib" run hanoi --listen {endpoint} --speed 1 --quiet')
    proc = subprocess.Popen(["unshare", "-m", "sh", "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    inside = f"/proc/{proc.pid}/root{mnt}"  # the daemon's private tmpfs, seen from here
    c = LinkClient("pr2", make_config("client", connect=endpoint))
    try:
        assert c.wait_for_daemon(60), proc.stderr.read() if proc.poll() is not None else "not alive"
        fb = c.feedback()
        start = c.demonstration("start", "hanoi", "p01", timeout=30)
        assert start["ok"], start
        filler = f"{inside}/filler"
        fill(filler)
        v = c.instruction("move to red disk", "p01", timeout=10)
        assert v["ok"], v
        err = fb.wait(is_library_error(v["id"]), 60)
        assert "full" in err["text"], err
        interrupt_answered_at_once(c, "pause")
        assert proc.poll() is None
        os.remove(filler)  # space again
        success = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] == "success", 60)
        assert success["data"]["instruction"] == "move to red disk"
        assert library_steps_in(proc.pid, mnt / "lib" / "library.sqlite", start["id"]) == ["move to red disk"]
        c.wait_state(lambda s: s["mode"] == "paused", 10)  # the pause sent during the stall holds
        assert c.interrupt("resume", "p01", timeout=10)["ok"]
        assert c.demonstration("finish", "hanoi", "p01", timeout=30)["ok"]
        assert library_steps_in(proc.pid, mnt / "lib" / "library.sqlite", start["id"]) == ["move to red disk", "done"]
    finally:
        c.close()
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=60)
