"""The on-disk layout of `library.sqlite` and how an older file is brought up to date.

The schema is numbered with `PRAGMA user_version`: each entry of MIGRATIONS takes a file from
version i to i+1 inside one transaction, so a library written by an older executive is upgraded in
place and a newer one is refused instead of being misread. docs/library_format.md describes it.
"""

from __future__ import annotations

import sqlite3

FILENAME = "library.sqlite"

_V1 = """
CREATE TABLE counters (
    kind TEXT PRIMARY KEY,
    next INTEGER NOT NULL
);
CREATE TABLE records (
    id TEXT PRIMARY KEY,
    kind TEXT NOT NULL CHECK (kind IN ('demonstration', 'execution')),
    task TEXT NOT NULL,
    scenario TEXT,
    instructor TEXT,
    initial_state TEXT NOT NULL DEFAULT '{}',
    meta TEXT NOT NULL DEFAULT '{}',
    created REAL NOT NULL,
    finished REAL,
    complete INTEGER NOT NULL DEFAULT 0,
    summary TEXT NOT NULL DEFAULT '{}',
    undo INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX records_task ON records (task, kind);
CREATE TABLE steps (
    record_id TEXT NOT NULL REFERENCES records (id),
    position INTEGER NOT NULL,
    result TEXT NOT NULL,
    instruction TEXT NOT NULL,
    chosen_by TEXT NOT NULL,
    body TEXT NOT NULL,
    PRIMARY KEY (record_id, position)
);
CREATE INDEX steps_result ON steps (result);
CREATE TABLE dropped_steps (
    record_id TEXT NOT NULL REFERENCES records (id),
    position INTEGER NOT NULL,
    dropped REAL NOT NULL,
    body TEXT NOT NULL,
    PRIMARY KEY (record_id, position)
);
CREATE TABLE events (
    record_id TEXT NOT NULL REFERENCES records (id),
    seq INTEGER NOT NULL,
    kind TEXT NOT NULL,
    at REAL NOT NULL,
    step_count INTEGER NOT NULL,
    data TEXT NOT NULL DEFAULT '{}',
    PRIMARY KEY (record_id, seq)
);
CREATE TABLE diagrams (
    task TEXT NOT NULL,
    version INTEGER NOT NULL,
    kind TEXT NOT NULL CHECK (kind IN ('task', 'subtask')),
    instructor TEXT,
    created REAL NOT NULL,
    meta TEXT NOT NULL DEFAULT '{}',
    blob TEXT NOT NULL,
    PRIMARY KEY (task, version)
);
CREATE TABLE diagram_renames (
    old TEXT NOT NULL,
    new TEXT NOT NULL,
    at REAL NOT NULL
);
"""

#: MIGRATIONS[i] takes user_version i to i + 1
MIGRATIONS: tuple[str, ...] = (_V1,)
SCHEMA_VERSION = len(MIGRATIONS)


def migrate(conn: sqlite3.Connection) -> int:
    """Bring the file to SCHEMA_VERSION; returns the version found before. Caller holds no transaction."""
    conn.execute("BEGIN IMMEDIATE")
    try:
        found = conn.execute("PRAGMA user_version").fetchone()[0]
        if found > SCHEMA_VERSION:
            raise ValueError(
                f"library schema version {found} is newer than this executive understands"
                f" (up to {SCHEMA_VERSION}); upgrade executive or use another --library directory")
        for version in range(found, SCHEMA_VERSION):
            for statement in _statements(MIGRATIONS[version]):
                conn.execute(statement)
            conn.execute(f"PRAGMA user_version = {version + 1}")
        conn.execute("COMMIT")
    except BaseException:
        conn.execute("ROLLBACK")
        raise
    return found


def _statements(script: str) -> list[str]:
    """executescript() would commit our transaction, so split the DDL and run it statement by statement."""
    return [s.strip() for s in script.split(";") if s.strip()]
