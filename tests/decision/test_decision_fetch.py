"""Acceptance 1: Figure 4.2, the fetch task."""

from decision_helpers import fetch_rows

from executive.decision import learn

FIGURE_4_2_D = {
    ("A", False): "move to",
    ("A", True): "pick up",
    ("B", False): "move to",
    ("B", True): "done",
}


def test_decision_parents_are_feature_and_graspable():
    d = learn(fetch_rows(3))
    assert set(d.decision_parents) == {"Feature", "Graspable"}


def test_utility_table_equals_figure_4_2_d():
    d = learn(fetch_rows(3))
    table = d.table("action")
    assert set(table) == set(FIGURE_4_2_D)
    for config, best in FIGURE_4_2_D.items():
        assert table[config] == {o: (1.0 if o == best else 0.0) for o in ("done", "move to", "pick up")}


def test_gripper_state_depends_on_feature_as_in_figure_4_2_c():
    d = learn(fetch_rows(3), prior=0.0)
    assert d.parents("Gripper State") == ("Feature",)
    assert d.table("Gripper State") == {("A",): {"empty": 1.0, "full": 0.0}, ("B",): {"empty": 0.0, "full": 1.0}}


def test_a_single_demonstration_keeps_the_parent_plain_bic_drops():
    rows = fetch_rows(1)
    plain = learn(rows, reproduce=False)
    assert plain.decision_parents == ("Graspable",)  # the penalty outweighs four rows of evidence
    fixed = learn(rows)
    assert set(fixed.decision_parents) == {"Feature", "Graspable"}
    for state, option in rows:
        assert fixed.decide(state).option == option


def test_show_prints_structure_and_tables_like_figure_4_2_d():
    text = learn(fetch_rows(2), prior=0.0).show()
    assert "decision action | Feature, Graspable" in text
    lines = [" ".join(line.split()) for line in text.splitlines()]
    for row in ("A False move to 1.0", "A True pick up 1.0", "B False move to 1.0", "B True done 1.0",
                "A empty 1.0", "B full 1.0"):
        assert row in lines
