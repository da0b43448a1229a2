"""Local scores of a family (child given parents) on weighted, complete integer data.

Natural logarithms throughout; pyAgrum reports BIC in log2 (divide ours by ln 2 to compare).
Free parameters are counted as pyAgrum and the textbook do: (r - 1) * q over *all* parent
configurations, seen or not.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.special import gammaln

from .data import TIE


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
        self.source = X  # the rows as given (Reproduction checks it counts the same ones)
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
        #: subset_scan renumbers a set's configurations densely beyond this many (tests lower it)
        self.scan_dense = max(len(X), 64)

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
        all counted in one bincount per chunk of families: each family's configurations get
        their own span of codes, and a configuration's count is the sum of its child cells (no
        second count). `inv` is one row per family (or one row shared by all); `nq[t]` is row
        t's group count."""
        r = self._sizes[child]
        k, n = len(cands), inv.shape[1]
        out = np.empty(k)
        step = _chunk(n)
        for a in range(0, k, step):
            b = min(k, a + step)
            sz = self._size_arr[cands[a:b]]
            spans = nq[a:b] * sz
            offsets = np.cumsum(spans) - spans
            total = int(spans.sum())
            rows = inv if len(inv) == 1 else inv[a:b]
            codes = self._colmat[cands[a:b]] * r
            codes += rows * (sz * r)[:, None]
            codes += (offsets * r)[:, None]
            codes += self._cols[child]
            fam = np.bincount(codes.ravel(), weights=np.broadcast_to(self.w, (b - a, n)).ravel(), minlength=total * r)
            nj = fam.reshape(total, r).sum(axis=1)
            out[a:b] = np.add.reduceat(_xlogx(fam), offsets * r) - np.add.reduceat(_xlogx(nj), offsets)
        return out

    def prefill_pairs(self, nodes: Sequence[int]) -> None:
        """Cache child | {parent} for every ordered pair of distinct nodes (BIC): hill climbing's
        first delta matrix. LL(j | i) = T(i, j) − T(i) with T(A) = Σ N log N over A's observed
        configurations, so each unordered pair's joint term is counted once (one bincount per
        chunk of pairs) and serves both directions; T(i) is the node's own."""
        if self.kind != "bic":
            return
        nodes = [int(v) for v in nodes]
        need = [(j, i) for j in nodes for i in nodes if i != j and (j, (i,)) not in self._cache]
        if len(need) < 2:
            return
        pairs = sorted({(min(i, j), max(i, j)) for j, i in need})
        lo = np.array([a for a, _ in pairs], dtype=np.int64)
        hi = np.array([b for _, b in pairs], dtype=np.int64)
        n = len(self.X)
        joint = np.empty(len(pairs))
        step = _chunk(n)
        for a in range(0, len(pairs), step):
            b = min(len(pairs), a + step)
            rl, rh = self._size_arr[lo[a:b]], self._size_arr[hi[a:b]]
            spans = rl * rh
            offs = np.cumsum(spans) - spans
            codes = self._colmat[lo[a:b]] * rh[:, None]
            codes += self._colmat[hi[a:b]]
            codes += offs[:, None]
            fam = np.bincount(codes.ravel(), weights=np.broadcast_to(self.w, (b - a, n)).ravel(),
                              minlength=int(spans.sum()))
            joint[a:b] = np.add.reduceat(_xlogx(fam), offs)
        t_joint = dict(zip(pairs, joint.tolist()))
        own = {i: float(_xlogx(np.bincount(self._cols[i], weights=self.w, minlength=self._sizes[i])).sum())
               for i in nodes}
        pen = 0.5 * self._logn
        for j, i in need:
            self._cache[(j, (i,))] = t_joint[min(i, j), max(i, j)] - own[i] - pen * (self._sizes[j] - 1) * self._sizes[i]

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

    def subset_scan(self, child: int, candidates: Sequence[int], k: int,
                    rows_best: np.ndarray | None = None
                    ) -> tuple[list[tuple[int, ...]], np.ndarray, np.ndarray | None]:
        """Every parent set of at most `k` candidates, scored for `child` (BIC), level by level.

        Returns the sets in enumeration order (size 0, then `itertools.combinations` order of
        each size), their scores, and, when `rows_best` (each scorer row's tied-best child
        values, as a boolean (rows, r) array) is given, the weight of the rows whose parent
        configuration's tied-best values differ from their own (the reproduction check).

        Why it is fast: a level's sets are the previous level's sets extended by one later
        candidate, so every set's rows are numbered by refining its prefix's numbering with one
        column, for all sets of a level at once (each set gets its own span of codes, renumbered
        densely in one cumulative sum, so the spans stay as small as the configurations that
        occur). One bincount per chunk of a level (see _chunk) counts every family; the
        parent-configuration counts are its row sums. No per-set Python work but making the tuple.
        """
        if self.kind != "bic":
            raise ValueError("subset_scan scores BIC only")
        cands = np.asarray(list(candidates), dtype=np.int64)
        m, n = len(cands), len(self.X)
        r = self._sizes[child]
        ccol = self._cols[child]
        pen = 0.5 * self._logn * (r - 1)
        w = self.w
        sets: list[tuple[int, ...]] = [()]
        scores = [np.array([self(child, ())])]
        row_key = _mask_keys(rows_best) if rows_best is not None else None
        bads: list[np.ndarray] = []
        if row_key is not None:
            tot = np.bincount(ccol, weights=w, minlength=r)[None, :]
            bads.append(np.array([float(w[(_mask_keys(_best_of(tot))[0] != row_key).any(axis=1)].sum())]))
        inv = np.zeros((1, n), dtype=np.int64)
        nq = np.ones(1, dtype=np.int64)
        last = np.full(1, -1, dtype=np.int64)
        dense = self.scan_dense  # a set's group numbers are renumbered beyond this many
        wt = np.tile(w, _chunk(n))
        q = np.ones(1)
        level = [()]
        for size in range(1, min(k, m) + 1):
            ext = m - 1 - last
            pk = np.repeat(np.arange(len(level)), ext)
            if len(pk) == 0:
                break
            starts = np.cumsum(ext) - ext
            pj = np.arange(len(pk)) - np.repeat(starts, ext) + np.repeat(last + 1, ext)
            pc = cands[pj]
            new_level = [level[t] + (int(c),) for t, c in zip(pk.tolist(), pc.tolist())]
            keep_inv = size < k
            nxt_inv = np.empty((len(pk), n), dtype=np.int64) if keep_inv else None
            nxt_nq = np.empty(len(pk), dtype=np.int64)
            lvl_scores = np.empty(len(pk))
            lvl_bad = np.empty(len(pk)) if row_key is not None else None
            step = _chunk(n)
            for a in range(0, len(pk), step):
                b = min(len(pk), a + step)
                ck, cc = pk[a:b], pc[a:b]
                sz = self._size_arr[cc]
                spans = nq[ck] * sz
                offs = np.cumsum(spans) - spans
                total = int(spans.sum())
                raw = np.take(inv, ck, axis=0)  # the prefix's group, refined by the candidate
                raw *= sz[:, None]
                raw += self._colmat[cc]
                codes = raw * r
                codes += (offs * r)[:, None]
                codes += ccol
                fam = np.bincount(codes.ravel(), weights=wt[:codes.size], minlength=total * r)
                famr = fam.reshape(total, r)
                nj = famr.sum(axis=1)
                ll = np.add.reduceat(_xlogx(fam), offs * r) - np.add.reduceat(_xlogx(nj), offs)
                lvl_scores[a:b] = ll - pen * (q[ck] * sz)
                if row_key is not None or (keep_inv and int(spans.max()) > dense):
                    g = raw + offs[:, None]
                if row_key is not None:
                    gkey = _mask_keys(_best_of(famr))
                    differs = gkey[g, 0] != row_key[:, 0]
                    for word in range(1, gkey.shape[1]):
                        differs |= gkey[g, word] != row_key[:, word]
                    lvl_bad[a:b] = differs @ w
                if keep_inv:
                    if int(spans.max()) <= dense:  # the mixed-radix code is small enough as it is
                        nxt_inv[a:b] = raw
                        nxt_nq[a:b] = spans
                    else:  # renumbered densely: only the configurations that occur
                        present = nj > 0
                        cum = np.concatenate(([0], np.cumsum(present)))
                        before = cum[offs]
                        nxt_inv[a:b] = cum[g] - before[:, None]  # cum[g] counts present codes below g's
                        nxt_nq[a:b] = cum[offs + spans] - before
            sets += new_level
            scores.append(lvl_scores)
            if lvl_bad is not None:
                bads.append(lvl_bad)
            if not keep_inv:
                break
            inv, nq, last, q, level = nxt_inv, nxt_nq, pj, q[pk] * self._size_arr[pc], new_level
        return sets, np.concatenate(scores), (np.concatenate(bads) if row_key is not None else None)


