"""Issue 15 item 9, last clause: one version counter per diagram, through the real CLI.

A diagram is a name (task or subtask) and whose it is: the shared policy, or one instructor's own.
Each counts 1, 2, 3 … on its own, and `library`, `log ID`, `show NAME --version N [--instructor X]`
and `correct-at` use the same numbers. A library file of the previous schema (one counter per task
name, written by main's executive before this change) is migrated when opened, keeping every record.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import sqlite3
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli_helpers import executive, json_lines

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "memory"))
from library_v1_fixture import V1_RECORDS, make_v1_library  # noqa: E402

pytestmark = pytest.mark.slow

INSTRUCTORS = ("p01", "p02", "p03")
#: step 1 of every Hanoi execution here is the call fetch_put(blue disk, right peg); valid corrections of it
CORRECTIONS = ("fetch_put(blue disk, middle peg)", "move to green disk")


def diagrams(library) -> dict[str, dict]:
    """`library --kind diagram --json`, by id."""
    return {r["id"]: r for r in json_lines(executive("library", "--kind", "diagram", "--json",
                                                     library=library, check=True).stdout)}


def newest(library) -> dict[tuple, int]:
    """{(name, instructor): newest version} as `library` lists it; each must equal its count (no gaps)."""
    out = {}
    for r in diagrams(library).values():
        assert r["versions"] == r["version"], r
        out[r["task"], r["instructor"]] = r["version"]
    return out


@pytest.fixture(scope="module")
def corrected(tmp_path_factory):
    """Three Hanoi study demonstrations (p01-p03) taught with `demonstrate` and learned with `learn`,
    one execution each by p01 and p02, and p01's execution corrected with `correct-at`."""
    from executive.session.hanoi_codes import study_script_lines

    lib = tmp_path_factory.mktemp("versions") / "lib"
    script = lib.parent / "three.jsonl"
    script.write_text("\n".join(study_script_lines()[:3]) + "\n")
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True)
    learned = executive("learn", "hanoi", library=lib, check=True).stdout
    runs = {}
    for who in ("p01", "p02"):
        executive("execute", "hanoi", "--instructor", who, "--json", library=lib, check=True)
        runs[who] = json_lines(executive("library", "--kind", "execution", "--json", library=lib, check=True).stdout)[-1]["id"]
    fix = json.loads(executive("correct-at", runs["p01"], "1", CORRECTIONS[0], "--no-run", "--json",
                               library=lib, check=True).stdout)
    return lib, learned, runs, fix


def test_each_diagram_counts_its_own_versions_after_teaching_and_a_correction(corrected):
    lib, learned, runs, fix = corrected
    assert "learned hanoi v1 " in learned
    assert "per-instructor policies: p01 v1, p02 v1, p03 v1" in learned
    assert fix["diagram"] == "diag-hanoi@p01-v2" and fix["versions"] == {"hanoi": 2}
    assert newest(lib) == {("hanoi", None): 1, ("fetch_put", None): 1, ("hanoi", "p01"): 2,
                           ("hanoi", "p02"): 1, ("hanoi", "p03"): 1}
    assert set(diagrams(lib)) == {"diag-hanoi-v1", "diag-fetch_put-v1", "diag-hanoi@p01-v2",
                                  "diag-hanoi@p02-v1", "diag-hanoi@p03-v1"}
    text = executive("library", "--kind", "diagram", library=lib, check=True).stdout
    assert "diag-hanoi@p01-v2" in text and "version 2" in text


