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
from .scores import FamilyScorer, refine_groups

EXHAUSTIVE_LIMIT = 20000


def _closure(A: np.ndarray) -> np.ndarray:
    """R[a, b]: a reaches b along arcs (Warshall on a boolean matrix)."""
    R = A.copy()
    for k in range(len(R)):
        R |= R[:, k:k + 1] & R[k:k + 1, :]
    return R


def hill_climb(scorer: FamilyScorer, nodes: Sequence[int], *, max_parents: int,
               order: Sequence[int] | None = None, max_iter: int = 10000) -> dict[int, tuple[int, ...]]:
    """Greedy hill climbing from the empty graph; ties go to the first operation enumerated.

    `order`, when given, is the declared temporal order: an arc may only go from an earlier
    node to a later one (reversals that break it are not tried).

    Operations are enumerated as pairs (i, j) in node order, and for each pair: delete i → j,
    reverse it, or add it. A move changes at most two families, so the score changes live in one
    matrix D[i, j] = score(j's parents with i toggled) − score(j's parents) whose column j is
    recomputed only when j's family changed (the scorer caches every family it ever scored);
    validity (bound, order, acyclicity through the reachability matrix) is a few boolean
    matrix operations per step. That is what keeps a 50-feature search in milliseconds.
    """
    nodes = list(nodes)
    n = len(nodes)
    if n == 0:
        return {}
    parents: list[set[int]] = [set() for _ in range(n)]  # positions
    local = np.array([scorer(v, ()) for v in nodes])
    if order is None:
        AL = ~np.eye(n, dtype=bool)
    else:
        rank = {v: k for k, v in enumerate(order)}
        r = np.array([rank[v] for v in nodes])
        AL = r[:, None] < r[None, :]
    A = np.zeros((n, n), dtype=bool)
    D = np.full((n, n), -np.inf)

    def family(j: int) -> tuple[int, ...]:
        return tuple(sorted(nodes[p] for p in parents[j]))

    def column(j: int) -> None:
        pj = parents[j]
        adds = [i for i in range(n) if i != j and i not in pj]
        if adds:
            D[adds, j] = scorer.extension_scores(nodes[j], [nodes[p] for p in pj], [nodes[i] for i in adds]) - local[j]
        for i in pj:
            D[i, j] = scorer(nodes[j], tuple(sorted(nodes[p] for p in pj if p != i))) - local[j]

    scorer.prefill_pairs(nodes)
    for j in range(n):
        column(j)
    tol_of = lambda v: TIE * max(1.0, abs(v))  # noqa: E731
    R = np.zeros((n, n), dtype=bool)
    for _ in range(max_iter):
        npar = A.sum(axis=0)
        room = npar < max_parents
        others = (R.astype(np.int64) @ A.astype(np.int64)) > 0  # i reaches j through another parent of j
        V = np.full((n, n, 3), -np.inf)
        V[:, :, 0] = np.where(A, D, -np.inf)
        rev_ok = A & AL.T & room[:, None] & ~others
        V[:, :, 1] = np.where(rev_ok, D + D.T, -np.inf)
        add_ok = ~A & ~A.T & AL & room[None, :] & ~R.T
        V[:, :, 2] = np.where(add_ok, D, -np.inf)
        flat = V.ravel()
        m = float(flat.max())
        if not m > TIE + tol_of(TIE):
            break
        k = int(np.argmax(flat >= m - tol_of(m)))
        i, rest = divmod(k, n * 3)
        j, op = divmod(rest, 3)
        if op == 0:
            parents[j].discard(i)
            A[i, j] = False
            R = _closure(A)
        elif op == 2:
            parents[j].add(i)
            A[i, j] = True
            # what reaches i (or is i) now reaches what j reaches (or j): no closure needed
            into, outof = R[:, i].copy(), R[j].copy()
            into[i] = outof[j] = True
            R |= into[:, None] & outof[None, :]
        else:
            parents[j].discard(i)
            parents[i].add(j)
            A[i, j], A[j, i] = False, True
            R = _closure(A)
            local[i] = scorer(nodes[i], family(i))
            column(i)
        local[j] = scorer(nodes[j], family(j))
        column(j)
    return {nodes[j]: family(j) for j in range(n)}


def total_score(scorer: FamilyScorer, structure: dict[int, Sequence[int]]) -> float:
    return float(sum(scorer(c, p) for c, p in structure.items()))


