"""Every diagram save is a new version; old versions stay readable, renames keep the whole history.

A diagram is a name and whose it is (the shared one, or one instructor's own); each counts its own
versions 1, 2, 3 … (schema version 2)."""

from __future__ import annotations

import pytest

from executive.memory import Library


@pytest.fixture
def lib(tmp_path):
    with Library(tmp_path, durable=False) as library:
        yield library


def test_versions_are_kept_and_newest_is_default(lib):
    assert lib.load_diagram("hanoi") is None
    assert lib.save_diagram("hanoi", '{"v": 1}', instructor="p01", meta={"demos": 3}) == 1
    assert lib.save_diagram("hanoi", '{"v": 2}', instructor="p02") == 1
    assert lib.save_diagram("hanoi", '{"v": 3}', instructor="p01", meta={"demos": 5}) == 2
    assert lib.save_diagram("hanoi", '{"s": 1}') == 1
    assert lib.load_diagram("hanoi") == (1, '{"s": 1}')  # no instructor: the shared diagram
    assert lib.load_diagram("hanoi", instructor="p01") == (2, '{"v": 3}')
    assert lib.load_diagram("hanoi", instructor="p01", version=1) == (1, '{"v": 1}')
    assert lib.load_diagram("hanoi", instructor="p02") == (1, '{"v": 2}')
    assert lib.load_diagram("hanoi", instructor="p09") is None
    with pytest.raises(ValueError, match=r"'hanoi' has no instructor 'p09''s own diagram; its diagrams: shared,"
                                         r" instructor 'p01''s own, instructor 'p02''s own"):
        lib.load_diagram("hanoi", instructor="p09", version=1)
    with pytest.raises(ValueError, match=r"'hanoi' \(instructor 'p01''s own\) has no version 3; valid versions: 1, 2"):
        lib.load_diagram("hanoi", instructor="p01", version=3)
    versions = lib.diagram_versions("hanoi")
    assert [(v["version"], v["instructor"], v["kind"], v["meta"], v["id"]) for v in versions] == [
        (1, "p01", "task", {"demos": 3}, "diag-hanoi@p01-v1"), (1, "p02", "task", {}, "diag-hanoi@p02-v1"),
        (2, "p01", "task", {"demos": 5}, "diag-hanoi@p01-v2"), (1, None, "task", {}, "diag-hanoi-v1")]
    assert versions[0]["created"] <= versions[2]["created"]


def test_a_name_without_a_shared_diagram_has_none_to_load(lib):
    lib.save_diagram("hanoi", "own", instructor="p01")
    assert lib.load_diagram("hanoi") is None
    with pytest.raises(ValueError, match="has no shared diagram"):
        lib.load_diagram("hanoi", version=1)


def test_versions_survive_reopen_byte_identical(tmp_path):
    blob = '{"tables": [0.1, 0.30000000000000004], "name": "risotto \u00e9"}\n'
    with Library(tmp_path) as lib:
        lib.save_diagram("risotto", "old")
        lib.save_diagram("risotto", blob)
    with Library(tmp_path) as lib:
        assert lib.load_diagram("risotto") == (2, blob)
        assert lib.load_diagram("risotto", version=1) == (1, "old")


def test_versions_are_numbered_per_diagram(lib):
    assert lib.save_diagram("hanoi", "a") == 1
    assert lib.save_diagram("risotto", "b") == 1
    assert lib.save_diagram("hanoi", "c", instructor="p01") == 1
    assert lib.save_diagram("fetch_put", "d", kind="subtask") == 1
    assert lib.save_diagram("hanoi", "e") == 2
    assert lib.save_diagram("hanoi", "f", instructor="p01") == 2
    assert lib.save_diagram("hanoi", "g", instructor="p 02") == 1
    assert [r.id for r in lib.records(kind="diagram")] == [
        "diag-risotto-v1", "diag-fetch_put-v1", "diag-hanoi-v2", "diag-hanoi@p01-v2", "diag-hanoi@p_02-v1"]


def test_listing_shows_newest_version_per_diagram(lib):
    lib.save_diagram("hanoi", "a", instructor="p01")
    lib.save_diagram("hanoi", "b", instructor="p01")
    lib.save_diagram("hanoi", "c", instructor="p02")
    lib.save_diagram("fetch(A, B)", "d", kind="subtask")
    rows = lib.records(kind="diagram")
    assert {(r.task, r.instructor, r.summary["version"], r.summary["versions"], r.summary["diagram_kind"])
            for r in rows} == {("hanoi", "p01", 2, 2, "task"), ("hanoi", "p02", 1, 1, "task"),
                               ("fetch(A, B)", None, 1, 1, "subtask")}
    assert all(r.steps == 0 and r.complete for r in rows)
    assert sorted(r.id for r in lib.records(task="hanoi", kind="diagram")) == ["diag-hanoi@p01-v2", "diag-hanoi@p02-v1"]
    assert lib.diagram_names() == ["fetch(A, B)", "hanoi"]
    assert lib.diagram_names(kind="subtask") == ["fetch(A, B)"]


def test_rename_keeps_all_versions(lib):
    lib.save_diagram("fetch_put(A, B, on)", "v1", kind="subtask")
    lib.save_diagram("fetch_put(A, B, on)", "v2", kind="subtask")
    lib.save_diagram("fetch_put(A, B, on)", "own", kind="subtask", instructor="p03")
    lib.rename_diagram("fetch_put(A, B, on)", "fetch(A, B)")
    assert lib.load_diagram("fetch_put(A, B, on)") is None
    assert lib.load_diagram("fetch(A, B)") == (2, "v2")
    assert lib.load_diagram("fetch(A, B)", version=1) == (1, "v1")
    assert lib.load_diagram("fetch(A, B)", instructor="p03") == (1, "own")
    assert [v["instructor"] for v in lib.diagram_versions("fetch(A, B)")] == [None, None, "p03"]
    assert lib.save_diagram("fetch(A, B)", "v3", kind="subtask") == 3
    assert [(r["old"], r["new"]) for r in lib.diagram_renames()] == [("fetch_put(A, B, on)", "fetch(A, B)")]


def test_rename_refuses_unknown_or_taken_names(lib):
    lib.save_diagram("fetch(A, B)", "x", kind="subtask")
    lib.save_diagram("chop_feature(knife, A)", "y", kind="subtask")
    with pytest.raises(ValueError, match=r"unknown diagram 'fetch\(A, C\)'.*fetch\(A, B\)"):
        lib.rename_diagram("fetch(A, C)", "grab(A, B)")
    with pytest.raises(ValueError, match="already exists"):
        lib.rename_diagram("fetch(A, B)", "chop_feature(knife, A)")
    assert lib.load_diagram("fetch(A, B)") == (1, "x")