def test_log_library_and_show_agree_on_every_version(corrected):
    lib = corrected[0]
    seen = {}
    for listed in diagrams(lib).values():
        stem = listed["id"].rsplit("-v", 1)[0]
        for version in range(1, listed["version"] + 1):
            vid = f"{stem}-v{version}"
            doc = json.loads(executive("log", vid, "--json", library=lib, check=True).stdout)
            assert (doc["id"], doc["kind"], doc["task"], doc["instructor"], doc["version"]) == (
                vid, "diagram", listed["task"], listed["instructor"], version)
            line = executive("log", vid, library=lib, check=True).stdout.splitlines()
            assert line[0].startswith(f"{vid}: ") and f"version {version} of {listed['version']}" in line[0]
            args = ["show", listed["task"], "--version", version, "--format", "json"]
            if listed["instructor"]:
                args += ["--instructor", listed["instructor"]]
            assert f"executive {' '.join(map(str, args[:4]))}" in line[-1]  # log names the show command
            shown = json.loads(executive(*args, library=lib, check=True).stdout)
            assert shown["version"] == version and shown["instructor"] == listed["instructor"]
            document = doc["document"]
            stored = document["diagrams"] if "diagrams" in document else {document["name"]: document["diagram"]}
            assert shown["diagrams"] == {n: stored[n] for n in shown["diagrams"]}
            seen[vid] = shown["diagrams"]
    assert len(seen) == 6
    assert seen["diag-hanoi@p01-v1"]["hanoi"] != seen["diag-hanoi@p01-v2"]["hanoi"]  # the correction is in v2 only


def test_a_version_a_diagram_lacks_is_refused_naming_its_versions(corrected):
    lib = corrected[0]
    proc = executive("show", "hanoi", "--version", "2", library=lib)  # the shared one has only version 1
    assert proc.returncode == 2 and "(shared) has no version 2; valid versions: 1" in proc.stderr
    proc = executive("show", "hanoi", "--version", "3", "--instructor", "p01", library=lib)
    assert proc.returncode == 2 and "valid versions: 1, 2" in proc.stderr
    proc = executive("log", "diag-hanoi-v2", library=lib)
    assert proc.returncode == 2 and "diag-hanoi@p01-v2" in proc.stderr and "Traceback" not in proc.stderr


OPS = st.lists(st.sampled_from(["learn", "correct p01", "correct p02", "withdraw"]), min_size=3, max_size=5)


@settings(max_examples=3)
@given(ops=OPS)
def test_generated_learn_correct_withdraw_keep_each_diagram_gapless(corrected, tmp_path_factory, ops):
    """Every operation adds exactly the versions it should to exactly the diagrams it touches."""
    base, _learned, runs, _fix = corrected
    lib = tmp_path_factory.mktemp("ops") / "lib"
    shutil.copytree(base, lib)
    expected = newest(lib)
    for i, op in enumerate(ops):
        in_force = [r["id"] for r in json_lines(executive("library", "--kind", "correction", "--json",
                                                          library=lib, check=True).stdout) if not r["withdrawn"]]
        if op == "withdraw" and in_force:
            out = json.loads(executive("library", "withdraw", in_force[0], "--json", library=lib, check=True).stdout)
            relearn = True
        elif op == "learn":
            out, relearn = json.loads(executive("learn", "hanoi", "--json", library=lib, check=True).stdout), True
        else:
            who = "p02" if op == "correct p02" else "p01"
            out = json.loads(executive("correct-at", runs[who], "1", CORRECTIONS[i % 2], "--no-run", "--json",
                                       library=lib, check=True).stdout)
            expected["hanoi", who] += 1
            assert out["diagram"] == f"diag-hanoi@{who}-v{expected['hanoi', who]}"
            relearn = False
        if relearn:  # the shared policy, its subtask and every instructor's own: one more version each
            for key in expected:
                expected[key] += 1
            assert out["version"] == expected["hanoi", None]
        assert newest(lib) == expected, (ops[: i + 1], out)


# -- migration of a library written before schema 2 --------------------------------------------------

