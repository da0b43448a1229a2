"""Corrections as records of their own: listed, looked up by id, withdrawn — never deleted.

A correction is stored where it happened, as a `correction` event of its execution record (so a
run replays in order). This module gives each one a stable id, `corr-<execution number>-<event
seq>` (e.g. `corr-000003-2`), and keeps withdrawals as `withdraw` events on the same record:
nothing is rewritten, so the library still shows what was said and when it was taken back, and
learning (session/learning.py) simply leaves withdrawn ones out. No schema change was needed.
"""

from __future__ import annotations

import json
import re
import sqlite3
import time
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from executive.memory.errors import unknown
from executive.memory.models import RecordInfo
from executive.memory.store import Store

ID_RE = re.compile(r"^corr-(\d{6})-(\d+)$")
#: the event kind that takes a correction back; its data is {"correction": "<id>", "by": ...}
WITHDRAW = "withdraw"


class Correction(BaseModel):
    """One correction an instructor gave during an autonomous run."""

    model_config = ConfigDict(frozen=True)

    id: str
    task: str
    execution: str  # the execution record it belongs to
    seq: int  # its event number in that record
    at: float
    text: str
    instructor: str | None = None
    replaces: str | None = None  # the step it replaced (None: it answered a help request)
    withdrawn: float | None = None  # when it was withdrawn, if it was
    data: dict[str, Any] = Field(default_factory=dict)  # the stored event payload (state, stack, ...)

    @property
    def active(self) -> bool:
        return self.withdrawn is None

    def info(self) -> RecordInfo:
        return RecordInfo(id=self.id, kind="correction", task=self.task, instructor=self.instructor, steps=0,
                          complete=True, created=self.at, finished=self.withdrawn,
                          summary={"text": self.text, "replaces": self.replaces, "execution": self.execution,
                                   "withdrawn": self.withdrawn is not None})


def correction_id(execution: str, seq: int) -> str:
    return f"corr-{execution.split('-', 1)[1]}-{seq}"


_SQL = ("SELECT r.id, r.task, e.seq, e.at, e.data FROM events e JOIN records r ON r.id = e.record_id"
        " WHERE e.kind = ? AND r.kind = 'execution'")


def listing(conn: sqlite3.Connection, task: str | None = None) -> list[Correction]:
    """Every correction (withdrawn ones too, marked), oldest first."""
    params: list[Any] = ["correction"]
    where = ""
    if task is not None:
        where, params = " AND r.task = ?", [*params, task]
    withdrawn: dict[str, float] = {}
    for (_rid, _task, _seq, at, data) in conn.execute(_SQL + where, (WITHDRAW, *params[1:])):
        withdrawn.setdefault(json.loads(data).get("correction"), at)
    out = []
    for rid, task_, seq, at, data in conn.execute(_SQL + where + " ORDER BY e.at, r.id, e.seq", params):
        payload = json.loads(data)
        cid = correction_id(rid, seq)
        out.append(Correction(id=cid, task=task_, execution=rid, seq=seq, at=at, text=payload.get("text", ""),
                              instructor=payload.get("instructor"), replaces=payload.get("replaces"),
                              withdrawn=withdrawn.get(cid), data=payload))
    return out


def withdraw(store: Store, cid: object, by: str | None = None) -> Correction:
    """Marks correction `cid` withdrawn (one `withdraw` event); refused if unknown or already withdrawn."""
    if not isinstance(cid, str) or not ID_RE.match(cid):
        raise ValueError(f"a correction id looks like 'corr-000003-2' (see `executive library --kind correction`),"
                         f" got {cid!r}")
    with store.write() as conn:
        known = {c.id: c for c in listing(conn)}
        found = known.get(cid)
        if found is None:
            raise unknown("correction id", cid, list(known))
        if found.withdrawn is not None:
            raise ValueError(f"correction {cid} ({found.text!r}) was already withdrawn")
        (seq,) = conn.execute("SELECT COALESCE(MAX(seq) + 1, 0) FROM events WHERE record_id = ?",
                              (found.execution,)).fetchone()
        (count,) = conn.execute("SELECT COUNT(*) FROM steps WHERE record_id = ?", (found.execution,)).fetchone()
        at = time.time()
        conn.execute("INSERT INTO events (record_id, seq, kind, at, step_count, data) VALUES (?, ?, ?, ?, ?, ?)",
                     (found.execution, seq, WITHDRAW, at, count,
                      json.dumps({"correction": cid, "by": by}, sort_keys=True, separators=(",", ":"))))
    return found.model_copy(update={"withdrawn": at})
