"""Acceptance 3 and 4: cross-checks against pyAgrum (scores, MEU, structure, EM)."""

import math

import numpy as np
import pandas as pd
import pyagrum as gum
import pytest
from decision_helpers import load_pyagrum_id, pyagrum_solve, random_diagram

from executive.decision import fit, learn, structure_score
from executive.decision.data import encode
from executive.decision.scores import FamilyScorer


def _rows(seed, n, n_features=6, **kw):
    src = random_diagram(seed, n_features=n_features, **kw)
    return src, [(s, o) for s, o in src.sample(n, seed=seed)]


def _frame(rows, missing="?"):
    return pd.DataFrame([{k: (missing if v is None else str(v)) for k, v in dict(s, action=o).items()}
                         for s, o in rows])


@pytest.mark.parametrize("seed", range(4))
def test_every_local_bic_equals_pyagrum_in_log2(seed):
    _, rows = _rows(seed, 500)
    enc = encode(rows)
    scorer = FamilyScorer(enc.X, enc.w, enc.sizes, "bic")
    learner = gum.BNLearner(_frame(rows))
    learner.useScoreBIC()
    learner.useNoPrior()
    names = list(enc.features) + ["action"]
    rng = np.random.default_rng(seed)
    for child in range(len(names)):
        others = [i for i in range(len(names)) if i != child]
        for k in range(3):
            ps = sorted(rng.choice(others, size=k, replace=False).tolist())
            ours = scorer(child, ps) / math.log(2)
            theirs = learner.score(names[child], [names[p] for p in ps])
            assert ours == pytest.approx(theirs, abs=1e-6, rel=1e-9)


@pytest.mark.parametrize("seed", range(6))
def test_meu_decision_and_expected_utilities_match_pyagrum(seed):
    d = random_diagram(seed, n_features=5, unseen=0.0)
    rng = np.random.default_rng(100 + seed)
    informed = load_pyagrum_id(d, informational=True)
    uninformed = load_pyagrum_id(d, informational=False)
    for trial in range(6):
        full = {f: d.domains[f][int(rng.integers(len(d.domains[f])))] for f in d.features}
        if trial % 3 == 0:
            evidence, pid = full, informed  # every parent observed: the seed's picture
        elif trial % 3 == 1:
            drop = d.decision_parents[int(rng.integers(len(d.decision_parents)))]
            evidence, pid = {k: v for k, v in full.items() if k != drop}, uninformed
        else:
            keep = [f for f in d.features if rng.random() < 0.4]
            evidence, pid = {k: full[k] for k in keep}, uninformed
        meu, best, utils = pyagrum_solve(pid, evidence)
        ours = d.decide(evidence)
        assert ours.kind == "choice"
        assert ours.option == best
        assert max(ours.utilities.values()) == pytest.approx(meu, abs=1e-9)
        for option, u in utils.items():
            assert ours.utilities[option] == pytest.approx(u, abs=1e-9)


def test_exported_bifxml_loads_in_pyagrum_with_the_same_structure():
    d = random_diagram(11)
    pid = load_pyagrum_id(d)
    assert pid.decisionNodeSize() == 1 and pid.utilityNodeSize() == 1
    assert set(pid.names()) == set(d.features) | {"action", "value"}
    for f in d.features:
        assert {pid.variable(p).name() for p in pid.parents(f)} == set(d.parents(f))
    assert {pid.variable(p).name() for p in pid.parents("action")} == set(d.decision_parents)


@pytest.mark.parametrize("seed", range(4))
def test_learned_bic_at_least_pyagrum_greedy_hill_climbing(seed):
    src, rows = _rows(seed, 2000, n_features=8, max_parents=3)
    ours = learn(rows, reproduce=False, max_parents=3)
    learner = gum.BNLearner(_frame(rows))
    learner.useScoreBIC()
    learner.useNoPrior()
    learner.useGreedyHillClimbing()
    learner.setMaxIndegree(3)
    for f in src.features:
        learner.addForbiddenArc("action", f)  # the merged decision node has no children
    bn = learner.learnBN()
    pp = {bn.variable(n).name(): [bn.variable(p).name() for p in bn.parents(n)] for n in bn.nodes()}
    theirs = structure_score(rows, {f: pp[f] for f in src.features}, pp["action"])
    mine = structure_score(rows, {f: ours.parents(f) for f in ours.features}, ours.decision_parents)
    assert mine >= theirs - 1e-6


def _missing(rows, rate, seed):
    rng = np.random.default_rng(seed)
    return [({k: (None if rng.random() < rate else v) for k, v in s.items()}, o) for s, o in rows]


def _tv(a, b):
    return float(0.5 * np.abs(a - b).sum(axis=-1).max())


def test_em_with_ten_percent_missing_is_within_tv_005_of_complete_data():
    src, rows = _rows(3, 5000, n_features=5, max_parents=2)
    complete = learn(rows, reproduce=False)
    partial = learn(_missing(rows, 0.10, 7), reproduce=False)
    assert {f: partial.parents(f) for f in partial.features} == {f: complete.parents(f) for f in complete.features}
    assert partial.decision_parents == complete.decision_parents
    for f in complete.features:
        assert _tv(partial.cpt(f), complete.cpt(f)) < 0.05
    assert _tv(partial.cpt("action"), complete.cpt("action")) < 0.05


def test_em_agrees_with_pyagrum_em_on_a_fixed_structure():
    src, rows = _rows(5, 800, n_features=4, max_parents=2, n_dparents=1)
    rows = _missing(rows, 0.10, 3)
    parents = {f: src.parents(f) for f in src.features}
    ours = fit(rows, parents=parents, decision_parents=src.decision_parents, prior=1.0)
    bn = gum.BayesNet()
    for f in src.features:
        bn.add(gum.LabelizedVariable(f, "", list(ours.domains[f])))
    bn.add(gum.LabelizedVariable("action", "", list(ours.options)))
    for f in src.features:
        for p in src.parents(f):
            bn.addArc(p, f)
    for p in src.decision_parents:
        bn.addArc(p, "action")
    learner = gum.BNLearner(_frame(rows), bn, ["?"])
    learner.useEM(1e-10)
    learner.useSmoothingPrior(1.0)
    theirs = learner.learnParameters(bn.dag())
    for node in list(src.features):
        t = theirs.cpt(node)
        axes = list(reversed(t.names))  # toarray() reverses the order of names
        want = list(src.parents(node)) + [node]
        arr = np.transpose(t.toarray(), [axes.index(x) for x in want])
        assert np.abs(arr - ours.cpt(node)).max() < 1e-6
