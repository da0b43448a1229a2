"""Acceptance 7 and the export formats: JSON is canonical, dot and BIFXML are readable."""

import json

import pytest
from decision_helpers import fetch_rows, load_pyagrum_id, pyagrum_solve, random_diagram

from executive.decision import InfluenceDiagram, learn
from studies import hanoi as h


@pytest.mark.parametrize("rows", [h.study_rows(), fetch_rows(2)], ids=["hanoi", "fetch"])
def test_save_load_save_is_byte_identical_and_decides_the_same(rows):
    d = learn(rows)
    text = d.to_json()
    loaded = InfluenceDiagram.from_json(text)
    assert loaded.to_json() == text
    for state, _ in rows:
        assert loaded.decide(state) == d.decide(state)


def test_json_keeps_value_types_apart():
    rows = [({"x": True}, "a"), ({"x": 1}, "b"), ({"x": "1"}, "c")]
    d = learn(rows)
    assert json.loads(d.to_json())["features"][0]["domain"] == [True, 1, "1"]
    loaded = InfluenceDiagram.from_json(d.to_json())
    assert [loaded.decide({"x": v}).option for v in (True, 1, "1")] == ["a", "b", "c"]


def test_json_errors_name_the_problem():
    with pytest.raises(ValueError, match="format"):
        InfluenceDiagram.from_json('{"format": "something else"}')
    with pytest.raises(ValueError, match="malformed"):
        InfluenceDiagram.from_json("{not json")


def test_a_learned_diagram_exported_to_bifxml_gives_pyagrum_the_same_meu():
    d = learn(h.study_rows())
    pid = load_pyagrum_id(d)
    for state, _ in h.study_rows()[:20]:
        meu, _, utils = pyagrum_solve(pid, state)
        ours = d.decide(state)
        assert max(ours.utilities.values()) == pytest.approx(meu, abs=1e-9)
        assert ours.utilities == pytest.approx(utils, abs=1e-9)


def test_dot_lists_nodes_and_arcs():
    dot = learn(fetch_rows(2)).to_dot()
    assert dot.startswith("digraph")
    assert '"Feature" -> "action";' in dot and '"action" -> "value";' in dot
    assert '"Gripper State" -> "action"' not in dot
    assert random_diagram(2).to_dot().count("->") > 0


def test_the_bayes_network_view_merges_decision_and_value_into_one_sink():
    """Figure 3.3: learning sees the decision+value pair as one chance node with the utilities."""
    d = learn(fetch_rows(2))
    bn = d.to_bn()
    assert "value" not in bn and bn.nodes["action"]["kind"] == "merged"
    assert bn.out_degree("action") == 0
    assert set(bn.predecessors("action")) == set(d.decision_parents)
    assert (bn.nodes["action"]["cpt"] == d.cpt("action")).all()
