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
    nj = counts.sum(axis=1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(counts > 0, counts * np.log(counts / np.where(nj > 0, nj, 1.0)), 0.0)
    return float(terms.sum())


def bic(counts: np.ndarray, n: float) -> float:
    q, r = counts.shape
    return log_likelihood(counts) - 0.5 * np.log(n) * (r - 1) * q


def bdeu(counts: np.ndarray, ess: float) -> float:
    q, r = counts.shape
    a_j = ess / q
    a_jk = ess / (q * r)
    nj = counts.sum(axis=1)
    return float((gammaln(a_j) - gammaln(a_j + nj)).sum()
                 + (gammaln(a_jk + counts) - gammaln(a_jk)).sum())


def local_score(kind: str, counts: np.ndarray, n: float, prior: float) -> float:
    if kind == "bic":
        return bic(counts, n)
    if kind == "bdeu":
        if prior <= 0:
            raise ValueError("BDeu needs a positive equivalent sample size (prior)")
        return bdeu(counts, prior)
    raise ValueError(f"unknown score {kind!r}: use 'bic' or 'bdeu'")


class FamilyScorer:
    """Caches local scores by (child, parent set) so hill climbing rescoring stays cheap."""

    def __init__(self, X: np.ndarray, w: np.ndarray, sizes: np.ndarray, kind: str = "bic",
                 prior: float = 1.0) -> None:
        self.X, self.w, self.sizes, self.kind, self.prior = X, w, sizes, kind, prior
        self.n = float(w.sum())
        self._cache: dict[tuple[int, tuple[int, ...]], float] = {}

    def counts(self, child: int, parents: Sequence[int]) -> np.ndarray:
        return family_counts(self.X, self.w, self.sizes, child, sorted(parents))

    def __call__(self, child: int, parents: Sequence[int]) -> float:
        key = (child, tuple(sorted(parents)))
        s = self._cache.get(key)
        if s is None:
            s = local_score(self.kind, self.counts(child, key[1]), self.n, self.prior)
            self._cache[key] = s
        return s
