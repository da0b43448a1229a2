"""Acceptance 1 of issue 14: replay of a recorded Hanoi execution restores every step's world.

Through the real CLI: demonstrate, learn, execute, then `executive replay ID --out DIR`. The restored
world at every step equals the recorded State and the recorded poses (to 1e-6); a picture pair is
written per step and the HTML page lists every step.
"""

from __future__ import annotations

import json
import sqlite3

import numpy as np
import pytest

from replay_helpers import decode_png, executive, hanoi_detour_library, replay_json

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    lib = hanoi_detour_library(tmp_path_factory.mktemp("replay"))
    executive("execute", "hanoi", library=lib, check=True)  # exec-000001, by the detour
    return lib


def test_every_step_restored_and_pictured(lib, tmp_path):
    out = tmp_path / "pictures"
    doc = replay_json(lib, "exec-000001", "--out", out)
    record = json.loads(executive("log", "exec-000001", "--json", library=lib, check=True).stdout)
    steps = record["steps"]
    assert len(steps) == 37 and doc["steps"] == 37  # 9 disk moves × 4 + done
    assert doc["matches"] is True
    assert len(doc["frames"]) == len(steps) + 1
    for frame in doc["frames"]:
        k = frame["frame"]
        want = steps[k - 1]["state_before"] if k <= len(steps) else steps[-1]["state_after"]
        assert frame["state"] == want
        assert frame["restored_matches"] and frame["differences"] == {}
        assert frame["pose_error"] is not None and frame["pose_error"] <= 1e-6
        pictures = {}
        for view in ("camera", "top"):
            path = out / frame["pictures"][view]
            image = decode_png(path)
            assert image.shape == (240, 320, 3)
            assert image.std() > 10, f"{path} is blank"
            pictures[view] = image
    # the pictures follow the world: the top view changes between the first frame and the end
    first = decode_png(out / doc["frames"][0]["pictures"]["top"])
    end = decode_png(out / doc["frames"][-1]["pictures"]["top"])
    assert np.abs(first.astype(int) - end.astype(int)).sum() > 0
    html = (out / "index.html").read_text()
    assert "frame-038-top.png" in html and "exec-000001" in html


def test_one_step_is_restored_alone(lib):
    doc = replay_json(lib, "exec-000001", "--step", 3)
    (frame,) = doc["frames"]
    assert frame["frame"] == 3 and frame["step"]["instruction"] == "move to middle peg"
    assert frame["state"]["right gripper"] == "blue disk" and frame["restored_matches"]


def test_a_record_that_no_longer_matches_is_reported(lib, tmp_path):
    """The check can fail: a stored pose moved by 1 cm is found (exit 4, the step named)."""
    copy = tmp_path / "lib"
    import shutil
    shutil.copytree(lib, copy)
    db = next(copy.glob("*.sqlite*"))
    with sqlite3.connect(db) as conn:
        seq, data = conn.execute("SELECT seq, data FROM events WHERE record_id = 'exec-000001' AND kind = 'pose'"
                                 " AND json_extract(data, '$.after_step') = 9").fetchone()
        body = json.loads(data)
        body["objects"]["blue disk"][0] += 0.01
        conn.execute("UPDATE events SET data = ? WHERE record_id = 'exec-000001' AND seq = ?", (json.dumps(body), seq))
    proc = executive("replay", "exec-000001", library=copy)
    assert proc.returncode == 4
    assert "DIFFERS" in proc.stdout and "37/38" in proc.stdout
    doc = replay_json(copy, "exec-000001")
    bad = [f["frame"] for f in doc["frames"] if not f["restored_matches"]]
    assert bad == [11] and doc["frames"][10]["pose_error"] == pytest.approx(0.01, abs=1e-6)


def test_records_without_poses_replay_on_their_states(lib, tmp_path):
    """Backward compatible: a library written before pose events (and without meta.initial) replays,
    checked on the States alone."""
    import shutil
    copy = tmp_path / "lib"
    shutil.copytree(lib, copy)
    db = next(copy.glob("*.sqlite*"))
    with sqlite3.connect(db) as conn:
        conn.execute("DELETE FROM events WHERE kind = 'pose'")
        conn.execute("UPDATE records SET meta = '{}'")
    doc = replay_json(copy, "demo-000001")
    assert doc["matches"] and len(doc["frames"]) == 38
    assert all(f["pose_error"] is None for f in doc["frames"])


def test_demonstration_replays_and_bad_ids_are_input_errors(lib):
    doc = replay_json(lib, "demo-000003")
    assert doc["matches"] and doc["kind"] == "demonstration" and len(doc["frames"]) == 30
    proc = executive("replay", "exec-999999", library=lib)
    assert proc.returncode == 2 and "exec-000001" in proc.stderr  # names the valid ids
    proc = executive("replay", "exec-000001", "--step", 39, library=lib)
    assert proc.returncode == 2 and "1..37" in proc.stderr
