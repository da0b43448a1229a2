"""Versioned diagram blobs: every save appends a version, none is ever overwritten.

A *diagram* is a name (a task or a subtask) and whose it is: the shared one (instructor None, what a
run without an instructor decides with) or one instructor's own. Each diagram has its own version
counter, 1, 2, 3 … without gaps, so "version 3 of hanoi" is the shared policy's third save and
"p01's version 3" that instructor's third, whatever was saved in between (schema version 2; version 1
numbered every save of a name with one counter, see schema.py). The blob is opaque text (decision/
owns its format).
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections.abc import Mapping
from typing import Any

from executive.memory.errors import choose, unknown
from executive.memory.models import RecordInfo
from executive.memory.records import as_dict, check_name, dumps
from executive.memory.store import Store

DIAGRAM_KINDS: tuple[str, ...] = ("task", "subtask")


def save(store: Store, task: str, blob: str, instructor: str | None, kind: str,
         meta: Mapping[str, Any] | None) -> int:
    check_name(task, "diagram task name")
    if kind not in DIAGRAM_KINDS:
        raise choose("diagram kind", kind, DIAGRAM_KINDS)
    if not isinstance(blob, str):
        raise ValueError(f"diagram blob must be text (str), got {type(blob).__name__}")
    meta_json = dumps(as_dict(meta, "diagram meta"), "diagram meta")
    with store.write() as conn:
        # the counter is the diagram's own: read and bumped under the write lock (BEGIN IMMEDIATE),
        # so two processes saving the same diagram get consecutive numbers, never the same one
        (version,) = conn.execute("SELECT COALESCE(MAX(version), 0) + 1 FROM diagrams"
                                  " WHERE task = ? AND instructor IS ?", (task, instructor)).fetchone()
        conn.execute("INSERT INTO diagrams (task, instructor, version, kind, created, meta, blob)"
                     " VALUES (?, ?, ?, ?, ?, ?, ?)", (task, instructor, version, kind, time.time(), meta_json, blob))
    return version


def _versions(conn: sqlite3.Connection, task: str, instructor: str | None) -> list[int]:
    return [v for (v,) in conn.execute("SELECT version FROM diagrams WHERE task = ? AND instructor IS ?"
                                       " ORDER BY version", (task, instructor))]


def _owners(conn: sqlite3.Connection, task: str) -> list[str | None]:
    return [i for (i,) in conn.execute("SELECT DISTINCT instructor FROM diagrams WHERE task = ?"
                                       " ORDER BY instructor IS NOT NULL, instructor", (task,))]


def whose(instructor: str | None) -> str:
    return "shared" if instructor is None else f"instructor {instructor!r}'s own"


def names(conn: sqlite3.Connection, kind: str | None = None) -> list[str]:
    if kind is not None and kind not in DIAGRAM_KINDS:
        raise choose("diagram kind", kind, DIAGRAM_KINDS)
    sql, params = "SELECT DISTINCT task FROM diagrams", ()
    if kind is not None:
        sql, params = sql + " WHERE kind = ?", (kind,)
    return [t for (t,) in conn.execute(sql + " ORDER BY task", params)]


def load(store: Store, task: str, version: int | None, instructor: str | None) -> tuple[int, str] | None:
    """(version, blob) of one diagram: `instructor` None is the shared one. None if the name has no
    diagram at all; a version that diagram lacks is an error naming the versions it has."""
    if version is not None and (isinstance(version, bool) or not isinstance(version, int)):
        raise ValueError(f"diagram version must be an int, got {version!r}")
    with store.read() as conn:
        sql, params = "SELECT version, blob FROM diagrams WHERE task = ? AND instructor IS ?", [task, instructor]
        if version is None:
            row = conn.execute(sql + " ORDER BY version DESC LIMIT 1", params).fetchone()
            return None if row is None else (row[0], row[1])
        row = conn.execute(sql + " AND version = ?", [*params, version]).fetchone()
        if row is not None:
            return row[0], row[1]
        owners = _owners(conn, task)
        if not owners:
            return None
        known = _versions(conn, task, instructor)
        if not known:
            raise ValueError(f"diagram {task!r} has no {whose(instructor)} diagram; its diagrams: "
                             + ", ".join(whose(o) for o in owners))
        raise ValueError(f"diagram {task!r} ({whose(instructor)}) has no version {version}; valid versions:"
                         f" {', '.join(map(str, known))}")


def versions(store: Store, task: str) -> list[dict[str, Any]]:
    """Every version of every diagram of `task`, in the order they were saved; each one's `version`
    counts within its own diagram (task, instructor), `id` is what `executive library` lists."""
    with store.read() as conn:
        rows = conn.execute("SELECT version, created, instructor, kind, meta, old_version FROM diagrams"
                            " WHERE task = ? ORDER BY id", (task,)).fetchall()
    return [{"version": v, "created": c, "instructor": i, "kind": k, "meta": json.loads(m),
             "id": diagram_id(task, v, i), **({"old_version": o} if o is not None else {})}
            for v, c, i, k, m, o in rows]


def rename(store: Store, old: str, new: str) -> None:
    check_name(new, "new diagram name")
    with store.write() as conn:
        if not conn.execute("SELECT 1 FROM diagrams WHERE task = ? LIMIT 1", (old,)).fetchone():
            raise unknown("diagram", old, names(conn))
        if old == new:
            return
        if conn.execute("SELECT 1 FROM diagrams WHERE task = ? LIMIT 1", (new,)).fetchone():
            raise ValueError(f"cannot rename diagram {old!r} to {new!r}: {new!r} already exists;"
                             " choose a name not in: " + ", ".join(names(conn)))
        conn.execute("UPDATE diagrams SET task = ? WHERE task = ?", (new, old))
        conn.execute("INSERT INTO diagram_renames (old, new, at) VALUES (?, ?, ?)", (old, new, time.time()))


def renames(store: Store) -> list[dict[str, Any]]:
    with store.read() as conn:
        return [{"old": o, "new": n, "at": a}
                for o, n, a in conn.execute("SELECT old, new, at FROM diagram_renames ORDER BY rowid")]


def diagram_id(task: str, version: int, instructor: str | None = None) -> str:
    """`diag-hanoi-v3` (the shared diagram's version 3), `diag-hanoi@p01-v3` (p01's own version 3)."""
    own = "" if instructor is None else "@" + instructor.replace(" ", "_")
    return f"diag-{task.replace(' ', '_')}{own}-v{version}"


def infos(conn: sqlite3.Connection, task: str | None) -> list[RecordInfo]:
    """One row per diagram (task, instructor): its newest version, which is also how many it has (the
    counter has no gaps); SQLite takes the bare columns from the MAX row."""
    sql = ("SELECT task, instructor, MAX(version), kind, created, COUNT(*) FROM diagrams"
           + (" WHERE task = ?" if task is not None else "") + " GROUP BY task, instructor")
    rows = conn.execute(sql, (task,) if task is not None else ()).fetchall()
    return [RecordInfo(id=diagram_id(t, v, i), kind="diagram", task=t, instructor=i, steps=0, complete=True,
                       created=c, finished=c, summary={"version": v, "diagram_kind": k, "versions": n})
            for t, i, v, k, c, n in rows]
