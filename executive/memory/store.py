"""One SQLite connection shared by the daemon's threads, with the transaction discipline the library needs.

Every write is its own `BEGIN IMMEDIATE ... COMMIT`: the write lock is taken up front, so two
processes never both read a counter and then collide, and a commit is the unit of durability (a
SIGKILLed writer loses only the transaction in flight). WAL mode lets readers in other processes
see every committed transaction while a writer is open. One lock serialises the threads of this
process, since a sqlite3 connection must not run two statements at once.
"""

from __future__ import annotations

import sqlite3
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from executive.memory.schema import FILENAME, migrate


class Store:
    def __init__(self, directory: str | Path, *, durable: bool = True, timeout: float = 30.0) -> None:
        self.directory = Path(directory).expanduser()
        if self.directory.exists() and not self.directory.is_dir():
            raise ValueError(f"library directory {str(self.directory)!r} exists and is not a directory;"
                             " pass a directory (it is created if missing)")
        self.directory.mkdir(parents=True, exist_ok=True)
        self.path = self.directory / FILENAME
        self._lock = threading.RLock()
        self._conn: sqlite3.Connection | None = sqlite3.connect(
            str(self.path), timeout=timeout, isolation_level=None, check_same_thread=False)
        try:
            mode = self._conn.execute("PRAGMA journal_mode = WAL").fetchone()[0]
            if mode.lower() != "wal":
                raise ValueError(f"{self.path}: SQLite refused WAL mode (got {mode!r});"
                                 " the library needs a local file system")
            # FULL syncs the WAL on every commit, so a committed step also survives a power cut;
            # NORMAL is safe against a killed process only and is for bulk tests and benchmarks.
            self._conn.execute(f"PRAGMA synchronous = {'FULL' if durable else 'NORMAL'}")
            self._conn.execute("PRAGMA foreign_keys = ON")
            migrate(self._conn)
        except sqlite3.DatabaseError as exc:
            self._conn.close()
            self._conn = None
            raise ValueError(f"{self.path} is not a readable executive library: {exc}") from exc
        except BaseException:
            self._conn.close()
            self._conn = None
            raise

    @property
    def closed(self) -> bool:
        return self._conn is None

    def _connection(self) -> sqlite3.Connection:
        if self._conn is None:
            raise ValueError(f"library {str(self.directory)!r} is closed; open a new Library")
        return self._conn

    @contextmanager
    def write(self) -> Iterator[sqlite3.Connection]:
        with self._lock:
            conn = self._connection()
            conn.execute("BEGIN IMMEDIATE")
            try:
                yield conn
            except BaseException:
                conn.execute("ROLLBACK")
                raise
            conn.execute("COMMIT")

    @contextmanager
    def read(self) -> Iterator[sqlite3.Connection]:
        """A read transaction, so that a record and its steps come from one consistent snapshot."""
        with self._lock:
            conn = self._connection()
            conn.execute("BEGIN")
            try:
                yield conn
            finally:
                conn.execute("COMMIT")

    def close(self) -> None:
        with self._lock:
            if self._conn is not None:
                self._conn.close()
                self._conn = None
