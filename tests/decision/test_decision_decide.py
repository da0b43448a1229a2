"""Decision rules: ties, unknown states, ignored keys, missing parents, weights, speed."""


import pytest
from decision_helpers import fetch_rows

from executive.decision import learn
from studies import hanoi as h


def test_extra_state_keys_are_ignored():
    d = learn(fetch_rows(2))
    s = {"Feature": "A", "Graspable": True, "Gripper State": "empty", "stove": "on", "robot": 3}
    assert d.decide(s).option == "pick up"


def test_unknown_value_of_a_parent_is_unknown_state_with_equal_utilities():
    d = learn(fetch_rows(2))
    dec = d.decide({"Feature": "kitchen", "Graspable": True})
    assert dec.kind == "unknown_state" and dec.option is None and dec.options == []
    assert len(set(dec.utilities.values())) == 1


def test_unseen_combination_of_seen_values_is_unknown_not_a_guess():
    rows = [({"a": 0, "b": 0}, "x"), ({"a": 1, "b": 1}, "y")] * 3
    assert learn(rows).decision_parents == ("a",)  # b adds nothing; ties go to the first feature
    both = learn(rows + [({"a": 0, "b": 1}, "z")] * 3)
    assert set(both.decision_parents) == {"a", "b"}
    assert both.decide({"a": 1, "b": 0}).kind == "unknown_state"


def test_missing_parent_marginalises_through_the_bn():
    d = learn(fetch_rows(2))
    # Feature is missing, but Gripper State = full says we are at B
    assert d.decide({"Graspable": True, "Gripper State": "full"}).option == "done"
    assert d.decide({"Graspable": True, "Gripper State": "empty", "Feature": None}).option == "pick up"


def test_weights_break_a_tie_between_instructors():
    rows = [({"s": "a"}, "left", 1.0), ({"s": "a"}, "right", 1.0)]
    assert learn(rows).decide({"s": "a"}).kind == "ambiguous"
    heavier = [({"s": "a"}, "left", 2.0), ({"s": "a"}, "right", 1.0)]
    assert learn(heavier).decide({"s": "a"}).option == "left"


def test_input_errors_say_what_is_wrong():
    with pytest.raises(ValueError, match="no rows"):
        learn([])
    with pytest.raises(TypeError, match="str, bool or int"):
        learn([({"x": 1.5}, "a")])
    with pytest.raises(ValueError, match="weight"):
        learn([({"x": 1}, "a", -1)])
    d = learn(fetch_rows(1))
    with pytest.raises(ValueError, match="missing"):
        d.update({"Graspable": True}, "done")



def test_sample_is_seeded_and_marks_unknown_states():
    d = learn(h.study_rows())
    a, b = d.sample(200, seed=3), d.sample(200, seed=3)
    assert a == b
    for state, option in a:
        assert (option is None) == (d.decide(state).kind == "unknown_state")
