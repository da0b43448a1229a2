"""Acceptance 6: Algorithm 4.2 ranks the diagram a live demonstration follows first."""

from decision_helpers import fetch_rows

from executive.decision import Matcher, learn
from studies import hanoi as h


def _box_sorting_rows():
    rows = []
    for color, bin_ in (("red", "bin A"), ("blue", "bin B"), ("green", "bin A")):
        rows += [
            ({"box": color, "right gripper": "empty", "robot": "at table"}, "pick up box"),
            ({"box": color, "right gripper": "box", "robot": "at table"}, f"move to {bin_}"),
            ({"box": color, "right gripper": "box", "robot": f"at {bin_}"}, f"put box in {bin_}"),
            ({"box": "none", "right gripper": "empty", "robot": f"at {bin_}"}, "done"),
        ]
    return rows * 2


def _library():
    return {"fetch": learn(fetch_rows(3)), "hanoi": learn(h.study_rows()), "box sorting": learn(_box_sorting_rows())}


def test_a_hanoi_demonstration_ranks_hanoi_first_within_three_instructions():
    m = Matcher(_library())
    for state, option in h.demonstration(h.OPTIMAL_PATH)[:3]:
        m.observe(state, option)
    assert m.ranking()[0][0] == "hanoi"


def test_a_box_sorting_demonstration_ranks_box_sorting_first():
    m = Matcher(_library())
    for state, option in _box_sorting_rows()[4:7]:
        m.observe(state, option)
    ranking = m.ranking()
    assert ranking[0][0] == "box sorting"
    assert abs(sum(p for _, p in ranking) - 1.0) < 1e-12


def test_a_fetch_demonstration_ranks_fetch_first_and_reset_forgets():
    m = Matcher(_library())
    for state, option in fetch_rows(1)[:3]:
        m.observe(state, option)
    assert m.ranking()[0][0] == "fetch"
    m.reset()
    assert [p for _, p in m.ranking()] == [1 / 3] * 3
