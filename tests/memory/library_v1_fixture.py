"""A library file of schema version 1 (one version counter per task name), as the executive of main
at bae3939 wrote it, for the migration tests.

`data/library_v1.sql.gz` is the SQL dump (`sqlite3.Connection.iterdump`) of a library built with that
code through the real CLI, before schema 2 existed:

    executive demonstrate hanoi --script three.jsonl      # the first 3 Hanoi study demonstrations (p01-p03)
    executive learn hanoi                                 # hanoi v1 (shared), fetch_put v1, p01 v2, p02 v3, p03 v4
    executive execute hanoi --instructor p01              # exec-000001
    executive correct-at exec-000001 1 "fetch_put(blue disk, middle peg)" --instructor p01 --no-run   # hanoi v5 (p01)
    executive learn hanoi                                 # v6 shared, v7-v9 p01-p03
    executive library withdraw corr-000001-30             # relearned: v10 shared, v11-v13
    executive library rename fetch_put fetch_place        # v14 shared, v15-v17 (p01-p03)

A dump rather than the binary file: it is text, and loading it gives a fresh file in every test.
"""

from __future__ import annotations

import gzip
import sqlite3
from pathlib import Path

DUMP = Path(__file__).resolve().parent / "data" / "library_v1.sql.gz"

#: what the v1 file holds: every diagram row as (task, instructor, old version), in save order
V1_DIAGRAMS = ([("fetch_place", None, v) for v in (1, 2, 3)]
               + [("hanoi", who, v) for v, who in enumerate(
                   [None, "p01", "p02", "p03", "p01", None, "p01", "p02", "p03", None, "p01", "p02", "p03",
                    None, "p01", "p02", "p03"], 1)])
V1_RECORDS = ["demo-000001", "demo-000002", "demo-000003", "exec-000001"]


def make_v1_library(directory: Path) -> Path:
    """`directory/library.sqlite` of schema version 1, loaded from the dump; returns the file."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / "library.sqlite"
    conn = sqlite3.connect(path, isolation_level=None)
    conn.executescript(gzip.decompress(DUMP.read_bytes()).decode())
    conn.execute("PRAGMA user_version = 1")  # a dump does not carry it
    conn.execute("PRAGMA journal_mode = WAL")  # as the executive leaves every library
    conn.close()
    return path


def table_rows(path: Path, sql: str) -> list[tuple]:
    conn = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        return conn.execute(sql).fetchall()
    finally:
        conn.close()