#: cells of one batch of families: numpy's temporaries stay under glibc's mmap threshold
#: (128 KiB), so they are reused from the heap instead of being faulted in afresh every time
#: (measured: the 10-variable benchmark's subset scan 1.8 ms, against 2.3 ms in one batch per level)
CHUNK_CELLS = 1 << 14


def _chunk(n: int) -> int:
    """Families per batch for data of n rows."""
    return max(1, CHUNK_CELLS // max(n, 1))


def _xlogx(x: np.ndarray) -> np.ndarray:
    """x log x with 0 log 0 = 0."""
    return x * np.log(np.where(x > 0, x, 1.0))


def _best_of(counts: np.ndarray) -> np.ndarray:
    """Tied-best columns of each row of counts (the same rule as structure's reproduction check)."""
    tot = counts.sum(axis=1, keepdims=True)
    p = counts / np.where(tot > 0, tot, 1.0)
    return p >= p.max(axis=1, keepdims=True) - TIE


def _mask_keys(mask: np.ndarray) -> np.ndarray:
    """Boolean rows as (rows, words) keys, so two rows are equal iff their keys are: one exact
    float per row (a binary number, exact below 2**53) for up to 52 columns, else the packed bytes."""
    r = mask.shape[1]
    if r <= 52:
        return (mask @ _POW2[:r])[:, None]
    return np.packbits(mask, axis=1)


_POW2 = 2.0 ** np.arange(52)
