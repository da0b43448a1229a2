"""Bad input is refused with a ValueError that names what would have been valid."""

from __future__ import annotations

import sqlite3

import pytest

from executive.memory import SCHEMA_VERSION, Library
from executive.vocabulary import Step


@pytest.fixture
def lib(tmp_path):
    with Library(tmp_path / "lib", durable=False) as library:
        yield library


def test_unknown_record_id_names_the_known_ones(lib):
    rid = lib.start_record("demonstration", "hanoi")
    bad = "demo-00001"
    for call in (lambda: lib.record(bad), lambda: lib.append_step(bad, Step(index=0, instruction="done")),
                 lambda: lib.drop_last_step(bad), lambda: lib.add_event(bad, "help", {}),
                 lambda: lib.finish(bad, {}), lambda: lib.dropped_steps(bad)):
        with pytest.raises(ValueError, match=rf"unknown record id 'demo-00001'; valid: {rid}"):
            call()


def test_unknown_record_in_empty_library(lib):
    with pytest.raises(ValueError, match="holds none yet"):
        lib.record("demo-000001")


def test_wrong_kinds_name_the_valid_choices(lib):
    with pytest.raises(ValueError, match="'demonstration', 'execution'"):
        lib.start_record("demo", "hanoi")
    with pytest.raises(ValueError, match="'demonstration', 'execution', 'diagram'"):
        lib.records(kind="diagrams")
    with pytest.raises(ValueError, match="'task', 'subtask'"):
        lib.save_diagram("hanoi", "{}", kind="policy")
    with pytest.raises(ValueError, match="'task', 'subtask'"):
        lib.diagram_names(kind="policy")


def test_missing_diagram_version_names_existing_versions(lib):
    lib.save_diagram("hanoi", "a")
    lib.save_diagram("hanoi", "b")
    with pytest.raises(ValueError, match="no version 7; valid versions: 1, 2"):
        lib.load_diagram("hanoi", version=7)


def test_finished_record_steps_are_frozen(lib):
    rid = lib.start_record("demonstration", "hanoi")
    lib.finish(rid, {})
    with pytest.raises(ValueError, match="is finished"):
        lib.append_step(rid, Step(index=0, instruction="done"))
    with pytest.raises(ValueError, match="is finished"):
        lib.drop_last_step(rid)
    with pytest.raises(ValueError, match="is finished"):
        lib.finish(rid, {})
    lib.add_event(rid, "note", {"text": "events may annotate a finished record"})


def test_bad_values_raise_value_error(lib):
    rid = lib.start_record("demonstration", "hanoi")
    with pytest.raises(ValueError):
        lib.append_step(rid, {"index": 0, "instruction": "done", "result": "maybe"})
    with pytest.raises(ValueError, match="JSON"):
        lib.add_event(rid, "help", {"when": object()})
    with pytest.raises(ValueError, match="non-empty"):
        lib.start_record("demonstration", "")
    with pytest.raises(ValueError, match="text"):
        lib.save_diagram("hanoi", b"bytes")
    assert lib.record(rid).steps == [] and lib.record(rid).events == []


def test_diagram_ids_are_not_record_ids(lib):
    lib.save_diagram("hanoi", "a")
    with pytest.raises(ValueError, match="load_diagram"):
        lib.record("diag-hanoi-v1")


def test_closed_library_refuses_calls(tmp_path):
    lib = Library(tmp_path)
    lib.close()
    with pytest.raises(ValueError, match="closed"):
        lib.records()


def test_directory_that_is_a_file_is_refused(tmp_path):
    path = tmp_path / "file"
    path.write_text("x")
    with pytest.raises(ValueError, match="not a directory"):
        Library(path)


def test_file_that_is_not_a_library_is_refused(tmp_path):
    (tmp_path / "library.sqlite").write_bytes(b"this is not sqlite" * 100)
    with pytest.raises(ValueError, match="not a readable executive library"):
        Library(tmp_path)


def test_schema_is_versioned_and_newer_files_are_refused(tmp_path):
    Library(tmp_path).close()
    conn = sqlite3.connect(tmp_path / "library.sqlite")
    assert conn.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
    conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
    conn.close()
    with pytest.raises(ValueError, match="newer than this executive"):
        Library(tmp_path)
