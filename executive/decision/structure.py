"""Structure search over the converted BN (Algorithm 3.1).

The merged decision+value node has no children, so it is a sink: choosing its parents never
creates a cycle and is independent of the arcs among features. We therefore search the
feature DAG by greedy hill climbing (add / delete / reverse, the seed's `op(S, A)`), and the
decision family separately, exhaustively when the subset count is small, under the
*reproduction constraint*: the decision's tied-best options must equal, at every demonstrated
state, the tied-best options of the demonstrations at that state. Among parent sets meeting the
constraint the score (BIC or BDeu) chooses. This is the fix for plain BIC dropping a parent
the data needs: with few demonstrations the penalty of a large utility table outweighs the
likelihood of reproducing the instructor, and a policy that does not reproduce its own
demonstrations is not a model of them.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations
from math import comb

import numpy as np

from .data import TIE
from .scores import FamilyScorer

EXHAUSTIVE_LIMIT = 20000


def _better(d: float, best: float) -> bool:
    """Strictly better beyond float noise, so mathematically equal moves keep enumeration order."""
    return d > best + TIE * max(1.0, abs(best))


def _ancestors(parents: list[set[int]], node: int) -> set[int]:
    seen: set[int] = set()
    stack = list(parents[node])
    while stack:
        p = stack.pop()
        if p not in seen:
            seen.add(p)
            stack.extend(parents[p])
    return seen


def hill_climb(scorer: FamilyScorer, nodes: Sequence[int], *, max_parents: int,
               order: Sequence[int] | None = None, max_iter: int = 10000) -> dict[int, tuple[int, ...]]:
    """Greedy hill climbing from the empty graph; ties go to the first operation enumerated.

    `order`, when given, is the declared temporal order: an arc may only go from an earlier
    node to a later one (reversals that break it are not tried).
    """
    nodes = list(nodes)
    rank = {n: i for i, n in enumerate(order)} if order is not None else None
    parents: list[set[int]] = [set() for _ in range(max(nodes) + 1 if nodes else 0)]
    local = {n: scorer(n, ()) for n in nodes}

    def allowed(a: int, b: int) -> bool:
        return rank is None or rank[a] < rank[b]

    for _ in range(max_iter):
        best_delta, best_op = TIE, None
        for i in nodes:
            for j in nodes:
                if i == j:
                    continue
                pj = parents[j]
                if i in pj:
                    d = scorer(j, pj - {i}) - local[j]
                    if _better(d, best_delta):
                        best_delta, best_op = d, ("del", i, j)
                    if allowed(j, i) and len(parents[i]) < max_parents:
                        parents[j].discard(i)
                        cyc = i in _ancestors(parents, j)
                        parents[j].add(i)
                        if not cyc:
                            d = (scorer(j, pj - {i}) - local[j]) + (scorer(i, parents[i] | {j}) - local[i])
                            if _better(d, best_delta):
                                best_delta, best_op = d, ("rev", i, j)
                elif allowed(i, j) and len(pj) < max_parents and j not in parents[i]:
                    if j in _ancestors(parents, i):
                        continue
                    d = scorer(j, pj | {i}) - local[j]
                    if _better(d, best_delta):
                        best_delta, best_op = d, ("add", i, j)
        if best_op is None:
            break
        op, i, j = best_op
        if op == "add":
            parents[j].add(i)
        elif op == "del":
            parents[j].discard(i)
        else:
            parents[j].discard(i)
            parents[i].add(j)
            local[i] = scorer(i, parents[i])
        local[j] = scorer(j, parents[j])
    return {n: tuple(sorted(parents[n])) for n in nodes}


def total_score(scorer: FamilyScorer, structure: dict[int, Sequence[int]]) -> float:
    return float(sum(scorer(c, p) for c, p in structure.items()))


class Reproduction:
    """The demonstrated states (complete rows only) and the tied-best options at each."""

    def __init__(self, X: np.ndarray, w: np.ndarray, sizes: np.ndarray) -> None:
        complete = (X[:, :-1] >= 0).all(axis=1)
        Xc, wc = X[complete], w[complete]
        self.sizes = sizes
        k = int(sizes[-1])
        if len(Xc) == 0:
            self.states = np.zeros((0, X.shape[1] - 1), dtype=np.int64)
            self.counts = np.zeros((0, k))
        else:
            self.states, inv = np.unique(Xc[:, :-1], axis=0, return_inverse=True)
            inv = inv.reshape(-1)
            self.counts = np.zeros((len(self.states), k))
            np.add.at(self.counts, (inv, Xc[:, -1]), wc)
        self.weight = self.counts.sum(axis=1)
        self.best = _best_mask(self.counts)

    def inconsistency(self, parents: Sequence[int]) -> float:
        """Demonstration weight at states whose decision this parent set would change."""
        if len(self.states) == 0:
            return 0.0
        code = np.zeros(len(self.states), dtype=np.int64)
        for p in parents:
            code = code * int(self.sizes[p]) + self.states[:, p]
        _, inv = np.unique(code, return_inverse=True)
        inv = inv.reshape(-1)
        grouped = np.zeros((int(inv.max()) + 1, self.counts.shape[1]))
        np.add.at(grouped, inv, self.counts)
        differs = (_best_mask(grouped)[inv] != self.best).any(axis=1)
        return float(self.weight[differs].sum())


def _best_mask(counts: np.ndarray) -> np.ndarray:
    tot = counts.sum(axis=1, keepdims=True)
    p = counts / np.where(tot > 0, tot, 1.0)
    return p >= p.max(axis=1, keepdims=True) - TIE


def decision_parents(scorer: FamilyScorer, features: Sequence[int], decision: int, *,
                     max_parents: int, reproduce: bool,
                     repro: Reproduction | None = None) -> tuple[int, ...]:
    """Best-scoring parent set for the decision, subject to reproducing the demonstrations.

    Exhaustive over subsets of up to `max_parents` features when that is at most
    EXHAUSTIVE_LIMIT sets, otherwise greedy forward selection on the same criterion. When no set
    within the bound reproduces every state, the one that breaks the least demonstration weight wins.
    """
    features = list(features)
    k = min(max_parents, len(features))
    if reproduce and repro is None:
        raise ValueError("reproduce=True needs the demonstrated states")

    def key(ps: tuple[int, ...]) -> tuple[float, float]:
        bad = repro.inconsistency(ps) if reproduce else 0.0
        return (round(bad, 9), -scorer(decision, ps))

    n_sets = sum(comb(len(features), i) for i in range(k + 1))
    if n_sets <= EXHAUSTIVE_LIMIT:
        best, best_key = (), key(())
        for size in range(1, k + 1):
            for ps in combinations(features, size):
                kk = key(ps)
                if kk[0] < best_key[0] or (kk[0] == best_key[0] and kk[1] < best_key[1] - TIE):
                    best, best_key = ps, kk
        return best
    current, cur_key = (), key(())
    while len(current) < k:
        cand = None
        for f in features:
            if f in current:
                continue
            ps = tuple(sorted(current + (f,)))
            kk = key(ps)
            if kk[0] < cur_key[0] or (kk[0] == cur_key[0] and kk[1] < cur_key[1] - TIE):
                cand, cur_key = ps, kk
        if cand is None:
            break
        current = cand
    return current
