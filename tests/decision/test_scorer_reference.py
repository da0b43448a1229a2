"""The optimised structure search against straightforward references on generated data.

Every fast path (sparse grouped counts, one-bincount batches of families, the level-by-level
subset scan with its reproduction check, hill climbing's delta matrix with incremental
reachability, the encoder's merging of equal rows) is compared with a version written the
obvious way: Python dictionaries of counts, a full enumeration, a hill climb that rescores every
operation. Hypothesis draws the data sets (domain sizes 1-6, so both the small mixed-radix codes
and the dense renumbering are used; weights; options from 1 to 60, so both ways of comparing
tied-best option sets are used).
"""

from __future__ import annotations

import math
from collections import defaultdict
from itertools import combinations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from executive.decision import learn
from executive.decision.data import TIE, encode
from executive.decision.scores import FamilyScorer, _mask_keys
from executive.decision.structure import Reproduction, decision_parents, hill_climb

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def datasets(draw, max_features=6, max_options=5):
    nf = draw(st.integers(1, max_features))
    sizes = [draw(st.integers(1, 6)) for _ in range(nf)]
    n_opt = draw(st.integers(1, max_options))
    n = draw(st.integers(1, 120))
    seed = draw(st.integers(0, 2**31 - 1))
    weighted = draw(st.booleans())
    rng = np.random.default_rng(seed)
    X = np.column_stack([rng.integers(0, s, size=n) for s in sizes] + [rng.integers(0, n_opt, size=n)])
    if draw(st.booleans()):  # a chain: each feature mostly copies the previous one (arcs, cycles to avoid)
        for i in range(1, nf):
            copy = rng.random(n) < 0.85
            X[copy, i] = X[copy, i - 1] % sizes[i]
    # make the option depend on the first features sometimes, so parent sets matter
    if nf >= 2 and draw(st.booleans()):
        X[:, -1] = (X[:, 0] + 2 * X[:, 1] + (rng.random(n) < 0.2)) % n_opt
    w = rng.integers(1, 4, size=n).astype(float) if weighted else np.ones(n)
    return X.astype(np.int64), w, np.array(sizes + [n_opt], dtype=np.int64)


def ref_score(X, w, sizes, child, parents):
    """BIC (natural log) of child | parents from dictionaries of counts; the penalty counts every
    parent configuration, seen or not."""
    nj, njk = defaultdict(float), defaultdict(float)
    for row, wt in zip(X.tolist(), w.tolist()):
        cfg = tuple(row[p] for p in parents)
        nj[cfg] += wt
        njk[cfg, row[child]] += wt
    ll = sum(c * math.log(c / nj[cfg]) for (cfg, _), c in njk.items())
    q = math.prod(int(sizes[p]) for p in parents)
    return ll - 0.5 * math.log(float(w.sum())) * (int(sizes[child]) - 1) * q


def ref_inconsistency(X, w, sizes, parents):
    """Demonstrated weight at states whose tied-best options differ from those of their group
    of states equal on `parents` (the reproduction constraint, written out)."""
    k = int(sizes[-1])
    per_state = defaultdict(lambda: np.zeros(k))
    for row, wt in zip(X.tolist(), w.tolist()):
        per_state[tuple(row[:-1])][row[-1]] += wt
    group = defaultdict(lambda: np.zeros(k))
    for s, c in per_state.items():
        group[tuple(s[p] for p in parents)] += c

    def best(c):
        p = c / c.sum()
        return tuple(p >= p.max() - TIE)

    return sum(c.sum() for s, c in per_state.items() if best(c) != best(group[tuple(s[p] for p in parents)]))


def ref_decision_parents(X, w, sizes, k, reproduce):
    nf = len(sizes) - 1
    best, best_key = (), None
    for size in range(min(k, nf) + 1):
        for ps in combinations(range(nf), size):
            key = (round(ref_inconsistency(X, w, sizes, ps), 9) if reproduce else 0.0,
                   -ref_score(X, w, sizes, nf, ps))
            if best_key is None or key[0] < best_key[0] or (key[0] == best_key[0] and key[1] < best_key[1] - TIE):
                best, best_key = ps, key
    return best


