"""The library under real SQLite faults: locks, a full database, damaged and read-only files."""

from __future__ import annotations

import hashlib
import json
import sqlite3
import subprocess
import sys

import pytest

from executive.memory import CorruptLibrary, Library, LibraryUnavailable, ReadOnlyLibrary
from faults_helpers import LockHolder, can_unshare, filled_library, step

needs_unshare = pytest.mark.skipif(not can_unshare(), reason="needs unshare -m and tmpfs/bind mounts (root)")


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def cli(library, *args, prefix=()):
    return subprocess.run([*prefix, sys.executable, "-m", "executive", "--library", str(library), *args],
                          capture_output=True, text=True, timeout=120)


def test_a_held_write_lock_stalls_then_the_write_lands_once(tmp_path):
    lib = Library(tmp_path, durable=False)
    rid = lib.start_record("demonstration", "hanoi", "hanoi", "p01", {})
    stalls = []
    holder = LockHolder(lib.path, -1)
    try:
        def on_stall(reason, attempt, waited):
            stalls.append(reason)
            if attempt == 3:
                holder.release()
        lib.guard(on_stall, lambda: stalls.append("resumed"), busy_timeout=0.05)
        assert lib.append_step(rid, step(0)) == 0
    finally:
        holder.kill()
    assert len(stalls) == 4 and "write lock" in stalls[0] and stalls[-1] == "resumed"
    assert [s.instruction for s in lib.record(rid).steps] == ["move to red disk"]
    lib.close()


def test_without_a_hook_a_lock_held_too_long_is_a_clear_error_and_nothing_is_half_stored(tmp_path):
    lib = Library(tmp_path, durable=False, timeout=0.5)
    rid = lib.start_record("demonstration", "hanoi", "hanoi", "p01", {})
    holder = LockHolder(lib.path, -1)
    try:
        with pytest.raises(LibraryUnavailable, match="write lock.*nothing of this change was stored"):
            lib.append_step(rid, step(0))
    finally:
        holder.release()
    assert lib.record(rid).steps == []
    assert lib.append_step(rid, step(0)) == 0
    lib.close()


def test_a_full_database_stalls_and_resumes_with_nothing_lost(tmp_path):
    """SQLITE_FULL from SQLite itself: max_page_count caps the file as a full disk would."""
    lib = Library(tmp_path, durable=False)
    rid = lib.start_record("demonstration", "hanoi", "hanoi", "p01", {})
    conn = lib._store._conn
    pages = conn.execute("PRAGMA page_count").fetchone()[0]
    conn.execute(f"PRAGMA max_page_count = {pages}")
    reasons = []

    def on_stall(reason, attempt, waited):
        reasons.append(reason)
        if attempt == 2:
            conn.execute("PRAGMA max_page_count = 1000000")  # space freed
    lib.guard(on_stall)
    for i in range(60):  # the file must grow
        lib.append_step(rid, step(i, "move to red disk " + "y" * 500))
    assert reasons and "disk holding the library is full" in reasons[0]
    assert [s.index for s in lib.record(rid).steps] == list(range(60))
    lib.close()


def test_a_truncated_library_is_refused_and_not_written(tmp_path):
    filled_library(tmp_path)
    path = tmp_path / "library.sqlite"
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    before = digest(path)
    with pytest.raises(CorruptLibrary, match="damaged.*nothing was written"):
        Library(tmp_path)
    out = cli(tmp_path, "library")
    assert out.returncode == 2 and "damaged" in out.stderr and "Traceback" not in out.stderr, out.stderr
    out = cli(tmp_path, "learn", "hanoi")
    assert out.returncode == 2 and "damaged" in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert digest(path) == before


def test_a_page_overwritten_mid_file_is_refused_at_open(tmp_path):
    filled_library(tmp_path)
    path = tmp_path / "library.sqlite"
    with sqlite3.connect(path) as conn:
        page = conn.execute("PRAGMA page_size").fetchone()[0]
        count = conn.execute("PRAGMA page_count").fetchone()[0]
    assert count > 20
    data = bytearray(path.read_bytes())
    middle = (count // 2) * page
    data[middle:middle + page] = bytes((i * 37 + 11) % 256 for i in range(page))  # deterministic garbage
    path.write_bytes(bytes(data))
    before = digest(path)
    with pytest.raises(CorruptLibrary, match="damaged"):
        Library(tmp_path)
    out = cli(tmp_path, "run", "hanoi", "--listen", "tcp/127.0.0.1:1", "--quiet")
    assert out.returncode == 2 and "damaged" in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert digest(path) == before


def test_a_file_without_write_permission_opens_read_only(tmp_path):
    rid = filled_library(tmp_path, steps=3)
    lib = Library(tmp_path, read_only=True)
    assert lib.read_only and [r.id for r in lib.records()] == [rid]
    with pytest.raises(ReadOnlyLibrary, match="read-only"):
        lib.start_record("demonstration", "hanoi")
    lib.close()


@needs_unshare
def test_a_library_on_a_read_only_mount_lists_and_refuses_writes(tmp_path):
    rid = filled_library(tmp_path / "lib", steps=3)
    lib_dir = tmp_path / "lib"
    ro = ["unshare", "-m", "sh", "-c", f'mount --bind "{lib_dir}" "{lib_dir}" && mount -o remount,ro,bind'
          f' "{lib_dir}" && exec "$0" "$@"']
    out = cli(lib_dir, "library", "--json", prefix=ro)
    assert out.returncode == 0, out.stderr
    assert [json.loads(line)["id"] for line in out.stdout.splitlines()] == [rid]
    out = cli(lib_dir, "run", "hanoi", "--listen", "tcp/127.0.0.1:1", "--quiet", prefix=ro)
    assert out.returncode == 2 and "read-only" in out.stderr and "Traceback" not in out.stderr, out.stderr
    script = tmp_path / "one.jsonl"
    script.write_text(json.dumps({"task": "hanoi", "instructor": "p02", "instructions": ["move to red disk"]}) + "\n")
    out = cli(lib_dir, "demonstrate", "hanoi", "--script", str(script), prefix=ro)
    assert out.returncode == 2 and "is read-only" in out.stderr and "Traceback" not in out.stderr, out.stderr
