"""Schema version 2: one version counter per diagram, and how a version-1 file gets there.

The version-1 file is the one main's executive wrote before this schema (library_v1_fixture.py says
how it was made); the migration must keep every record, renumber each diagram 1, 2, 3 … in its old
order, and either apply completely or leave the file exactly as it was.
"""

from __future__ import annotations

import hashlib
import sqlite3
from collections import defaultdict

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from executive.memory import SCHEMA_VERSION, Library
from executive.memory.schema import MIGRATIONS, migrate
from executive.memory.store import LibraryError, ReadOnlyLibrary
from library_v1_fixture import V1_DIAGRAMS, V1_RECORDS, make_v1_library, table_rows


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def expected_numbers(rows):
    """(task, instructor, old version) in save order -> {old version of task: new version}, per task."""
    counters, out = defaultdict(int), {}
    for task, who, old in rows:
        counters[task, who] += 1
        out[task, old] = counters[task, who]
    return out


def test_schema_version_is_2():
    assert SCHEMA_VERSION == 2 == len(MIGRATIONS)


def test_a_version_1_file_is_migrated_keeping_every_record(tmp_path):
    path = make_v1_library(tmp_path)
    untouched = ["SELECT * FROM records ORDER BY id", "SELECT * FROM steps ORDER BY record_id, position",
                 "SELECT * FROM events ORDER BY record_id, seq", "SELECT * FROM dropped_steps",
                 "SELECT * FROM counters ORDER BY kind", "SELECT * FROM diagram_renames ORDER BY rowid"]
    before = {sql: table_rows(path, sql) for sql in untouched}
    old = {(t, v): (k, i, c, m, b) for t, v, k, i, c, m, b in table_rows(
        path, "SELECT task, version, kind, instructor, created, meta, blob FROM diagrams")}
    assert len(old) == len(V1_DIAGRAMS) and before[untouched[0]]

    with Library(tmp_path) as lib:
        assert [r.id for r in lib.records() if r.kind in ("demonstration", "execution")] == V1_RECORDS
        assert [c.id for c in lib.corrections(include_withdrawn=True)] == ["corr-000001-30"]
        listed = {r.id: r.summary["version"] for r in lib.records(kind="diagram")}
    assert table_rows(path, "PRAGMA user_version") == [(2,)]
    assert {sql: table_rows(path, sql) for sql in untouched} == before
    numbers = expected_numbers(V1_DIAGRAMS)
    new = table_rows(path, "SELECT task, old_version, version, kind, instructor, created, meta, blob FROM diagrams")
    assert len(new) == len(old)
    for task, was, version, *rest in new:
        assert tuple(rest) == old[task, was], (task, was)  # content, owner and time kept
        assert version == numbers[task, was]
    assert listed == {"diag-fetch_place-v3": 3, "diag-hanoi-v4": 4, "diag-hanoi@p01-v5": 5,
                      "diag-hanoi@p02-v4": 4, "diag-hanoi@p03-v4": 4}
    with Library(tmp_path) as lib:  # reopening migrates nothing more; new saves continue each counter
        assert lib.save_diagram("hanoi", "next") == 5
        assert lib.save_diagram("hanoi", "next", instructor="p02") == 5
        assert lib.save_diagram("fetch_place", "next", kind="subtask") == 4


def test_a_failed_migration_leaves_the_file_as_it_was_and_says_why(tmp_path):
    path = make_v1_library(tmp_path)
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE diagrams_v2 (planted INTEGER)")  # migration 2 creates this table: it fails
    conn.commit()
    conn.close()
    before = digest(path)
    with pytest.raises(LibraryError) as err:
        Library(tmp_path)
    message = str(err.value)
    assert "from schema version 1 to 2 failed" in message and "diagrams_v2 already exists" in message
    assert "rolled back" in message and "unchanged" in message
    assert digest(path) == before
    assert table_rows(path, "PRAGMA user_version") == [(1,)]
    assert len(table_rows(path, "SELECT * FROM diagrams")) == len(V1_DIAGRAMS)


def test_a_failure_late_in_the_migration_undoes_its_earlier_statements(tmp_path):
    """The failing statement is not the first: the new table was already created and filled."""
    make_v1_library(tmp_path)
    path = tmp_path / "library.sqlite"
    conn = sqlite3.connect(path, isolation_level=None)
    conn.execute("CREATE INDEX diagrams_shared ON records (task)")  # the name migration 2's last statement needs
    with pytest.raises(Exception, match="diagrams_shared already exists"):
        migrate(conn)
    assert conn.execute("PRAGMA user_version").fetchone() == (1,)
    assert [r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE name LIKE 'diagrams%' ORDER BY 1")] == [
        "diagrams", "diagrams_shared"]
    assert conn.execute("SELECT COUNT(*), MAX(version) FROM diagrams").fetchone() == (len(V1_DIAGRAMS), 17)
    conn.close()


