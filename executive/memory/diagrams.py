"""Versioned diagram blobs: every save appends a version, none is ever overwritten.

Versions are numbered per task name (1, 2, ...) whoever saved them, so "version 3 of hanoi" names
one blob; the instructor is a filter on top. The blob is opaque text (decision/ owns its format).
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
        (version,) = conn.execute("SELECT COALESCE(MAX(version), 0) + 1 FROM diagrams WHERE task = ?",
                                  (task,)).fetchone()
        conn.execute("INSERT INTO diagrams (task, version, kind, instructor, created, meta, blob)"
                     " VALUES (?, ?, ?, ?, ?, ?, ?)", (task, version, kind, instructor, time.time(), meta_json, blob))
    return version


def _versions(conn: sqlite3.Connection, task: str) -> list[int]:
    return [v for (v,) in conn.execute("SELECT version FROM diagrams WHERE task = ? ORDER BY version", (task,))]


def names(conn: sqlite3.Connection, kind: str | None = None) -> list[str]:
    if kind is not None and kind not in DIAGRAM_KINDS:
        raise choose("diagram kind", kind, DIAGRAM_KINDS)
    sql, params = "SELECT DISTINCT task FROM diagrams", ()
    if kind is not None:
        sql, params = sql + " WHERE kind = ?", (kind,)
    return [t for (t,) in conn.execute(sql + " ORDER BY task", params)]


def load(store: Store, task: str, version: int | None, instructor: str | None) -> tuple[int, str] | None:
    with store.read() as conn:
        sql, params = "SELECT version, blob FROM diagrams WHERE task = ?", [task]
        if instructor is not None:
            sql += " AND instructor = ?"
            params.append(instructor)
        if version is None:
            row = conn.execute(sql + " ORDER BY version DESC LIMIT 1", params).fetchone()
            return None if row is None else (row[0], row[1])
        if isinstance(version, bool) or not isinstance(version, int):
            raise ValueError(f"diagram version must be an int, got {version!r}")
        row = conn.execute(sql + " AND version = ?", [*params, version]).fetchone()
        if row is not None:
            return row[0], row[1]
        known = _versions(conn, task)
        if not known:
            return None
        by = f" by instructor {instructor!r}" if instructor is not None else ""
        raise ValueError(f"diagram {task!r} has no version {version}{by}; valid versions:"
                         f" {', '.join(map(str, known))}")


def versions(store: Store, task: str) -> list[dict[str, Any]]:
    with store.read() as conn:
        rows = conn.execute("SELECT version, created, instructor, kind, meta FROM diagrams WHERE task = ?"
                            " ORDER BY version", (task,)).fetchall()
    return [{"version": v, "created": c, "instructor": i, "kind": k, "meta": json.loads(m)}
            for v, c, i, k, m in rows]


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


def diagram_id(task: str, version: int) -> str:
    return f"diag-{task.replace(' ', '_')}-v{version}"


def infos(conn: sqlite3.Connection, task: str | None) -> list[RecordInfo]:
    """One row per (task, instructor): its newest version; SQLite takes the bare columns from the MAX row."""
    sql = ("SELECT task, instructor, MAX(version), kind, created, COUNT(*) FROM diagrams"
           + (" WHERE task = ?" if task is not None else "") + " GROUP BY task, instructor")
    rows = conn.execute(sql, (task,) if task is not None else ()).fetchall()
    return [RecordInfo(id=diagram_id(t, v), kind="diagram", task=t, instructor=i, steps=0, complete=True,
                       created=c, finished=c, summary={"version": v, "diagram_kind": k, "versions": n})
            for t, i, v, k, c, n in rows]