def test_a_version_1_library_is_migrated_on_open_keeping_every_record(tmp_path):
    lib = tmp_path / "lib"
    path = make_v1_library(lib)
    old_steps = dict(sqlite3.connect(path).execute("SELECT record_id, COUNT(*) FROM steps GROUP BY record_id"))
    listed = json_lines(executive("library", "--json", library=lib, check=True).stdout)
    assert sqlite3.connect(path).execute("PRAGMA user_version").fetchone() == (2,)
    assert [r["id"] for r in listed if r["kind"] in ("demonstration", "execution")] == V1_RECORDS
    assert [r["id"] for r in listed if r["kind"] == "correction"] == ["corr-000001-30"]
    assert {r["id"]: r["version"] for r in listed if r["kind"] == "diagram"} == {
        "diag-fetch_place-v3": 3, "diag-hanoi-v4": 4, "diag-hanoi@p01-v5": 5, "diag-hanoi@p02-v4": 4,
        "diag-hanoi@p03-v4": 4}
    for rid in V1_RECORDS:
        doc = json.loads(executive("log", rid, "--json", library=lib, check=True).stdout)
        assert len(doc["steps"]) == old_steps[rid]
    # p01's versions 1-5 were saves 2, 5, 7, 11 and 15 of hanoi before; log says so
    for version, old in zip(range(1, 6), (2, 5, 7, 11, 15)):
        first = executive("log", f"diag-hanoi@p01-v{version}", library=lib, check=True).stdout.splitlines()
        assert f"version {version} of 5" in first[0] and f"numbered {old} before" in first[1]
    assert "p01's version 3" in executive("show", "hanoi", "--instructor", "p01", "--version", "3",
                                          library=lib, check=True).stdout
    learned = executive("learn", "hanoi", library=lib, check=True).stdout  # the counters go on from there
    assert "learned hanoi v5 " in learned and "p01 v6, p02 v5, p03 v5" in learned


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_a_failed_migration_is_reported_and_leaves_the_file_intact(tmp_path):
    lib = tmp_path / "lib"
    path = make_v1_library(lib)
    conn = sqlite3.connect(path)
    conn.execute("CREATE TABLE diagrams_v2 (planted INTEGER)")  # the name migration 2 needs
    conn.commit()
    conn.close()
    before = digest(path)
    proc = executive("library", library=lib)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "from schema version 1 to 2 failed" in proc.stderr and "rolled back" in proc.stderr
    assert digest(path) == before
    assert sqlite3.connect(path).execute("PRAGMA user_version").fetchone() == (1,)


def _can_bind_read_only() -> bool:
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "-m", "sh", "-c", "mount --bind /tmp /tmp && mount -o remount,ro,bind /tmp"],
                           capture_output=True, timeout=10)
    return probe.returncode == 0


@pytest.mark.skipif(not _can_bind_read_only(), reason="needs unshare -m and bind mounts (root)")
def test_a_read_only_version_1_library_is_read_with_per_diagram_versions(tmp_path):
    lib = tmp_path / "lib"
    path = make_v1_library(lib)
    before = digest(path)
    ro = ["unshare", "-m", "sh", "-c", f'mount --bind "{lib}" "{lib}" && mount -o remount,ro,bind "{lib}"'
          f' && exec "$0" "$@"']

    def cli(*args):
        return subprocess.run([*ro, sys.executable, "-m", "executive", "--library", str(lib), *map(str, args)],
                              capture_output=True, text=True, timeout=120)

    out = cli("library", "--kind", "diagram", "--json")
    assert out.returncode == 0, out.stderr
    assert Counter(r["task"] for r in json_lines(out.stdout)) == {"hanoi": 4, "fetch_place": 1}
    assert {r["id"] for r in json_lines(out.stdout)} >= {"diag-hanoi-v4", "diag-hanoi@p01-v5"}
    out = cli("log", "diag-hanoi@p01-v5")
    assert out.returncode == 0 and "version 5 of 5" in out.stdout, out.stderr
    out = cli("show", "hanoi", "--version", "4", "--format", "json")
    assert out.returncode == 0 and json.loads(out.stdout)["version"] == 4, out.stderr
    out = cli("learn", "hanoi")
    assert out.returncode == 2 and "read-only" in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert digest(path) == before
