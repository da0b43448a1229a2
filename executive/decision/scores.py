"""Local scores of a family (child given parents) on weighted, complete integer data.

Natural logarithms throughout; pyAgrum reports BIC in log2 (divide ours by ln 2 to compare).
Free parameters are counted as pyAgrum and the textbook do: (r - 1) * q over *all* parent
configurations, seen or not.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.special import gammaln


def family_counts(X: np.ndarray, w: np.ndarray, sizes: np.ndarray, child: int,
                  parents: Sequence[int]) -> np.ndarray:
    """Weighted counts shaped (q, r): parent configuration (first parent slowest) × child value."""
    parents = list(parents)
    r = int(sizes[child])
    idx = np.zeros(len(X), dtype=np.int64)
    q = 1
    for p in parents:
        idx = idx * int(sizes[p]) + X[:, p]
        q *= int(sizes[p])
    idx = idx * r + X[:, child]
    return np.bincount(idx, weights=w, minlength=q * r).reshape(q, r)


def log_likelihood(counts: np.ndarray) -> float:
    """Σ N_jk log(N_jk / N_j) over the rows given (only non-zero cells contribute)."""
    nj = counts.sum(axis=1)
    c = counts[counts > 0]
    n = nj[nj > 0]
    return float((c * np.log(c)).sum() - (n * np.log(n)).sum())


def bic(counts: np.ndarray, n: float, q: float | None = None) -> float:
    """BIC of a family; `q` = all parent configurations (default: the rows of `counts`)."""
    rows, r = counts.shape
    return log_likelihood(counts) - 0.5 * np.log(n) * (r - 1) * (rows if q is None else q)


def bdeu(counts: np.ndarray, ess: float, q: float | None = None) -> float:
    """BDeu of a family; rows of `counts` may be the observed configurations only (an unobserved
    one contributes exactly zero), `q` is then the number of all of them."""
    rows, r = counts.shape
    q = rows if q is None else q
    a_j = ess / q
    a_jk = ess / (q * r)
    nj = counts.sum(axis=1)
    return float((gammaln(a_j) - gammaln(a_j + nj)).sum()
                 + (gammaln(a_jk + counts) - gammaln(a_jk)).sum())


def distinct_rows(X: np.ndarray, w: np.ndarray, sizes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Equal rows merged, their weights summed: every count is a weighted sum over rows, so
    scores are unchanged, and demonstrations repeat states a lot (2,000 sampled rows of ten
    variables hold ~700 distinct ones; twelve risotto instructors share most of their states)."""
    if len(X) < 2:
        return X, w
    radix = [int(s) for s in sizes]
    if float(np.prod([float(r) for r in radix])) < 2.0 ** 62 and (X >= 0).all():
        code = np.zeros(len(X), dtype=np.int64)
        for i, r in enumerate(radix):
            code = code * r + X[:, i]
        _, first, inv = np.unique(code, return_index=True, return_inverse=True)
    else:
        _, first, inv = np.unique(X, axis=0, return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    if len(first) == len(X):
        return X, w
    return X[first], np.bincount(inv, weights=w, minlength=len(first))


def refine_groups(inv: np.ndarray, ng: int, col: np.ndarray, size: int, dense: int) -> tuple[np.ndarray, int]:
    """Groups split further by one more column. Numbers stay a plain mixed-radix code while
    there are at most `dense` of them (no renumbering needed), and are renumbered densely (only
    the configurations that occur) beyond that, so they never outgrow the data."""
    code = inv * size + col
    n = ng * size
    if n <= dense:
        return code, n
    present = np.zeros(n, dtype=bool)
    present[code] = True
    remap = np.cumsum(present) - 1
    return remap[code], int(remap[-1]) + 1


class FamilyScorer:
    """Local scores from sparse sufficient statistics, cached across the whole search.

    Counts are taken over the parent configurations that occur in the data only: the rows are
    grouped by their parent configuration (`groups`, cached per parent set and shared by every
    child, built from the group of the set minus its last parent), so a family of eight parents
    with large domains costs what its few hundred observed configurations cost, never the
    product of the domain sizes. The penalty still counts all q configurations (pyAgrum's and
    the textbook's convention), which the sparse rows give exactly: unobserved ones add nothing
    to the likelihood. Scores are cached by (child, parent set) for the scorer's lifetime, so
    hill climbing, the decision's parent search and structural EM's rounds on the same data
    never recount a family.
    """

    def __init__(self, X: np.ndarray, w: np.ndarray, sizes: np.ndarray, kind: str = "bic",
                 prior: float = 1.0) -> None:
        if kind not in ("bic", "bdeu"):
            raise ValueError(f"unknown score {kind!r}: use 'bic' or 'bdeu'")
        if kind == "bdeu" and prior <= 0:
            raise ValueError("BDeu needs a positive equivalent sample size (prior)")
        X, w = distinct_rows(X, w, sizes)
        self.X, self.w, self.sizes, self.kind, self.prior = X, w, sizes, kind, prior
        self.n = float(w.sum())
        self._logn = float(np.log(self.n)) if self.n > 0 else 0.0
        self._colmat = np.ascontiguousarray(X.T)  # one row per column: candidates are gathered at once
        self._cols = list(self._colmat)
        self._size_arr = np.asarray(sizes, dtype=np.int64)
        self._sizes = [int(x) for x in sizes]
        self._cache: dict[tuple[int, tuple[int, ...]], float] = {}
        self._groups: dict[tuple[int, ...], tuple[np.ndarray, int]] = {(): (np.zeros(len(X), dtype=np.int64), 1)}
        self._terms: dict[tuple[int, ...], float] = {}
        self._dense = max(4 * len(X), 64)

    def counts(self, child: int, parents: Sequence[int]) -> np.ndarray:
        """Dense (q, r) counts over every parent configuration (for building tables)."""
        return family_counts(self.X, self.w, self.sizes, child, sorted(parents))

    def groups(self, parents: tuple[int, ...]) -> tuple[np.ndarray, int]:
        """(group of each row, number of groups) for a sorted parent set: rows with equal parent
        values share a group; groups are numbered densely, so arrays stay as small as the data."""
        g = self._groups.get(parents)
        if g is None:
            inv, nq = self.groups(parents[:-1])
            p = parents[-1]
            g = refine_groups(inv, nq, self._cols[p], self._sizes[p], self._dense)
            self._groups[parents] = g
        return g

    def _group_term(self, parents: tuple[int, ...]) -> float:
        """Σ_j N_j log N_j over the parent set's configurations: the part of every child's
        log-likelihood that depends on the parents only, computed once per parent set."""
        t = self._terms.get(parents)
        if t is None:
            inv, nq = self.groups(parents)
            nj = np.bincount(inv, weights=self.w, minlength=nq)
            nj = nj[nj > 0]
            t = float((nj * np.log(nj)).sum())
            self._terms[parents] = t
        return t

    def sparse_counts(self, child: int, parents: Sequence[int]) -> np.ndarray:
        """Weighted counts (observed parent configurations × child value)."""
        inv, nq = self.groups(tuple(sorted(parents)))
        r = self._sizes[child]
        return np.bincount(inv * r + self._cols[child], weights=self.w, minlength=nq * r).reshape(nq, r)

    def __call__(self, child: int, parents: Sequence[int]) -> float:
        key = (child, tuple(sorted(parents)))
        s = self._cache.get(key)
        if s is None:
            ps = key[1]
            q = 1.0
            for p in ps:
                q *= self._sizes[p]
            if self.kind == "bic":
                inv, nq = self.groups(ps)
                r = self._sizes[child]
                c = np.bincount(inv * r + self._cols[child], weights=self.w, minlength=nq * r)
                c = c[c > 0]
                ll = float((c * np.log(c)).sum()) - self._group_term(ps)
                s = ll - 0.5 * self._logn * (r - 1) * q
            else:
                s = bdeu(self.sparse_counts(child, ps), self.prior, q)
            self._cache[key] = s
        return s

    def _side_by_side(self, child: int, inv: np.ndarray, nq: np.ndarray, cands: np.ndarray) -> np.ndarray:
        """Log-likelihood of child | (groups `inv[t]` refined by candidate `cands[t]`) for every t,
        all counted in one bincount: each family's configurations get their own span of codes.
        `inv` is one row per family (or one row shared by all); `nq[t]` is row t's group count."""
        r = self._sizes[child]
        k, n = len(cands), inv.shape[1]
        sz = self._size_arr[cands]
        spans = nq * sz
        offsets = np.concatenate(([0], np.cumsum(spans)[:-1]))
        codes = (inv * sz[:, None] + self._colmat[cands] + offsets[:, None]).ravel()
        w = np.broadcast_to(self.w, (k, n)).ravel()
        total = int(spans.sum())
        nj = np.bincount(codes, weights=w, minlength=total)
        fam = np.bincount(codes * r + np.broadcast_to(self._cols[child], (k, n)).ravel(), weights=w,
                          minlength=total * r)
        with np.errstate(divide="ignore", invalid="ignore"):
            tj = np.where(nj > 0, nj * np.log(nj), 0.0)
            tf = np.where(fam > 0, fam * np.log(fam), 0.0)
        return np.add.reduceat(tf, offsets * r) - np.add.reduceat(tj, offsets)

    def extension_scores(self, child: int, parents: Sequence[int], candidates: Sequence[int]) -> np.ndarray:
        """Scores of child | parents ∪ {c} for every candidate c (none of them in parents), with
        the families not yet cached scored at once (BIC): one bincount over every candidate's
        refined groups side by side instead of a handful of array calls per family. Equal to
        __call__'s results, and cached like them."""
        base = tuple(sorted(parents))
        keys = [(child, tuple(sorted(base + (c,)))) for c in candidates]
        todo = [k for k, key in enumerate(keys) if key not in self._cache]
        if self.kind == "bic" and len(todo) >= 2:
            cs = [candidates[k] for k in todo]
            inv, nq = self.groups(base)
            r = self._sizes[child]
            idx = np.array(cs, dtype=np.int64)
            ll = self._side_by_side(child, inv[None, :], np.full(len(cs), nq), idx)
            q0 = 1.0
            for p in base:
                q0 *= self._sizes[p]
            for t, k in enumerate(todo):
                q = q0 * self._sizes[cs[t]]
                self._cache[keys[k]] = float(ll[t]) - 0.5 * self._logn * (r - 1) * q
        return np.array([self(child, key[1]) if key not in self._cache else self._cache[key] for key in keys])

    def prefill(self, child: int, parents: Sequence[int], candidates: Sequence[int]) -> None:
        """Cache child | parents ∪ {c} for every candidate c (see extension_scores)."""
        cs = [c for c in candidates if c not in parents]
        if cs:
            self.extension_scores(child, parents, cs)

    def prefill_level(self, child: int, prefixes: Sequence[tuple[int, ...]],
                      candidates: Sequence[Sequence[int]]) -> None:
        """extension_scores for many parent sets at once: every (prefix, candidate) pair of one
        enumeration level counted in one bincount (BIC only; results equal __call__'s)."""
        if self.kind != "bic":
            return
        pairs = [(k, c) for k, (ps, cs) in enumerate(zip(prefixes, candidates)) for c in cs
                 if (child, tuple(sorted(ps + (c,)))) not in self._cache]
        if len(pairs) < 2:
            for k, c in pairs:
                self(child, prefixes[k] + (c,))
            return
        groups = [self.groups(tuple(sorted(ps))) for ps in prefixes]
        inv = np.stack([g[0] for g in groups])
        nq = np.array([g[1] for g in groups], dtype=np.int64)
        pk = np.array([k for k, _ in pairs], dtype=np.int64)
        pc = np.array([c for _, c in pairs], dtype=np.int64)
        r = self._sizes[child]
        ll = self._side_by_side(child, inv[pk], nq[pk], pc)
        q0 = np.ones(len(prefixes))
        for k, ps in enumerate(prefixes):
            for p in ps:
                q0[k] *= self._sizes[p]
        pen = 0.5 * self._logn * (r - 1)
        for t, (k, c) in enumerate(pairs):
            self._cache[(child, tuple(sorted(prefixes[k] + (c,))))] = \
                float(ll[t]) - pen * float(q0[k]) * self._sizes[c]

