"""Acceptance 5: an on-line correction (Algorithm 4.1) changes one decision and no other."""


from decision_helpers import fetch_rows

from executive.decision import learn
from studies import hanoi as h


def _decisions(d, states):
    return {h.code_from_state(s): (d.decide(s).kind, tuple(d.decide(s).options)) for s in states}


def test_correction_changes_the_decision_there_and_nowhere_else():
    d = learn(h.study_rows())
    states = {h.code_from_state(s): s for s, _ in h.study_rows()}
    before = _decisions(d, states.values())
    # LLL was demonstrated 19 times one way; one correction flips it within one call
    new = d.update(states["LLL"], "move blue disk to middle peg", wrong_option="move blue disk to right peg")
    assert new.decide(states["LLL"]).option == "move blue disk to middle peg"
    after = _decisions(new, states.values())
    assert {c: v for c, v in after.items() if c != "LLL"} == {c: v for c, v in before.items() if c != "LLL"}
    assert d.decide(states["LLL"]).option == "move blue disk to right peg"  # the old diagram is untouched


def test_correction_resolves_the_ambiguous_state():
    d = learn(h.study_rows())
    llm = h.state_from_code("LLM")
    new = d.update(llm, "move green disk to right peg")
    assert new.decide(llm).kind == "choice"
    assert h.solve_with(new, "LLM")[0] == "solved"


def test_correction_with_a_new_option_and_a_new_value_extends_the_diagram():
    d = learn(fetch_rows(2))
    state = {"Feature": "C", "Graspable": True, "Gripper State": "full"}
    assert d.decide(state).kind == "unknown_state"
    new = d.update(state, "put down")
    assert "put down" in new.options and "C" in new.domains["Feature"]
    assert new.decide(state).option == "put down"
    for s, o in fetch_rows(1):
        assert new.decide(s).option == o


def test_monte_carlo_update_is_seeded():
    d = learn(h.study_rows())
    s = h.state_from_code("LMR")
    a = d.update(s, "move blue disk to left peg", n_samples=2000, seed=4)
    b = d.update(s, "move blue disk to left peg", n_samples=2000, seed=4)
    assert a.to_json() == b.to_json()
    assert a.decide(s).option == "move blue disk to left peg"
