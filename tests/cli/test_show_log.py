"""Issue 15 items 3 and 9: `show` of a task or a subtask in every format prints one document, and
`log ID` reads every id `library` lists, diagram versions included."""

import json
import re
import xml.dom.minidom

import pytest

from cli_helpers import executive, json_lines

pytestmark = pytest.mark.slow


def test_show_a_subtask_on_its_own(taught):
    proc = executive("show", "fetch_put", library=taught)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("== fetch_put(A, B) ==\n")
    assert "Structure" in proc.stdout


def test_show_task_text_names_the_task_first(taught):
    titles = re.findall(r"^== (.*) ==", executive("show", "hanoi", library=taught, check=True).stdout, re.M)
    assert titles == ["hanoi", "fetch_put(A, B)"]


def test_show_dot_names_each_graph_task_first(taught):
    out = executive("show", "hanoi", "--format", "dot", library=taught, check=True).stdout
    assert re.findall(r"^digraph (\S+) \{", out, re.M) == ['"hanoi"', '"fetch_put"']


def test_show_json_is_one_document(taught):
    doc = json.loads(executive("show", "hanoi", "--format", "json", library=taught, check=True).stdout)
    assert doc["name"] == "hanoi" and isinstance(doc["version"], int)
    assert list(doc["diagrams"]) == ["hanoi", "fetch_put"]
    sub = json.loads(executive("show", "fetch_put", "--format", "json", library=taught, check=True).stdout)
    assert list(sub["diagrams"]) == ["fetch_put"]


def test_show_bifxml_is_one_file_with_named_networks(taught):
    out = executive("show", "hanoi", "--format", "bifxml", library=taught, check=True).stdout
    dom = xml.dom.minidom.parseString(out)
    names = [n.getElementsByTagName("NAME")[0].firstChild.data for n in dom.getElementsByTagName("NETWORK")]
    assert names == ["hanoi", "fetch_put"]


def test_show_unknown_name_lists_the_diagrams(taught):
    proc = executive("show", "hanio", library=taught)
    assert proc.returncode == 2 and "fetch_put" in proc.stderr and "hanoi" in proc.stderr


def test_log_reads_every_id_library_lists(taught):
    records = json_lines(executive("library", "--json", library=taught, check=True).stdout)
    kinds = {r["kind"] for r in records}
    assert {"demonstration", "diagram"} <= kinds
    for r in records:
        proc = executive("log", r["id"], library=taught)
        assert proc.returncode == 0, (r["id"], proc.stderr)
        assert proc.stdout.startswith(r["id"] + ":"), proc.stdout[:200]
    diag = next(r for r in records if r["kind"] == "diagram" and r["task"] == "fetch_put")
    doc = json.loads(executive("log", diag["id"], "--json", library=taught, check=True).stdout)
    assert doc["task"] == "fetch_put" and doc["document"]["name"] == "fetch_put"


def test_log_unknown_diagram_id_names_the_valid_ones(taught):
    proc = executive("log", "diag-hanoi-v999", library=taught)
    assert proc.returncode == 2 and "diag-hanoi-v1" in proc.stderr