def ref_hill_climb(X, w, sizes, nodes, max_parents):
    """Greedy hill climbing rescoring every operation every step: pairs (i, j) in node order,
    for each delete i -> j, reverse it, add it; the first operation within tolerance of the best
    gain wins, and only a gain above the tie threshold is taken."""
    n = len(nodes)
    parents = {j: set() for j in range(n)}

    def score(j, ps):
        return ref_score(X, w, sizes, nodes[j], sorted(nodes[p] for p in ps))

    def acyclic(par):
        seen, stack = set(), set()

        def visit(v):
            if v in stack:
                return False
            if v in seen:
                return True
            stack.add(v)
            ok = all(visit(p) for p in par[v])
            stack.discard(v)
            seen.add(v)
            return ok

        return all(visit(v) for v in range(n))

    tol = lambda v: TIE * max(1.0, abs(v))  # noqa: E731
    while True:
        moves = []
        for i in range(n):
            for j in range(n):
                if i == j:
                    continue
                if i in parents[j]:
                    new = dict(parents)
                    new[j] = parents[j] - {i}
                    moves.append((score(j, new[j]) - score(j, parents[j]), new))
                    new = dict(parents)
                    new[j] = parents[j] - {i}
                    new[i] = parents[i] | {j}
                    if len(new[i]) <= max_parents and acyclic(new):
                        moves.append((score(j, new[j]) - score(j, parents[j]) + score(i, new[i]) - score(i, parents[i]), new))
                    else:
                        moves.append((-math.inf, None))
                else:
                    moves.append((-math.inf, None))
                    moves.append((-math.inf, None))
                    new = dict(parents)
                    new[j] = parents[j] | {i}
                    if j not in parents[i] and len(new[j]) <= max_parents and acyclic(new):
                        moves.append((score(j, new[j]) - score(j, parents[j]), new))
                    else:
                        moves.append((-math.inf, None))
        m = max(g for g, _ in moves)
        if not m > TIE + tol(TIE):
            break
        parents = next(new for g, new in moves if g >= m - tol(m))
    return {nodes[j]: tuple(sorted(nodes[p] for p in parents[j])) for j in range(n)}


@SETTINGS
@given(datasets())
def test_every_family_score_equals_the_dictionary_count(data):
    X, w, sizes = data
    scorer = FamilyScorer(X, w, sizes)
    nv = len(sizes)
    for child in range(nv):
        others = [v for v in range(nv) if v != child]
        for size in range(min(3, len(others)) + 1):
            for ps in combinations(others, size):
                assert scorer(child, ps) == pytest.approx(ref_score(X, w, sizes, child, ps), rel=1e-9, abs=1e-8)
    fresh = FamilyScorer(X, w, sizes)  # the batched paths, on an empty cache
    fresh.prefill_pairs(range(nv))
    for j in range(nv):
        for i in range(nv):
            if i != j:
                assert fresh(j, (i,)) == pytest.approx(ref_score(X, w, sizes, j, (i,)), rel=1e-9, abs=1e-8)
    if nv >= 3:
        got = FamilyScorer(X, w, sizes).extension_scores(0, [1], list(range(2, nv)))
        want = [ref_score(X, w, sizes, 0, (1, c)) for c in range(2, nv)]
        assert got == pytest.approx(want, rel=1e-9, abs=1e-8)


