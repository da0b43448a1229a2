"""The life-long task library: the one object the rest of the executive talks to.

A thin facade over records.py (demonstrations, executions) and diagrams.py (versioned diagrams),
so callers see one object with one lock and one file, whatever the tables look like.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from executive.memory import corrections, diagrams, records
from executive.memory.corrections import Correction
from executive.memory.errors import choose
from executive.memory.models import Record, RecordInfo
from executive.memory.store import StallHook, Store
from executive.vocabulary import Step

LISTING_KINDS: tuple[str, ...] = (*records.RECORD_KINDS, "diagram", "correction")


class Library:
    """`library.sqlite` inside `directory` (created if missing); safe to share between threads.

    `durable=False` drops the per-commit fsync: still safe if the process is killed, not if the
    machine loses power. Meant for tests and benchmarks.
    """

    def __init__(self, directory: str | Path, *, durable: bool = True, timeout: float = 30.0,
                 read_only: bool | None = None) -> None:
        self._store = Store(directory, durable=durable, timeout=timeout, read_only=read_only)

    @property
    def read_only(self) -> bool:
        """Opened read-only (a read-only file system or no write permission): listing works, writes are refused."""
        return self._store.read_only

    def guard(self, on_stall: StallHook | None, on_resume: Callable[[], None] | None = None, *,
              busy_timeout: float | None = None) -> None:
        """Let the owner decide what happens while a write fails transiently (locked, full, I/O).

        Every public method retries such failures; `on_stall(reason, attempt, seconds)` runs between
        attempts (it may raise to give up) and `on_resume()` once a write succeeds again. A short
        `busy_timeout` makes a held lock show up at once instead of inside SQLite's own wait."""
        self._store.on_stall, self._store.on_resume = on_stall, on_resume
        if busy_timeout is not None:
            self._store.set_busy_timeout(busy_timeout)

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

    def finish(self, rid: str, summary: Mapping[str, Any] | None = None, *,
               steps: Sequence[Step | Mapping[str, Any]] = (),
               events: Sequence[tuple[str, Mapping[str, Any] | None]] = ()) -> None:
        """Mark the record complete; its closing `steps` and `(kind, data)` events go in the same
        transaction, so a finish that fails stores nothing and one that is retried stores them once."""
        records.finish(self._store, rid, summary, steps, events)

    def records(self, task: str | None = None, kind: str | None = None) -> list[RecordInfo]:
        """Every record, one row per (diagram, instructor) and one per correction, oldest first."""
        if kind is not None and kind not in LISTING_KINDS:
            raise choose("record kind", kind, LISTING_KINDS)
        with self._store.read() as conn:
            rows: list[RecordInfo] = []
            if kind in (None, *records.RECORD_KINDS):
                rows += records.infos(conn, task, kind)
            if kind in (None, "diagram"):
                rows += diagrams.infos(conn, task)
            if kind in (None, "correction"):
                rows += [c.info() for c in corrections.listing(conn, task)]
        return sorted(rows, key=lambda r: (r.created, r.id))

    def record(self, rid: str) -> Record:
        return records.record(self._store, rid)

    def demonstrations(self, task: str, complete_only: bool = False) -> list[Record]:
        return records.full_records(self._store, task, "demonstration", complete_only)

    def executions(self, task: str | None = None, complete_only: bool = False) -> list[Record]:
        return records.full_records(self._store, task, "execution", complete_only)

    def corrections(self, task: str | None = None, *, include_withdrawn: bool = False) -> list[Correction]:
        """Corrections given during autonomous runs, oldest first; withdrawn ones only if asked."""
        with self._store.read() as conn:
            found = corrections.listing(conn, task)
        return found if include_withdrawn else [c for c in found if c.active]

    def withdraw_correction(self, cid: str, *, by: str | None = None) -> Correction:
        """Takes a correction back (kept, marked withdrawn; learning leaves it out). Returns it, marked."""
        return corrections.withdraw(self._store, cid, by)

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
        """Stores a new version of the diagram (task, instructor) — never overwrites — and returns its
        number: 1 for that diagram's first, then 2, 3 …, counted apart from every other diagram's."""
        return diagrams.save(self._store, task, blob, instructor, kind, meta)

    def load_diagram(self, task: str, *, version: int | None = None,
                     instructor: str | None = None) -> tuple[int, str] | None:
        """(version, blob) of the shared diagram, or with `instructor` of that instructor's own; the newest
        by default. None if nothing was saved under that name; a version (or instructor) the name
        lacks is a ValueError naming what it has."""
        return diagrams.load(self._store, task, version, instructor)

    def diagram_versions(self, task: str) -> list[dict[str, Any]]:
        """Every version of every diagram of `task` in save order: {version, instructor, kind, created,
        meta, id[, old_version]}; filter on `instructor` for one diagram's history (gapless, 1 …)."""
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


def _guarded(method: Callable) -> Callable:
    @functools.wraps(method)
    def guarded(self: Library, *args: Any, **kwargs: Any) -> Any:
        return self._store.retrying(lambda: method(self, *args, **kwargs))
    return guarded


# Every public method is one transaction (or only reads), so each is retried as a whole while SQLite
# reports a transient failure: "every library write is guarded", including methods added later.
for _name, _value in list(vars(Library).items()):
    if callable(_value) and not _name.startswith("_") and _name not in ("close", "guard"):
        setattr(Library, _name, _guarded(_value))
del _name, _value
