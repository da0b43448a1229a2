"""The life-long task library: the one object the rest of the executive talks to.

A thin facade over records.py (demonstrations, executions) and diagrams.py (versioned diagrams),
so callers see one object with one lock and one file, whatever the tables look like.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from executive.memory import diagrams, records
from executive.memory.errors import choose
from executive.memory.models import Record, RecordInfo
from executive.memory.store import Store
from executive.vocabulary import Step

LISTING_KINDS: tuple[str, ...] = (*records.RECORD_KINDS, "diagram")


class Library:
    """`library.sqlite` inside `directory` (created if missing); safe to share between threads.

    `durable=False` drops the per-commit fsync: still safe if the process is killed, not if the
    machine loses power. Meant for tests and benchmarks.
    """

    def __init__(self, directory: str | Path, *, durable: bool = True, timeout: float = 30.0) -> None:
        self._store = Store(directory, durable=durable, timeout=timeout)

    @property
    def directory(self) -> Path:
        return self._store.directory

    @property
    def path(self) -> Path:
        return self._store.path

    # -- demonstrations and executions -------------------------------------------------------

    def start_record(self, kind: str, task: str, scenario: str | None = None, instructor: str | None = None,
                     initial_state: Mapping[str, Any] | None = None, meta: Mapping[str, Any] | None = None) -> str:
        """Opens a record (complete=False until finish) and returns its id, e.g. 'demo-000012'."""
        return records.start(self._store, kind, task, scenario, instructor, initial_state, meta)

    def append_step(self, rid: str, step: Step | Mapping[str, Any]) -> int:
        """Commits one step before returning; returns its position in the record (gaps follow undos)."""
        return records.append_step(self._store, rid, step)

    def drop_last_step(self, rid: str) -> Step | None:
        """Undo: removes the newest step that was not refused, counts the undo, keeps the step in
        `dropped_steps`. Returns None, counting nothing, when there is nothing to undo."""
        return records.drop_last_step(self._store, rid)

    def add_event(self, rid: str, kind: str, data: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Help requests, corrections, interrupts: returns {seq, kind, at, step_count, data} as stored."""
        return records.add_event(self._store, rid, kind, data)

    def finish(self, rid: str, summary: Mapping[str, Any] | None = None) -> None:
        records.finish(self._store, rid, summary)

    def records(self, task: str | None = None, kind: str | None = None) -> list[RecordInfo]:
        """Every record and one row per (diagram, instructor), oldest first."""
        if kind is not None and kind not in LISTING_KINDS:
            raise choose("record kind", kind, LISTING_KINDS)
        with self._store.read() as conn:
            rows: list[RecordInfo] = []
            if kind != "diagram":
                rows += records.infos(conn, task, kind)
            if kind in (None, "diagram"):
                rows += diagrams.infos(conn, task)
        return sorted(rows, key=lambda r: (r.created, r.id))

    def record(self, rid: str) -> Record:
        return records.record(self._store, rid)

    def demonstrations(self, task: str, complete_only: bool = False) -> list[Record]:
        return records.full_records(self._store, task, "demonstration", complete_only)

    def executions(self, task: str | None = None, complete_only: bool = False) -> list[Record]:
        return records.full_records(self._store, task, "execution", complete_only)

    def dropped_steps(self, rid: str) -> list[Step]:
        """Steps withdrawn by undo, in the order they were withdrawn, with result 'undone'.

        Nothing taught is ever lost: undo hides a step from learning, not from inspection."""
        return records.dropped_steps(self._store, rid)

    def tasks(self) -> list[str]:
        """Every task name that has a record or a diagram."""
        with self._store.read() as conn:
            return [t for (t,) in conn.execute(
                "SELECT task FROM records UNION SELECT task FROM diagrams ORDER BY 1")]

    def instructors(self) -> list[dict[str, Any]]:
        """Who taught what: {id, demonstrations, executions, diagrams} per instructor id."""
        with self._store.read() as conn:
            rows = conn.execute(
                "SELECT instructor, SUM(kind = 'demonstration'), SUM(kind = 'execution'), SUM(kind = 'diagram')"
                " FROM (SELECT instructor, kind FROM records UNION ALL"
                "       SELECT instructor, 'diagram' FROM diagrams)"
                " WHERE instructor IS NOT NULL GROUP BY instructor ORDER BY instructor").fetchall()
        return [{"id": i, "demonstrations": d, "executions": e, "diagrams": g} for i, d, e, g in rows]

    # -- diagrams ------------------------------------------------------------------------------

    def save_diagram(self, task: str, blob: str, *, instructor: str | None = None, kind: str = "task",
                     meta: Mapping[str, Any] | None = None) -> int:
        """Stores a new version (never overwrites) and returns its number, 1 for the first."""
        return diagrams.save(self._store, task, blob, instructor, kind, meta)

    def load_diagram(self, task: str, *, version: int | None = None,
                     instructor: str | None = None) -> tuple[int, str] | None:
        """(version, blob), newest by default; None if nothing was saved under that task (and instructor)."""
        return diagrams.load(self._store, task, version, instructor)

    def diagram_versions(self, task: str) -> list[dict[str, Any]]:
        return diagrams.versions(self._store, task)

    def diagram_names(self, kind: str | None = None) -> list[str]:
        with self._store.read() as conn:
            return diagrams.names(conn, kind)

    def rename_diagram(self, old: str, new: str) -> None:
        """Renames every version of `old`; refused if `new` is taken, so no two histories mix."""
        diagrams.rename(self._store, old, new)

    def diagram_renames(self) -> list[dict[str, Any]]:
        return diagrams.renames(self._store)

    # -- lifetime ------------------------------------------------------------------------------

    def close(self) -> None:
        self._store.close()

    def __enter__(self) -> "Library":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._store.closed else "open"
        return f"Library({str(self.directory)!r}, {state})"
