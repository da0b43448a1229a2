"""Learning options: BDeu, declared temporal order, max_parents, determinism."""

import math

import pytest
from decision_helpers import fetch_rows

from executive.decision import learn
from executive.decision.scores import bdeu
from studies import hanoi as h


def test_bdeu_learns_policies_that_reproduce_the_demonstrations():
    for state, option in fetch_rows(1):
        assert learn(fetch_rows(2), score="bdeu").decide(state).option == option
    d = learn(h.study_rows(), score="bdeu", prior=1.0)
    assert d.decision_parents == learn(h.study_rows()).decision_parents
    assert h.solve_with(d, "LLL")[0] == "solved"
    assert d.decide(h.state_from_code("LLM")).kind == "ambiguous"


def test_bdeu_of_a_tiny_table_by_hand():
    import numpy as np
    counts = np.array([[2.0, 0.0], [1.0, 1.0]])  # q=2, r=2, ess=2: alpha_j=1, alpha_jk=0.5
    by_hand = (math.lgamma(1) - math.lgamma(3) + math.lgamma(2.5) - math.lgamma(0.5)
               + math.lgamma(1) - math.lgamma(3) + 2 * (math.lgamma(1.5) - math.lgamma(0.5)))
    assert bdeu(counts, 2.0) == pytest.approx(by_hand, abs=1e-12)


def test_declared_order_keeps_arcs_forward():
    d = learn(fetch_rows(3), order=["Gripper State", "Feature", "Graspable"])
    assert d.parents("Feature") == ("Gripper State",) and d.parents("Gripper State") == ()
    with pytest.raises(ValueError, match="order"):
        learn(fetch_rows(1), order=["Feature"])


def test_max_parents_bounds_the_decision():
    d = learn(h.study_rows(), max_parents=2)
    assert len(d.decision_parents) == 2


def test_learning_is_deterministic():
    assert learn(h.study_rows()).to_json() == learn(h.study_rows()).to_json()
    with pytest.raises(ValueError, match="score"):
        learn(fetch_rows(1), score="aic")
