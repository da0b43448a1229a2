"""Expectation maximisation over rows with missing feature values.

A row with missing cells is expanded into every completion of its missing cells, weighted by
the completion's posterior under the current model. The expanded, weighted rows are complete
data: counting on them is the E-step's expected counts, so parameter fitting and the structure
search (structural EM) share one code path.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from itertools import product

import numpy as np

from .scores import family_counts

Families = Mapping[int, Sequence[int]]  # child → parents (the decision column is a child too)


def theta(X: np.ndarray, w: np.ndarray, sizes: np.ndarray, families: Families,
          prior: float) -> dict[int, np.ndarray]:
    """Dirichlet-smoothed conditional tables (q × r) from complete weighted rows."""
    out = {}
    for c, ps in families.items():
        counts = family_counts(X, w, sizes, c, ps)
        out[c] = _smooth(counts, prior)
    return out


def _smooth(counts: np.ndarray, prior: float) -> np.ndarray:
    a = counts + prior
    tot = a.sum(axis=1, keepdims=True)
    return np.where(tot > 0, a / np.where(tot > 0, tot, 1.0), 1.0 / counts.shape[1])


def available_case_theta(X: np.ndarray, w: np.ndarray, sizes: np.ndarray, families: Families,
                         prior: float) -> dict[int, np.ndarray]:
    """A starting point for EM: each family counted on the rows where it is fully observed."""
    out = {}
    for c, ps in families.items():
        cols = list(ps) + [c]
        ok = (X[:, cols] >= 0).all(axis=1)
        out[c] = _smooth(family_counts(X[ok], w[ok], sizes, c, ps), prior)
    return out


def _config(X: np.ndarray, sizes: np.ndarray, ps: Sequence[int]) -> np.ndarray:
    idx = np.zeros(len(X), dtype=np.int64)
    for p in ps:
        idx = idx * int(sizes[p]) + X[:, p]
    return idx


def complete(X: np.ndarray, w: np.ndarray, sizes: np.ndarray, families: Families,
             thetas: Mapping[int, np.ndarray]) -> tuple[np.ndarray, np.ndarray, float]:
    """E-step: (expanded rows, their weights, log-likelihood of the observed data)."""
    miss = X < 0
    if not miss.any():
        return X, w, float("nan")
    patterns, inv = np.unique(miss, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    xs, ws = [], []
    loglik = 0.0
    for k, pat in enumerate(patterns):
        rows = np.nonzero(inv == k)[0]
        Xr, wr = X[rows], w[rows]
        M = np.nonzero(pat)[0]
        if len(M) == 0:
            xs.append(Xr)
            ws.append(wr)
            continue
        combos = np.array(list(product(*[range(int(sizes[m])) for m in M])), dtype=np.int64)
        C = len(combos)
        Xe = np.repeat(Xr, C, axis=0)
        Xe[:, M] = np.tile(combos, (len(Xr), 1))
        logp = np.zeros(len(Xe))
        touched = set(M.tolist())
        with np.errstate(divide="ignore"):
            for c, ps in families.items():
                if c in touched or touched.intersection(ps):
                    logp += np.log(thetas[c][_config(Xe, sizes, ps), Xe[:, c]])
        logp = logp.reshape(len(Xr), C)
        top = logp.max(axis=1, keepdims=True)
        safe = np.isfinite(top)
        p = np.where(safe, np.exp(logp - np.where(safe, top, 0.0)), 1.0)
        z = p.sum(axis=1, keepdims=True)
        loglik += float((wr * (np.log(z[:, 0]) + np.where(safe[:, 0], top[:, 0], 0.0))).sum())
        xs.append(Xe)
        ws.append((wr[:, None] * p / z).ravel())
    return np.concatenate(xs), np.concatenate(ws), loglik


def em(X: np.ndarray, w: np.ndarray, sizes: np.ndarray, families: Families, prior: float, *,
       start: Mapping[int, np.ndarray] | None = None, tol: float = 1e-7,
       max_iter: int = 200) -> tuple[dict[int, np.ndarray], np.ndarray, np.ndarray]:
    """Parameters for a fixed structure; returns (tables, completed rows, their weights)."""
    th = dict(start) if start is not None else available_case_theta(X, w, sizes, families, prior)
    Xe, we = X, w
    for _ in range(max_iter):
        Xe, we, _ = complete(X, w, sizes, families, th)
        new = theta(Xe, we, sizes, families, prior)
        delta = max(float(np.abs(new[c] - th[c]).max()) for c in families)
        th = new
        if delta < tol:
            break
    Xe, we, _ = complete(X, w, sizes, families, th)
    return th, Xe, we
