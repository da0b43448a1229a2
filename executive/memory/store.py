"""One SQLite connection shared by the daemon's threads, with the transaction discipline the library needs.

Faults (docs/library_format.md, "Faults"): the file is checked with `PRAGMA quick_check` before
anything is written, so a corrupt or truncated library is refused and never touched; a library on
a read-only file system (or without write permission) opens read-only, so it can still be listed;
a write that fails for a reason that can pass (another process holds the write lock, the disk is
full, an I/O error) is *transient*: `retrying()` calls the owner's stall hook and tries again, so
a daemon can pause its robot, say why, and resume once the write succeeds.

Every write is its own `BEGIN IMMEDIATE ... COMMIT`: the write lock is taken up front, so two
processes never both read a counter and then collide, and a commit is the unit of durability (a
SIGKILLed writer loses only the transaction in flight). WAL mode lets readers in other processes
see every committed transaction while a writer is open. One lock serialises the threads of this
process, since a sqlite3 connection must not run two statements at once.
"""

from __future__ import annotations

import logging
import os
import sqlite3
import threading
import time
import urllib.parse
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TypeVar

from executive.errors import InputError
from executive.memory.schema import COMPAT, FILENAME, SCHEMA_VERSION, MigrationError, migrate, read_compatibly

log = logging.getLogger("executive.memory")
T = TypeVar("T")

#: SQLite result codes (primary, by name) of a write that may succeed if tried again later
TRANSIENT = ("SQLITE_BUSY", "SQLITE_LOCKED", "SQLITE_FULL", "SQLITE_IOERR", "SQLITE_CANTOPEN", "SQLITE_PROTOCOL")
#: the reasons shown to people, by primary code
_REASONS = {"SQLITE_BUSY": "another process holds the library's write lock",
            "SQLITE_LOCKED": "the library is locked",
            "SQLITE_FULL": "the disk holding the library is full",
            "SQLITE_IOERR": "the library's disk reported an I/O error",
            "SQLITE_CANTOPEN": "the library's files cannot be opened",
            "SQLITE_PROTOCOL": "the library's lock protocol failed",
            "SQLITE_READONLY": "the library has become read-only"}

#: called between attempts of a transient write: (reason, attempt number, seconds since the first failure)
StallHook = Callable[[str, int, float], None]


class LibraryError(InputError, ValueError):
    """The library cannot be used as asked; the message says what is wrong and what to do (exit 2)."""


class CorruptLibrary(LibraryError):
    """The file failed SQLite's integrity check (or is no SQLite file): refused, never written to."""


class ReadOnlyLibrary(LibraryError):
    """A write to a library opened read-only."""


class LibraryUnavailable(LibraryError):
    """A write that could not be done (lock, disk full, I/O) and was given up; nothing of it was stored."""


def transient(exc: BaseException) -> str | None:
    """The human reason if `exc` is a write failure that can pass, else None."""
    if not isinstance(exc, sqlite3.OperationalError | sqlite3.DatabaseError):
        return None
    name = getattr(exc, "sqlite_errorname", "") or ""
    primary = next((code for code in (*TRANSIENT, "SQLITE_READONLY") if name.startswith(code)), None)
    if primary is None:
        text = str(exc).lower()  # errors raised before a code is attached (e.g. by the busy handler)
        primary = ("SQLITE_BUSY" if "locked" in text else "SQLITE_FULL" if "full" in text else
                   "SQLITE_IOERR" if "disk i/o" in text else None)
    if primary is None:
        return None
    return f"{_REASONS[primary]} ({exc})"


def _writable(directory: Path, path: Path) -> bool:
    if not os.access(directory, os.W_OK):
        return False
    return not path.exists() or os.access(path, os.W_OK)


