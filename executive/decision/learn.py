"""Algorithm 3.1: learn an influence diagram's structure and parameters from demonstrations.

Steps: encode the rows with the decision+value pair merged into one chance node (Figure 3.3);
search the feature DAG and the decision's parents (structure.py); count parameters with a
Dirichlet prior; with missing feature cells, alternate completion and search (structural EM)
until the structure stops changing, then run parameter EM to convergence; convert back into an
ID whose utility table is the merged node's weighted frequencies.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import numpy as np

from .data import Encoded, encode
from .diagram import InfluenceDiagram
from .em import available_case_theta, complete, em
from .scores import FamilyScorer, family_counts
from .structure import Reproduction, decision_parents, hill_climb, total_score

STRUCTURAL_EM_ROUNDS = 8


def _search(enc: Encoded, X: np.ndarray, w: np.ndarray, repro: Reproduction | None, *, max_parents: int,
            score: str, prior: float, reproduce: bool, order: Sequence[int] | None,
            chance: Mapping[int, tuple[int, ...]] | None = None):
    sizes = enc.sizes
    nf = len(enc.features)
    scorer = FamilyScorer(X, w, sizes, score, prior)
    if chance is None:
        chance = hill_climb(scorer, range(nf), max_parents=max_parents, order=order) if nf else {}
    dpar = decision_parents(scorer, range(nf), nf, max_parents=max_parents, reproduce=reproduce, repro=repro)
    structure = dict(chance)
    structure[nf] = dpar
    return structure, scorer


def _build(enc: Encoded, structure: Mapping[int, Sequence[int]], X: np.ndarray, w: np.ndarray,
           prior: float) -> InfluenceDiagram:
    sizes = enc.sizes
    nf = len(enc.features)
    counts = {}
    for i, f in enumerate(enc.features):
        ps = list(structure[i])
        shape = tuple(int(sizes[p]) for p in ps) + (int(sizes[i]),)
        counts[f] = family_counts(X, w, sizes, i, ps).reshape(shape)
    dps = list(structure[nf])
    dshape = tuple(int(sizes[p]) for p in dps) + (int(sizes[nf]),)
    dcounts = family_counts(X, w, sizes, nf, dps).reshape(dshape)
    names = enc.features
    return InfluenceDiagram(
        features=names, domains=dict(zip(names, enc.domains)), options=enc.options,
        parents={f: tuple(names[p] for p in structure[i]) for i, f in enumerate(names)},
        counts=counts, decision_parents=tuple(names[p] for p in dps), decision_counts=dcounts,
        prior=prior)


def learn(rows: Sequence[tuple], *, features: Sequence[str] | None = None, max_parents: int = 4,
          score: str = "bic", prior: float = 1.0, seed: int = 0, reproduce: bool = True,
          order: Sequence[str] | None = None,
          chance_parents: Mapping[str, Sequence[str]] | None = None) -> InfluenceDiagram:
    """Learn a diagram from (state, option) or (state, option, weight) rows.

    A feature value that is None or absent is missing (EM). `reproduce=False` gives plain
    score-based search (used to compare with other learners); `order` is a declared temporal
    order of features (arcs only from earlier to later). `seed` is accepted for API stability:
    the search is deterministic (ties go to the earlier feature in `features` order).
    `chance_parents` fixes the arcs among the features (only the decision's parents are
    searched): how features depend on each other is the world's, not an instructor's, so a
    policy reweighted for one instructor reuses the shared policy's feature graph.
    """
    del seed
    if max_parents < 0:
        raise ValueError("max_parents must be >= 0")
    enc = encode(rows, features)
    chance = None
    if chance_parents is not None:
        pos = {f: i for i, f in enumerate(enc.features)}
        try:
            chance = {pos[f]: tuple(sorted(pos[p] for p in chance_parents.get(f, ()))) for f in enc.features}
        except KeyError as e:
            raise ValueError(f"chance_parents names {e.args[0]!r}, which is not a feature") from None
    ord_idx = None
    if order is not None:
        pos = {f: i for i, f in enumerate(enc.features)}
        unknown = [f for f in order if f not in pos]
        if unknown or set(order) != set(enc.features):
            raise ValueError(f"order must list every feature exactly once; unknown {unknown}")
        ord_idx = [pos[f] for f in order]
    repro = Reproduction(enc.X, enc.w, enc.sizes) if reproduce else None
    kw = dict(max_parents=max_parents, score=score, prior=prior, reproduce=reproduce, order=ord_idx, chance=chance)
    if not enc.has_missing:
        structure, _ = _search(enc, enc.X, enc.w, repro, **kw)
        return _build(enc, structure, enc.X, enc.w, prior)
    nf = len(enc.features)
    structure: dict[int, tuple[int, ...]] = {i: () for i in range(nf + 1)}
    th = available_case_theta(enc.X, enc.w, enc.sizes, structure, prior)
    for _ in range(STRUCTURAL_EM_ROUNDS):
        Xe, we, _ = complete(enc.X, enc.w, enc.sizes, structure, th)
        new, _ = _search(enc, Xe, we, repro, **kw)
        th, _, _ = em(enc.X, enc.w, enc.sizes, new, prior, max_iter=20,
                      start=th if new == structure else None)
        if new == structure:
            break
        structure = new
    th, Xe, we = em(enc.X, enc.w, enc.sizes, structure, prior, start=th)
    return _build(enc, structure, Xe, we, prior)


def fit(rows: Sequence[tuple], *, parents: Mapping[str, Sequence[str]], decision_parents: Sequence[str],
        features: Sequence[str] | None = None, prior: float = 1.0) -> InfluenceDiagram:
    """Parameters only, for a given structure (EM when cells are missing)."""
    enc = encode(rows, features)
    pos = {f: i for i, f in enumerate(enc.features)}
    nf = len(enc.features)
    structure = {pos[f]: tuple(sorted(pos[p] for p in parents.get(f, ()))) for f in enc.features}
    structure[nf] = tuple(sorted(pos[p] for p in decision_parents))
    if enc.has_missing:
        _, Xe, we = em(enc.X, enc.w, enc.sizes, structure, prior)
    else:
        Xe, we = enc.X, enc.w
    return _build(enc, structure, Xe, we, prior)


def structure_score(rows: Sequence[tuple], parents: Mapping[str, Sequence[str]],
                    decision_parents: Sequence[str] | None = None, *, features: Sequence[str] | None = None,
                    score: str = "bic", prior: float = 1.0) -> float:
    """Score (natural log) of a structure on complete rows; the decision family only if given.

    Used to compare our search with other learners on the same data and domains.
    """
    enc = encode(rows, features)
    if enc.has_missing:
        raise ValueError("structure_score needs complete rows")
    pos = {f: i for i, f in enumerate(enc.features)}
    nf = len(enc.features)
    structure = {pos[f]: [pos[p] for p in parents.get(f, ())] for f in enc.features}
    if decision_parents is not None:
        structure[nf] = [pos[p] for p in decision_parents]
    scorer = FamilyScorer(enc.X, enc.w, enc.sizes, score, prior)
    return total_score(scorer, structure)

