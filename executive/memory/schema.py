"""The on-disk layout of `library.sqlite` and how an older file is brought up to date.

The schema is numbered with `PRAGMA user_version`: each entry of MIGRATIONS takes a file from
version i to i+1, all of them inside one transaction, so a library written by an older executive is
upgraded in place (or, if any statement fails, left exactly as it was) and a newer one is refused
instead of being misread. A read-only file cannot be upgraded; COMPAT presents an older schema as
the current one through temporary views, so it can still be read. docs/library_format.md describes it.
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

# Version 2: one version counter per diagram. A diagram is a name (task or subtask) and whose it is:
# the shared policy (instructor NULL) or one instructor's own. Version 1 numbered every save of a
# name with one counter, so the shared hanoi policy was v1, v6, v10 … with its instructors' policies
# in between; now each diagram counts 1, 2, 3 … on its own. Existing rows are renumbered in their
# old order; `old_version` keeps the number a row had before, and `id` the order of all saves.
_V2 = """
CREATE TABLE diagrams_v2 (
    id INTEGER PRIMARY KEY,
    task TEXT NOT NULL,
    instructor TEXT,
    version INTEGER NOT NULL CHECK (version >= 1),
    kind TEXT NOT NULL CHECK (kind IN ('task', 'subtask')),
    created REAL NOT NULL,
    meta TEXT NOT NULL DEFAULT '{}',
    blob TEXT NOT NULL,
    old_version INTEGER
);
INSERT INTO diagrams_v2 (task, instructor, version, kind, created, meta, blob, old_version)
    SELECT task, instructor, ROW_NUMBER() OVER (PARTITION BY task, instructor ORDER BY version),
           kind, created, meta, blob, version
    FROM diagrams ORDER BY task, version;
DROP TABLE diagrams;
ALTER TABLE diagrams_v2 RENAME TO diagrams;
CREATE UNIQUE INDEX diagrams_own ON diagrams (task, instructor, version);
CREATE UNIQUE INDEX diagrams_shared ON diagrams (task, version) WHERE instructor IS NULL;
"""

#: MIGRATIONS[i] takes user_version i to i + 1
MIGRATIONS: tuple[str, ...] = (_V1, _V2)
SCHEMA_VERSION = len(MIGRATIONS)

#: COMPAT[v]: temporary views (they shadow the file's tables of the same name, and write nothing to
#: the file) under which a read-only file of schema v reads as SCHEMA_VERSION
COMPAT: dict[int, str] = {
    1: """
CREATE TEMP VIEW diagrams AS
    SELECT rowid AS id, task, instructor,
           ROW_NUMBER() OVER (PARTITION BY task, instructor ORDER BY version) AS version,
           kind, created, meta, blob, version AS old_version
    FROM main.diagrams
""",
}


class MigrationError(Exception):
    """A migration statement failed; everything was rolled back, the file is as it was (schema `found`)."""

    def __init__(self, found: int, step: int, cause: BaseException) -> None:
        self.found, self.step, self.cause = found, step, cause
        super().__init__(f"upgrading the library from schema version {found} to {SCHEMA_VERSION} failed in"
                         f" migration {step} -> {step + 1} ({cause}); it was rolled back, so the file is unchanged"
                         f" (still schema version {found}) and an older executive still reads it")


def migrate(conn: sqlite3.Connection) -> int:
    """Bring the file to SCHEMA_VERSION in one transaction; returns the version found before.

    Caller holds no transaction. Every migration and the `user_version` bump commit together or not
    at all (SQLite's DDL is transactional), so a failure in migration 2 also undoes migration 1."""
    conn.execute("BEGIN IMMEDIATE")
    try:
        found = conn.execute("PRAGMA user_version").fetchone()[0]
        if found > SCHEMA_VERSION:
            raise ValueError(
                f"library schema version {found} is newer than this executive understands"
                f" (up to {SCHEMA_VERSION}); upgrade executive or use another --library directory")
        for version in range(found, SCHEMA_VERSION):
            try:
                for statement in _statements(MIGRATIONS[version]):
                    conn.execute(statement)
                conn.execute(f"PRAGMA user_version = {version + 1}")
            except sqlite3.Error as exc:
                raise MigrationError(found, version, exc) from exc
        conn.execute("COMMIT")
    except BaseException:
        conn.execute("ROLLBACK")
        raise
    return found


def read_compatibly(conn: sqlite3.Connection, found: int) -> bool:
    """Make a read-only connection to a file of schema `found` read as SCHEMA_VERSION; False if it cannot."""
    if found == SCHEMA_VERSION:
        return True
    if found not in COMPAT:
        return False
    for statement in _statements(COMPAT[found]):
        conn.execute(statement)
    return True


def _statements(script: str) -> list[str]:
    """executescript() would commit our transaction, so split the DDL and run it statement by statement."""
    return [s.strip() for s in script.split(";") if s.strip()]