class Store:
    def __init__(self, directory: str | Path, *, durable: bool = True, timeout: float = 30.0,
                 read_only: bool | None = None) -> None:
        self.directory = Path(directory).expanduser()
        if self.directory.exists() and not self.directory.is_dir():
            raise ValueError(f"library directory {str(self.directory)!r} exists and is not a directory;"
                             " pass a directory (it is created if missing)")
        self.path = self.directory / FILENAME
        if read_only is None:
            read_only = self.directory.exists() and self.path.exists() and not _writable(self.directory, self.path)
        if read_only and not self.path.exists():
            raise LibraryError(f"no library at {str(self.directory)!r} to open read-only")
        self.directory.mkdir(parents=True, exist_ok=True)
        self.read_only = read_only
        self.timeout = timeout
        self._lock = threading.RLock()
        self.on_stall: StallHook | None = None
        self.on_resume: Callable[[], None] | None = None
        #: the file's schema version when it was opened (older than SCHEMA_VERSION only if read-only)
        self.schema_found = SCHEMA_VERSION
        if read_only:
            self._conn = self._open_read_only()
            return
        self._conn: sqlite3.Connection | None = sqlite3.connect(
            str(self.path), timeout=timeout, isolation_level=None, check_same_thread=False)
        try:
            self._check_integrity(self._conn)
            mode = self._conn.execute("PRAGMA journal_mode = WAL").fetchone()[0]
            if mode.lower() != "wal":
                raise ValueError(f"{self.path}: SQLite refused WAL mode (got {mode!r});"
                                 " the library needs a local file system")
            # FULL syncs the WAL on every commit, so a committed step also survives a power cut;
            # NORMAL is safe against a killed process only and is for bulk tests and benchmarks.
            self._conn.execute(f"PRAGMA synchronous = {'FULL' if durable else 'NORMAL'}")
            self._conn.execute("PRAGMA foreign_keys = ON")
            migrate(self._conn)
        except MigrationError as exc:
            self._conn.close()
            self._conn = None
            reason = transient(exc.cause)
            if reason:
                raise LibraryUnavailable(f"library {str(self.path)!r} cannot be upgraded now: {reason}; {exc}") from exc
            raise LibraryError(f"library {str(self.path)!r}: {exc}. Report this with the file attached;"
                               " meanwhile an executive of the file's version can use it") from exc
        except LibraryError:
            self._conn.close()
            self._conn = None
            raise
        except sqlite3.DatabaseError as exc:
            self._conn.close()
            self._conn = None
            reason = transient(exc)
            if reason:
                raise LibraryUnavailable(f"library {str(self.path)!r} cannot be opened for writing: {reason}") from exc
            raise ValueError(f"{self.path} is not a readable executive library: {exc}") from exc
        except BaseException:
            self._conn.close()
            self._conn = None
            raise

    def _check_integrity(self, conn: sqlite3.Connection) -> None:
        """Refuse a damaged file before the first write: a truncated or overwritten page found later,
        in the middle of a demonstration, would lose what was taught and could spread the damage."""
        if not self.path.exists() or self.path.stat().st_size == 0:
            return  # a new library
        try:
            rows = [r[0] for r in conn.execute("PRAGMA quick_check(5)")]
        except sqlite3.DatabaseError as exc:
            if transient(exc) and "malformed" not in str(exc):
                raise
            rows = [str(exc)]
        if rows != ["ok"]:
            problems = "; ".join(str(r) for r in rows[:3])
            raise CorruptLibrary(
                f"{self.path} is not a readable executive library: it is damaged ({problems}); it was not opened for writing and nothing"
                " was written to it. Restore it from a backup, or move the directory away and start a new"
                " library (`sqlite3 library.sqlite .recover` may save part of it)")

    def _open_read_only(self) -> sqlite3.Connection:
        """Read-only: `mode=ro`, or `immutable=1` when SQLite cannot create the WAL index (-shm) next to
        a file on a read-only file system. Integrity is checked as for a writable library."""
        quoted = urllib.parse.quote(str(self.path.resolve()))
        last: Exception | None = None
        for params in ("mode=ro", "mode=ro&immutable=1"):
            try:
                conn = sqlite3.connect(f"file:{quoted}?{params}", uri=True, timeout=self.timeout,
                                       isolation_level=None, check_same_thread=False)
            except sqlite3.Error as exc:
                last = exc
                continue
            try:
                self._check_integrity(conn)
                found = conn.execute("PRAGMA user_version").fetchone()[0]
                # an older schema is read through temporary views (they live outside the file, so they
                # must exist before query_only, which forbids creating even those); the file is untouched
                if not read_compatibly(conn, found):
                    raise LibraryError(f"read-only library {str(self.path)!r} has schema version {found}, this"
                                       f" executive reads version {SCHEMA_VERSION} (read-only also"
                                       f" {', '.join(map(str, sorted(COMPAT)))}); it cannot be upgraded in place while read-only:"
                                       " open it once where it is writable, or use an executive of its version")
                conn.execute("PRAGMA query_only = ON")
                self.schema_found = found
                return conn
            except CorruptLibrary:
                conn.close()
                raise
            except LibraryError:
                conn.close()
                raise
            except sqlite3.Error as exc:
                conn.close()
                last = exc
        raise LibraryError(f"read-only library {str(self.path)!r} cannot be read: {last}")

    # -- faults ----------------------------------------------------------------------------------
    def set_busy_timeout(self, seconds: float) -> None:
        """How long SQLite itself waits for another process's write lock before reporting it busy."""
        with self._lock:
            self._connection().execute(f"PRAGMA busy_timeout = {int(seconds * 1000)}")

    def retrying(self, fn: Callable[[], T]) -> T:
        """`fn()` (one transaction), tried again while it fails transiently.

        With a stall hook (the daemon's), the hook runs between attempts and decides what to do
        meanwhile (it may raise to give up); without one, attempts continue for `timeout` seconds
        and then a LibraryUnavailable says why. Each attempt was rolled back, so trying again
        stores the data once."""
        attempt, first = 0, None
        while True:
            try:
                result = fn()
            except sqlite3.Error as exc:
                reason = transient(exc)
                if reason is None or self.read_only:
                    raise
                attempt += 1
                first = first or time.monotonic()
                waited = time.monotonic() - first
                log.warning("library write failed (attempt %d, %.1f s): %s", attempt, waited, reason)
                if self.on_stall is not None:
                    self.on_stall(reason, attempt, waited)
                elif waited >= self.timeout:
                    raise LibraryUnavailable(f"the library could not be written for {waited:.0f} s: {reason};"
                                             " nothing of this change was stored") from exc
                else:
                    time.sleep(min(0.05 * attempt, 1.0))
                continue
            if attempt and self.on_resume is not None:
                self.on_resume()
            return result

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
            if self.read_only:
                raise ReadOnlyLibrary(f"library {str(self.path)!r} is read-only (its file system or permissions);"
                                      " it can be listed and read, not changed; use a writable --library")
            conn.execute("BEGIN IMMEDIATE")
            try:
                yield conn
                conn.execute("COMMIT")  # inside the try: a failed COMMIT (disk full) is rolled back too
            except BaseException:
                if conn.in_transaction:
                    try:
                        conn.execute("ROLLBACK")
                    except sqlite3.Error:
                        log.warning("rollback failed", exc_info=True)
                raise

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
