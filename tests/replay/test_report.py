"""Acceptance 3 of issue 14: `executive report` on a fresh library writes the HTML with every figure,
as valid PNG and SVG files, and the numbers in the HTML equal those the CLI reports.

Fresh: the report runs the product's Hanoi study itself (daemon over Zenoh, 20 demonstrations, 27 runs,
corrections, 27 runs). Its numbers are checked against what other commands say about the same library
(`library stats`, the study's own printed tallies). The risotto figures read a library recorded with the
studies' scripted instructor (`--from-library`).
"""

from __future__ import annotations

import html as htmllib
import json
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from replay_helpers import executive
from test_show_pictures import check_png

pytestmark = [pytest.mark.slow, pytest.mark.daemon]


def cells(page: str, section: str) -> list[list[str]]:
    """The table rows (cell texts) of one section of the report page."""
    m = re.search(rf"<section id='{section}'.*?</section>", page, re.S)
    assert m, f"no section {section}"
    return [[htmllib.unescape(c) for c in re.findall(r"<td>(.*?)</td>", row)]
            for row in re.findall(r"<tr>(.*?)</tr>", m.group(0)) if "<td>" in row]


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "report"
    proc = executive("report", "--out", out, timeout=1500)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out, proc


def test_every_figure_written_and_valid(fresh):
    out, _ = fresh
    for key in ("fig_4_3", "fig_6_4", "fig_6_5", "corrections", "timings"):
        w, h = check_png(out / f"{key}.png")
        assert w > 300 and h > 200
        root = ET.parse(out / f"{key}.svg").getroot()
        assert root.tag.endswith("svg")
    page = (out / "index.html").read_text()
    for key in ("fig_4_3", "fig_6_4", "fig_6_5", "corrections", "timings"):
        assert f"src='{key}.png'" in page
    # the seed's numbers beside ours; the risotto figures say what is missing instead of inventing
    assert "11 of 27" in page and "31 instructors" in page and "21 corrections" in page
    assert re.search(r"<section id='fig_6_11' class='missing'>.*not in this library", page, re.S)


def test_numbers_equal_what_the_cli_reports(fresh):
    out, proc = fresh
    page = (out / "index.html").read_text()
    numbers = json.loads((out / "report.json").read_text())
    # Figure 4.3 = `executive library stats hanoi --json` on the same library
    stats = [json.loads(line) for line in executive("library", "stats", "hanoi", "--json", library=out / "library",
                                                   check=True).stdout.splitlines()]
    assert numbers["fig_4_3"]["hanoi"] == stats
    rows = cells(page, "fig_4_3")
    assert [[int(r[0]), int(r[1]), int(r[2]), int(r[3])] for r in rows] == \
        [[s["length"], s["instances"], s["series"], s["recurring"]] for s in stats]
    # Figure 6.4 = the study's own tallies, printed while it ran the 27 + 27 runs over Zenoh
    first = re.search(r"first pass: (\d+)/27 solved, (\d+) ambiguous, (\d+) unknown", proc.stderr)
    second = re.search(r"second pass: (\d+)/27 solved", proc.stderr)
    before, after = cells(page, "fig_6_4")[:2]
    assert before == ["before", *first.groups()]
    assert after[:2] == ["after", second.group(1)]
    assert numbers["fig_6_4"]["counts_before"].get("solved") == int(first.group(1)) == 11  # the seed's 11
    assert numbers["fig_6_4"]["before"]["LLM"] == "ambiguous"
    # corrections per run = the corrections the study says it gave
    given = int(re.search(r"(\d+) corrections given over Zenoh", proc.stderr).group(1))
    (row,) = cells(page, "corrections")
    assert row[0] == "hanoi" and int(row[2]) == given == sum(r["corrections"] for r in numbers["corrections"]["hanoi"])
    # the CLI's own summary lines say the same
    assert f"before repair: {first.group(1)} solved, {first.group(2)} ambiguous, {first.group(3)} unknown" in proc.stdout
    # Figure 6.5 = `executive show hanoi --format json`
    shown = json.loads(executive("show", "hanoi", "--format", "json", library=out / "library", check=True).stdout)
    decision = shown["diagrams"]["hanoi"]["decision"]
    assert numbers["fig_6_5"]["decision_parents"] == decision["parents"]
    assert numbers["fig_6_5"]["options"] == decision["options"]
    (row,) = cells(page, "fig_6_5")
    assert row[0] == ", ".join(decision["parents"]) and int(row[1]) == len(decision["options"])


def test_a_used_folder_is_refused(fresh):
    out, _ = fresh
    proc = executive("report", "--out", out)
    assert proc.returncode == 2 and "--from-library" in proc.stderr


@pytest.mark.browser
def test_risotto_figures_from_a_studies_library(tmp_path):
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    from studies.risotto_instructors import instructors, script_lines

    script = tmp_path / "risotto.jsonl"
    script.write_text("\n".join(script_lines(2)) + "\n")
    lib = tmp_path / "lib"
    executive("demonstrate", "risotto", "--script", script, library=lib, check=True)
    learned = json.loads(executive("learn", "risotto", "--json", library=lib, check=True).stdout)
    out = tmp_path / "report"
    proc = executive("report", "--out", out, "--from-library", lib)
    assert proc.returncode == 0, proc.stderr
    for key in ("fig_4_3", "fig_6_11", "fig_6_12"):
        check_png(out / f"{key}.png")
        ET.parse(out / f"{key}.svg")
    numbers = json.loads((out / "report.json").read_text())
    firsts = [steps[:12] for _who, steps in instructors(2)]
    assert numbers["fig_6_11"]["instructors"] == 2
    assert [s["instructions"] for s in numbers["fig_6_11"]["sequences"]] == firsts
    assert sorted(numbers["fig_6_12"]["subtasks"]) == sorted(learned["subtasks"])
    page = (out / "index.html").read_text()
    (row,) = cells(page, "fig_6_12")[:1] if len(learned["subtasks"]) == 1 else [cells(page, "fig_6_12")[0]]
    assert row[0] in learned["subtasks"]


def test_daemon_recorded_runs_replay_exactly(fresh):
    """Acceptance 1 on records the daemon wrote over Zenoh (the fresh report's study), corrected runs too."""
    from replay_helpers import replay_json

    out, _ = fresh
    numbers = json.loads((out / "report.json").read_text())
    runs = numbers["corrections"]["hanoi"]
    corrected = next(r["id"] for r in runs if r["corrections"] >= 2)
    for rid in ("demo-000007", runs[0]["id"], corrected, runs[-1]["id"]):  # the detour demo, first, corrected, last
        doc = replay_json(out / "library", rid)
        assert doc["matches"], (rid, [f for f in doc["frames"] if not f["restored_matches"]])
        assert all(f["pose_error"] is not None and f["pose_error"] <= 1e-6 for f in doc["frames"]), rid