class Reproduction:
    """The demonstrated states (complete rows only) and the tied-best options at each.

    `inconsistency(parents)` groups the distinct demonstrated states by their values on the
    parent set (dense group numbers, built from the group of the set minus its last parent and
    cached, as FamilyScorer does for rows), so the decision's parent search costs a few array
    operations per candidate set.
    """

    def __init__(self, X: np.ndarray, w: np.ndarray, sizes: np.ndarray) -> None:
        complete = (X[:, :-1] >= 0).all(axis=1)
        self.source = X
        self.all_complete = bool(complete.all())
        Xc, wc = X[complete], w[complete]
        self.sizes = sizes
        k = int(sizes[-1])
        self._radix = _radix(sizes[:-1])
        if len(Xc) == 0:
            self.states = np.zeros((0, X.shape[1] - 1), dtype=np.int64)
            self.counts = np.zeros((0, k))
        else:
            if self._radix is not None:  # states as one mixed-radix code: sorts like the rows
                codes, first, inv = np.unique(Xc[:, :-1] @ self._radix, return_index=True, return_inverse=True)
                self.states, self._codes = Xc[first, :-1], codes
            else:
                self.states, inv = np.unique(Xc[:, :-1], axis=0, return_inverse=True)
            inv = inv.reshape(-1)
            self.counts = np.bincount(inv * k + Xc[:, -1], weights=wc,
                                      minlength=len(self.states) * k).reshape(len(self.states), k)
        self.weight = self.counts.sum(axis=1)
        self.best = _best_mask(self.counts)
        self._k = k
        self._flat = self.counts.ravel()
        self._groups: dict[tuple[int, ...], tuple[np.ndarray, int]] = {
            (): (np.zeros(len(self.states), dtype=np.int64), 1)}
        self._cache: dict[tuple[int, ...], float] = {}
        self._cols = [np.ascontiguousarray(self.states[:, i]) for i in range(self.states.shape[1])]

    def rows_best(self, scorer: FamilyScorer) -> np.ndarray | None:
        """Each scorer row's demonstrated tied-best options, when the scorer counts exactly the
        demonstrated rows (complete, the same array): then a parent set's inconsistency is a
        by-product of counting its family (FamilyScorer.subset_scan). None otherwise (under
        structural EM the scorer counts completed rows)."""
        if scorer.source is not self.source or not self.all_complete or self._radix is None or not len(self.states):
            return None
        at = np.searchsorted(self._codes, scorer.X[:, :-1] @ self._radix)
        return self.best[at]

    def _group(self, parents: tuple[int, ...]) -> tuple[np.ndarray, int]:
        g = self._groups.get(parents)
        if g is None:
            inv, ng = self._group(parents[:-1])
            p = parents[-1]
            g = refine_groups(inv, ng, self._cols[p], int(self.sizes[p]), max(4 * len(self.states), 64))
            self._groups[parents] = g
        return g

    def inconsistency(self, parents: Sequence[int]) -> float:
        """Demonstration weight at states whose decision this parent set would change."""
        if len(self.states) == 0:
            return 0.0
        key = tuple(sorted(parents))
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        inv, ng = self._group(key)
        k = self._k
        idx = (inv[:, None] * k + np.arange(k)[None, :]).ravel()
        grouped = np.bincount(idx, weights=self._flat, minlength=ng * k).reshape(ng, k)
        differs = (_best_mask(grouped)[inv] != self.best).any(axis=1)
        bad = float(self.weight[differs].sum())
        self._cache[key] = bad
        return bad


def _radix(sizes: np.ndarray) -> np.ndarray | None:
    """Place values of a mixed-radix code of rows (first column most significant), or None when
    the code could overflow int64."""
    sz = [max(1, int(x)) for x in sizes]
    if float(np.prod([float(x) for x in sz])) >= 2.0 ** 62:
        return None
    out, acc = [], 1
    for x in reversed(sz):
        out.append(acc)
        acc *= x
    return np.array(out[::-1], dtype=np.int64)


def _best_mask(counts: np.ndarray) -> np.ndarray:
    tot = counts.sum(axis=1, keepdims=True)
    p = counts / np.where(tot > 0, tot, 1.0)
    return p >= p.max(axis=1, keepdims=True) - TIE


def decision_parents(scorer: FamilyScorer, features: Sequence[int], decision: int, *,
                     max_parents: int, reproduce: bool,
                     repro: Reproduction | None = None, greedy: bool = False) -> tuple[int, ...]:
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
    if n_sets <= EXHAUSTIVE_LIMIT and not greedy:
        if scorer.kind == "bic":
            # every family of the enumeration counted level by level in batches (and, when the
            # scorer counts the demonstrated rows, their reproduction check with them)
            rows_best = repro.rows_best(scorer) if reproduce else None
            sets, scores, bad = scorer.subset_scan(decision, features, k, rows_best)
            if reproduce and bad is None:
                bad = [repro.inconsistency(ps) for ps in sets]
            neg = (-scores).tolist()
            bads = [round(float(b), 9) for b in bad] if reproduce else [0.0] * len(sets)
            best, b0, s0 = 0, bads[0], neg[0]
            for t in range(1, len(sets)):
                if bads[t] < b0 or (bads[t] == b0 and neg[t] < s0 - TIE):
                    best, b0, s0 = t, bads[t], neg[t]
            return sets[best]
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