def test_a_read_only_version_1_file_is_read_per_diagram_and_left_untouched(tmp_path):
    path = make_v1_library(tmp_path)
    before = digest(path)
    with Library(tmp_path, read_only=True) as lib:
        assert lib.read_only
        ids = [r.id for r in lib.records(kind="diagram")]
        assert sorted(ids) == sorted(["diag-fetch_place-v3", "diag-hanoi-v4", "diag-hanoi@p01-v5",
                                      "diag-hanoi@p02-v4", "diag-hanoi@p03-v4"])
        shared = [v["version"] for v in lib.diagram_versions("hanoi") if v["instructor"] is None]
        assert shared == [1, 2, 3, 4]
        assert [v["old_version"] for v in lib.diagram_versions("hanoi") if v["instructor"] is None] == [1, 6, 10, 14]
        assert lib.load_diagram("hanoi", version=2)[0] == 2
        assert lib.load_diagram("hanoi", instructor="p01")[0] == 5
        with pytest.raises(ReadOnlyLibrary):
            lib.save_diagram("hanoi", "x")
    assert digest(path) == before and table_rows(path, "PRAGMA user_version") == [(1,)]


def test_a_read_only_file_of_an_unknown_old_schema_is_refused_clearly(tmp_path):
    path = make_v1_library(tmp_path)
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA user_version = 0")
    conn.close()
    with pytest.raises(LibraryError, match="schema version 0.*cannot be upgraded in place while read-only"):
        Library(tmp_path, read_only=True)


# -- generated histories -----------------------------------------------------------------------------

NAMES = ("hanoi", "risotto", "fetch_put")
WHO = (None, "p01", "p02", "p 03")
saves = st.lists(st.tuples(st.sampled_from(NAMES), st.sampled_from(WHO)), min_size=1, max_size=40)


@settings(max_examples=40)
@given(saves)
def test_every_diagram_counts_its_own_versions_without_gaps(tmp_path_factory, ops):
    directory = tmp_path_factory.mktemp("gen")
    model: dict[tuple, list[str]] = defaultdict(list)
    with Library(directory, durable=False) as lib:
        for i, (name, who) in enumerate(ops):
            kind = "subtask" if name == "fetch_put" else "task"
            blob = f"{name}/{who}/{i}"
            model[name, who].append(blob)
            assert lib.save_diagram(name, blob, instructor=who, kind=kind) == len(model[name, who])
        for (name, who), blobs in model.items():
            history = [v["version"] for v in lib.diagram_versions(name) if v["instructor"] == who]
            assert history == list(range(1, len(blobs) + 1))
            for version, blob in enumerate(blobs, 1):
                assert lib.load_diagram(name, version=version, instructor=who) == (version, blob)
        listed = {(r.task, r.instructor): (r.summary["version"], r.summary["versions"])
                  for r in lib.records(kind="diagram")}
        assert listed == {k: (len(b), len(b)) for k, b in model.items()}
        assert len({r.id for r in lib.records(kind="diagram")}) == len(model)


@settings(max_examples=30)
@given(saves)
def test_migrating_any_version_1_history_renumbers_each_diagram_in_its_old_order(tmp_path_factory, ops):
    """A version-1 file written by the old rule (one counter per name) with generated saves."""
    directory = tmp_path_factory.mktemp("v1gen")
    conn = sqlite3.connect(directory / "library.sqlite", isolation_level=None)
    for statement in MIGRATIONS[0].split(";"):
        if statement.strip():
            conn.execute(statement)
    conn.execute("PRAGMA user_version = 1")
    counter: dict[str, int] = defaultdict(int)
    rows = []
    for i, (name, who) in enumerate(ops):
        counter[name] += 1
        rows.append((name, who, counter[name]))
        conn.execute("INSERT INTO diagrams (task, version, kind, instructor, created, meta, blob) VALUES"
                     " (?, ?, 'task', ?, ?, '{}', ?)", (name, counter[name], who, 1000.0 + i, f"{name}/{who}/{i}"))
    conn.close()
    numbers = expected_numbers(rows)
    with Library(directory, durable=False) as lib:
        for name, who, old in rows:
            version = numbers[name, old]
            found = lib.load_diagram(name, version=version, instructor=who)
            assert found is not None and found[1].startswith(f"{name}/{who}/")
            entry = next(v for v in lib.diagram_versions(name) if v["version"] == version and v["instructor"] == who)
            assert entry["old_version"] == old
        for name in {n for n, _w, _o in rows}:
            for who in {w for n, w, _o in rows if n == name}:
                history = [v["version"] for v in lib.diagram_versions(name) if v["instructor"] == who]
                assert history == list(range(1, len(history) + 1))
