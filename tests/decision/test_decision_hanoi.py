"""Acceptance 2: the Towers of Hanoi results of seed section 6.1.4 at the level of disk moves."""

import pytest

from executive.decision import learn
from studies import hanoi as h

SEEN = set(h.OPTIMAL_PATH) | {"LLM", "LRM", "LRL", "LML"}


@pytest.fixture(scope="module")
def diagram():
    return learn(h.study_rows())


def test_study_has_twenty_demonstrations_and_llm_is_the_only_conflict():
    demos = h.study_demonstrations()
    assert len(demos) == 20
    assert sum(1 for d in demos if [h.code_from_state(s) for s, _ in d] == list(h.OPTIMAL_PATH)) == 18
    assert all(d[-1] == (h.state_from_code("RRR"), "done") for d in demos)
    by_state: dict[str, set[str]] = {}
    counts: dict[tuple[str, str], int] = {}
    for state, option in h.study_rows():
        c = h.code_from_state(state)
        by_state.setdefault(c, set()).add(option)
        counts[(c, option)] = counts.get((c, option), 0) + 1
    assert set(by_state) == SEEN
    tied = [c for c, opts in by_state.items()
            if len(opts) > 1 and len({counts[(c, o)] for o in opts}) == 1]
    assert tied == ["LLM"]


def test_hanoi_rules():
    s = h.state_from_code("LLL")
    assert h.legal_moves(s) == ["move blue disk to middle peg", "move blue disk to right peg"]
    assert h.code_from_state(h.apply_move(s, "move blue disk to right peg")) == "LLR"
    with pytest.raises(ValueError, match="not legal"):
        h.apply_move(s, "move red disk to right peg")
    assert h.shortest_path("LLL") == list(h.OPTIMAL_PATH)


@pytest.mark.parametrize("start", h.OPTIMAL_PATH)
def test_solves_from_every_optimal_path_state(diagram, start):
    outcome, path = h.solve_with(diagram, start)
    assert outcome == "solved"
    assert path == list(h.OPTIMAL_PATH[h.OPTIMAL_PATH.index(start):])


@pytest.mark.parametrize("start", ["LRM", "LRL", "LML"])
def test_solves_from_the_alternative_states(diagram, start):
    assert h.solve_with(diagram, start)[0] == "solved"


def test_llm_is_ambiguous_between_both_demonstrated_moves(diagram):
    d = diagram.decide(h.state_from_code("LLM"))
    assert d.kind == "ambiguous" and d.option is None
    assert sorted(d.options) == ["move blue disk to left peg", "move green disk to right peg"]


@pytest.mark.parametrize("start", sorted(set(h.ALL_CODES) - SEEN))
def test_unseen_states_are_unknown_before_any_move(diagram, start):
    outcome, path = h.solve_with(diagram, start)
    assert (outcome, path) == ("unknown_state", [start])


def test_one_demonstration_from_each_bad_state_solves_all_27(diagram):
    bad = [c for c in h.ALL_CODES if h.solve_with(diagram, c)[0] != "solved"]
    assert len(bad) == 27 - 11
    d = diagram
    for code in bad:
        for state, option in h.demonstration(h.shortest_path(code)):
            d = d.update(state, option)
    assert {c: h.solve_with(d, c)[0] for c in h.ALL_CODES} == {c: "solved" for c in h.ALL_CODES}
