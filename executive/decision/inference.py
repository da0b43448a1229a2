"""Exact marginals over the feature BN by variable elimination (numpy einsum).

Only needed when a decision parent is missing from the state: then the decision marginalises
over it through the learned BN. Barren nodes (not ancestors of the query or the evidence) are
pruned first, which keeps the einsum small for the usual one-feature-missing case.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np


def ancestral_set(parents: Mapping[int, Sequence[int]], nodes: Sequence[int]) -> set[int]:
    out: set[int] = set()
    stack = list(nodes)
    while stack:
        n = stack.pop()
        if n not in out:
            out.add(n)
            stack.extend(parents[n])
    return out


def posterior(parents: Mapping[int, Sequence[int]], cpts: Mapping[int, np.ndarray],
              query: Sequence[int], evidence: Mapping[int, int]) -> np.ndarray | None:
    """P(query | evidence) as an array with one axis per query variable (in `query` order).

    Returns None when the evidence has probability zero under the model.
    """
    relevant = ancestral_set(parents, list(query) + list(evidence))
    operands: list = []
    for n in sorted(relevant):
        axes = list(parents[n]) + [n]
        table = cpts[n]
        index = tuple(evidence[a] if a in evidence else slice(None) for a in axes)
        table = table[index]
        kept = [a for a in axes if a not in evidence]
        operands.extend((table, kept))
    out = list(query)
    joint = np.einsum(*operands, out, optimize=len(operands) > 6)
    total = float(joint.sum())
    if not total > 0:
        return None
    return joint / total