@SETTINGS
@given(datasets(), st.integers(0, 4))
def test_subset_scan_scores_and_reproduction_check_equal_the_references(data, k):
    X, w, sizes = data
    nf = len(sizes) - 1
    scorer = FamilyScorer(X, w, sizes)
    repro = Reproduction(X, w, sizes)
    want_sets = [ps for size in range(min(k, nf) + 1) for ps in combinations(range(nf), size)]
    want_scores = [ref_score(X, w, sizes, nf, ps) for ps in want_sets]
    want_bad = [ref_inconsistency(X, w, sizes, ps) for ps in want_sets]
    for dense in (scorer.scan_dense, 0):  # mixed-radix group numbers, then always renumbered densely
        scorer.scan_dense = dense
        sets, scores, bad = scorer.subset_scan(nf, range(nf), k, repro.rows_best(scorer))
        assert sets == want_sets
        assert scores.tolist() == pytest.approx(want_scores, rel=1e-9, abs=1e-8)
        assert bad.tolist() == pytest.approx(want_bad, abs=1e-9)
    for reproduce in (True, False):
        got = decision_parents(FamilyScorer(X, w, sizes), range(nf), nf, max_parents=k, reproduce=reproduce,
                               repro=Reproduction(X, w, sizes))
        assert got == ref_decision_parents(X, w, sizes, k, reproduce)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(datasets(max_features=5), st.integers(1, 3))
def test_hill_climbing_equals_rescoring_every_operation(data, max_parents):
    X, w, sizes = data
    nodes = list(range(len(sizes)))  # the decision column too: one more node
    got = hill_climb(FamilyScorer(X, w, sizes), nodes, max_parents=max_parents)
    assert got == ref_hill_climb(X, w, sizes, nodes, max_parents)


@given(st.integers(1, 140), st.integers(0, 2**31 - 1))
@settings(max_examples=30, deadline=None)
def test_mask_keys_are_equal_exactly_when_the_rows_are(r, seed):
    rng = np.random.default_rng(seed)
    base = rng.random((6, r)) < 0.5
    masks = np.concatenate([base, base[::2]])  # some rows repeated, the rest (almost surely) distinct
    masks[-1, -1] = not masks[-1, -1]  # differs from base[4] in the last column only
    keys = _mask_keys(masks)
    for a in range(len(masks)):
        for b in range(len(masks)):
            assert (keys[a] == keys[b]).all() == (masks[a] == masks[b]).all()


VALUES = st.sampled_from([True, False, 0, 1, 2, "a", "b", "1", None])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.lists(VALUES, min_size=3, max_size=3), st.sampled_from(["x", "y"])),
                min_size=1, max_size=40))
def test_encoding_merged_rows_keeps_every_value_and_its_type(rows):
    data = [({f"f{i}": v for i, v in enumerate(vals)}, o) for vals, o in rows * 2]  # repeats: rows merge
    enc = encode(data)
    for r, (state, option) in enumerate(data):
        assert enc.options[enc.X[r, -1]] == option
        for i, f in enumerate(enc.features):
            code = int(enc.X[r, i])
            if state[f] is None:
                assert code == -1
            else:
                got = enc.domains[i][code]
                assert got == state[f] and type(got) is type(state[f])


def test_learned_structures_do_not_depend_on_the_fast_paths():
    """One end-to-end case with the reproduction constraint: learn() equals the references."""
    rng = np.random.default_rng(7)
    rows = []
    for _ in range(300):
        s = {f"f{i}": f"v{int(rng.integers(0, 3))}" for i in range(5)}
        rows.append((s, f"o{(int(s['f0'][1]) + int(s['f3'][1])) % 3}" if rng.random() < 0.9 else "o0"))
    d = learn(rows, max_parents=3)
    enc = encode(rows)
    want = ref_decision_parents(enc.X, enc.w, enc.sizes, 3, True)
    assert d.decision_parents == tuple(enc.features[p] for p in want)
    chance = ref_hill_climb(enc.X, enc.w, enc.sizes, list(range(5)), 3)
    assert {f: d.parents(f) for f in d.features} == {
        enc.features[j]: tuple(enc.features[p] for p in ps) for j, ps in chance.items()}
