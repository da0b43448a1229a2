"""Demonstrations and executions: rows of `records`, their `steps`, `events` and `dropped_steps`.

Each function is one transaction, so a caller never sees (and a crash never leaves) a step
without its record or an undo count without the step it removed.
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections.abc import Mapping, Sequence
from typing import Any

from executive.memory.errors import choose, unknown
from executive.memory.models import Record, RecordInfo
from executive.memory.store import Store
from executive.vocabulary import Step, canonical_json

RECORD_KINDS: tuple[str, ...] = ("demonstration", "execution")
ID_PREFIX: dict[str, str] = {"demonstration": "demo", "execution": "exec"}
#: step results drop_last_step skips: a refusal changed nothing in the world, so undo does not withdraw it
NOT_UNDOABLE: tuple[str, ...] = ("refused", "undone")


def dumps(value: Any, what: str) -> str:
    try:
        return canonical_json(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} must be JSON-serialisable (str, int, float, bool, None, lists, dicts):"
                         f" {exc}") from exc


def as_dict(value: Mapping[str, Any] | None, what: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ValueError(f"{what} must be a mapping (a dict), got {type(value).__name__}")
    return dict(value)


def check_name(value: object, what: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ValueError(f"{what} must be a non-empty string, got {value!r}")
    return value


def start(store: Store, kind: str, task: str, scenario: str | None, instructor: str | None,
          initial_state: Mapping[str, Any] | None, meta: Mapping[str, Any] | None) -> str:
    if kind not in RECORD_KINDS:
        raise choose("record kind", kind, RECORD_KINDS)
    check_name(task, "task")
    state_json = dumps(as_dict(initial_state, "initial_state"), "initial_state")
    meta_json = dumps(as_dict(meta, "meta"), "meta")
    with store.write() as conn:
        (n,) = conn.execute(
            "INSERT INTO counters (kind, next) VALUES (?, 1)"
            " ON CONFLICT (kind) DO UPDATE SET next = next + 1 RETURNING next", (kind,)).fetchone()
        rid = f"{ID_PREFIX[kind]}-{n:06d}"
        conn.execute(
            "INSERT INTO records (id, kind, task, scenario, instructor, initial_state, meta, created)"
            " VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (rid, kind, task, scenario, instructor, state_json, meta_json, time.time()))
    return rid


def _known_ids(conn: sqlite3.Connection) -> list[str]:
    return [r[0] for r in conn.execute("SELECT id FROM records ORDER BY created, id")]


def _require(conn: sqlite3.Connection, rid: object, *, open_only: bool = False) -> None:
    if not isinstance(rid, str):
        raise ValueError(f"record id must be a string such as 'demo-000001', got {rid!r}")
    row = conn.execute("SELECT complete FROM records WHERE id = ?", (rid,)).fetchone()
    if row is None:
        exc = unknown("record id", rid, _known_ids(conn))
        if rid.startswith("diag-"):
            exc = ValueError(f"{exc}; diagrams are read with load_diagram(task)")
        raise exc
    if open_only and row[0]:
        raise ValueError(f"record {rid!r} is finished; its steps can no longer change"
                         " (start a new record)")


def _next_position(conn: sqlite3.Connection, rid: str) -> int:
    (pos,) = conn.execute(
        "SELECT MAX(p) FROM (SELECT MAX(position) AS p FROM steps WHERE record_id = ?"
        " UNION ALL SELECT MAX(position) FROM dropped_steps WHERE record_id = ?)", (rid, rid)).fetchone()
    return 0 if pos is None else pos + 1


def _as_step(step: Step | Mapping[str, Any]) -> Step:
    if not isinstance(step, Step):
        if not isinstance(step, Mapping):
            raise ValueError(f"step must be a Step (or its dict), got {type(step).__name__}")
        step = Step.model_validate(dict(step))
    return step


def _insert_step(conn: sqlite3.Connection, rid: str, step: Step) -> int:
    pos = _next_position(conn, rid)
    conn.execute(
        "INSERT INTO steps (record_id, position, result, instruction, chosen_by, body)"
        " VALUES (?, ?, ?, ?, ?, ?)", (rid, pos, step.result, step.instruction, step.chosen_by, step.model_dump_json()))
    return pos


def append_step(store: Store, rid: str, step: Step | Mapping[str, Any]) -> int:
    step = _as_step(step)
    with store.write() as conn:
        _require(conn, rid, open_only=True)
        return _insert_step(conn, rid, step)


def drop_last_step(store: Store, rid: str) -> Step | None:
    marks = ", ".join("?" * len(NOT_UNDOABLE))
    with store.write() as conn:
        _require(conn, rid, open_only=True)
        row = conn.execute(
            f"SELECT position, body FROM steps WHERE record_id = ? AND result NOT IN ({marks})"
            " ORDER BY position DESC LIMIT 1", (rid, *NOT_UNDOABLE)).fetchone()
        if row is None:
            return None
        pos, body = row
        conn.execute("DELETE FROM steps WHERE record_id = ? AND position = ?", (rid, pos))
        conn.execute("INSERT INTO dropped_steps (record_id, position, dropped, body) VALUES (?, ?, ?, ?)",
                     (rid, pos, time.time(), body))
        conn.execute("UPDATE records SET undo = undo + 1 WHERE id = ?", (rid,))
    return Step.model_validate_json(body)


def _event_row(kind: str, data: Mapping[str, Any] | None) -> tuple[str, dict[str, Any], str]:
    check_name(kind, "event kind")
    payload = as_dict(data, "event data")
    return kind, payload, dumps(payload, "event data")


def _insert_event(conn: sqlite3.Connection, rid: str, kind: str, payload: dict[str, Any], data_json: str) -> dict[str, Any]:
    at = time.time()
    (seq,) = conn.execute("SELECT COALESCE(MAX(seq) + 1, 0) FROM events WHERE record_id = ?", (rid,)).fetchone()
    (count,) = conn.execute("SELECT COUNT(*) FROM steps WHERE record_id = ?", (rid,)).fetchone()
    conn.execute("INSERT INTO events (record_id, seq, kind, at, step_count, data) VALUES (?, ?, ?, ?, ?, ?)",
                 (rid, seq, kind, at, count, data_json))
    return {"seq": seq, "kind": kind, "at": at, "step_count": count, "data": payload}


def add_event(store: Store, rid: str, kind: str, data: Mapping[str, Any] | None) -> dict[str, Any]:
    row = _event_row(kind, data)
    with store.write() as conn:
        _require(conn, rid)
        return _insert_event(conn, rid, *row)


def finish(store: Store, rid: str, summary: Mapping[str, Any] | None, steps: Sequence[Step | Mapping[str, Any]] = (),
           events: Sequence[tuple[str, Mapping[str, Any] | None]] = ()) -> None:
    """Append the closing `steps` and `events` and mark the record complete, in one transaction: a
    finish that gives up (the write lock held, the disk full) has stored none of it, so finishing
    again stores it once (a finish used to store its `done` step, then fail on the next write)."""
    summary_json = dumps(as_dict(summary, "summary"), "summary")
    closing = [_as_step(s) for s in steps]
    rows = [_event_row(kind, data) for kind, data in events]
    with store.write() as conn:
        _require(conn, rid, open_only=True)
        for step in closing:
            _insert_step(conn, rid, step)
        for row in rows:
            _insert_event(conn, rid, *row)
        conn.execute("UPDATE records SET complete = 1, finished = ?, summary = ? WHERE id = ?",
                     (time.time(), summary_json, rid))


_INFO_SQL = (
    "SELECT r.id, r.kind, r.task, r.instructor, r.complete, r.scenario, r.created, r.finished,"
    " r.summary, r.undo, (SELECT COUNT(*) FROM steps s WHERE s.record_id = r.id),"
    " (SELECT COUNT(*) FROM steps s WHERE s.record_id = r.id AND s.result = 'refused')"
    " FROM records r")


def _info(row: tuple) -> RecordInfo:
    rid, kind, task, instructor, complete, scenario, created, finished, summary, undo, n, bad = row
    return RecordInfo(id=rid, kind=kind, task=task, instructor=instructor, steps=n, complete=bool(complete),
                      scenario=scenario, created=created, finished=finished, summary=json.loads(summary),
                      undo=undo, bad=bad)


def infos(conn: sqlite3.Connection, task: str | None, kind: str | None) -> list[RecordInfo]:
    where, params = _where(task, kind)
    return [_info(r) for r in conn.execute(f"{_INFO_SQL}{where} ORDER BY r.created, r.id", params)]


def _where(task: str | None, kind: str | None) -> tuple[str, tuple]:
    clauses, params = [], []
    if task is not None:
        clauses.append("r.task = ?")
        params.append(task)
    if kind is not None:
        clauses.append("r.kind = ?")
        params.append(kind)
    return (" WHERE " + " AND ".join(clauses) if clauses else ""), tuple(params)


def _full(conn: sqlite3.Connection, info: RecordInfo) -> Record:
    state, meta = conn.execute("SELECT initial_state, meta FROM records WHERE id = ?", (info.id,)).fetchone()
    steps = [Step.model_validate_json(b) for (b,) in conn.execute(
        "SELECT body FROM steps WHERE record_id = ? ORDER BY position", (info.id,))]
    events = [{"seq": seq, "kind": kind, "at": at, "step_count": count, "data": json.loads(data)}
              for seq, kind, at, count, data in conn.execute(
                  "SELECT seq, kind, at, step_count, data FROM events WHERE record_id = ? ORDER BY seq",
                  (info.id,))]
    return Record(info=info, initial_state=json.loads(state), steps=steps, events=events, meta=json.loads(meta))


def record(store: Store, rid: str) -> Record:
    with store.read() as conn:
        _require(conn, rid)
        row = conn.execute(f"{_INFO_SQL} WHERE r.id = ?", (rid,)).fetchone()
        return _full(conn, _info(row))


def full_records(store: Store, task: str | None, kind: str, complete_only: bool) -> list[Record]:
    with store.read() as conn:
        return [_full(conn, i) for i in infos(conn, task, kind) if i.complete or not complete_only]


def dropped_steps(store: Store, rid: str) -> list[Step]:
    with store.read() as conn:
        _require(conn, rid)
        rows = conn.execute("SELECT body FROM dropped_steps WHERE record_id = ? ORDER BY rowid",
                            (rid,)).fetchall()
    return [Step.model_validate_json(b).model_copy(update={"result": "undone"}) for (b,) in rows]
