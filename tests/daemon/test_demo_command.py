"""`executive demo hanoi` through the real CLI (issue 15 item 10): it explains its state codes,
says its own wall time, and `--keep DIR` keeps the library it built (and refuses a used one)."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

from executive.session.hanoi_codes import ALL_CODES, CODE_LEGEND, DISKS, PEGS, state_from_code


def _executive(*args, timeout=900):
    env = {k: v for k, v in os.environ.items() if k != "EXECUTIVE_LIBRARY"}
    return subprocess.run([sys.executable, "-m", "executive", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=env)


def test_the_legend_says_what_the_codes_mean():
    """The legend's promise (letters in the order red, green, blue; L/M/R pegs) holds for every code."""
    assert [d.split()[0] for d in DISKS] == ["red", "green", "blue"]
    assert CODE_LEGEND.index("red") < CODE_LEGEND.index("green") < CODE_LEGEND.index("blue")
    assert "LLL = all disks on the left peg" in CODE_LEGEND
    for code in ALL_CODES:
        state = state_from_code(code)
        assert [state[d] for d in ("red disk", "green disk", "blue disk")] == [PEGS[c] for c in code]
    assert state_from_code("LMR") == {"red disk": "left peg", "green disk": "middle peg", "blue disk": "right peg"}


@pytest.mark.slow
@pytest.mark.daemon
def test_demo_explains_codes_times_itself_and_keeps_its_library(tmp_path):
    keep = tmp_path / "kept"
    proc = _executive("demo", "hanoi", "--keep", keep)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    out = proc.stdout
    assert CODE_LEGEND in out
    assert out.index(CODE_LEGEND) < out.index("learned diagram")  # explained before the first table
    assert "second pass: 27/27 solved" in out
    total = re.search(r"^wall time: .*teach 20 demonstrations [\d.]+ s.*; demo total ([\d.]+) s$", out, re.M)
    assert total, out[-1500:]
    assert 1.0 < float(total.group(1)) < 900  # its own measurement, generous bounds (no timing assert)
    assert f"library kept in {keep}" in out

    listed = _executive("--library", keep, "library", timeout=120)
    assert listed.returncode == 0, listed.stderr
    demos = [line for line in listed.stdout.splitlines() if line.startswith("demo-")]
    assert len(demos) == 20
    assert "exec-" in listed.stdout  # the autonomous runs were recorded too

    before = sorted((p.name, p.stat().st_size) for p in keep.iterdir())
    again = _executive("demo", "hanoi", "--keep", keep, timeout=120)
    assert again.returncode == 2
    assert "--keep" in again.stderr and "not empty" in again.stderr and "new or empty directory" in again.stderr
    assert sorted((p.name, p.stat().st_size) for p in keep.iterdir()) == before  # nothing half-applied


def test_demo_refuses_a_file_as_keep_dir(tmp_path):
    f = tmp_path / "a file"
    f.write_text("x")
    proc = _executive("demo", "hanoi", "--keep", f, timeout=120)
    assert proc.returncode == 2
    assert "is a file" in proc.stderr and "new or empty directory" in proc.stderr
    assert f.read_text() == "x"
