"""The influence diagram: feature chance nodes, one decision node, one value node.

The diagram keeps *weighted counts* (its sufficient statistics) rather than only probabilities,
so that an on-line correction (Algorithm 4.1) and a save/load cycle lose nothing. Tables are
derived: chance CPTs by counting with a symmetric Dirichlet prior; the utility of an option
given the decision's parents is its weighted frequency (no prior, so Figure 4.2(d) comes out
exactly 1.0/0.0). A parent configuration with no demonstration weight is *unknown*: its utility
row is uniform ("all options equally likely") and decide() reports it instead of guessing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import networkx as nx
import numpy as np

from . import io
from .data import DECISION, TIE, VALUE, Value, check_value, sort_key, value_key
from .inference import posterior


@dataclass(frozen=True, slots=True)
class Decision:
    """What MEU says at a state: a choice, a tie (ambiguous) or no evidence (unknown_state)."""

    kind: str
    option: str | None
    options: list[str] = field(default_factory=list)
    utilities: dict[str, float] = field(default_factory=dict)


def _normalise(counts: np.ndarray, prior: float) -> np.ndarray:
    c = counts + prior
    tot = c.sum(axis=-1, keepdims=True)
    r = counts.shape[-1]
    return np.where(tot > 0, c / np.where(tot > 0, tot, 1.0), 1.0 / r)


class InfluenceDiagram:
    """A learned task policy; immutable once built (update() returns a new diagram)."""

    def __init__(self, *, features: Sequence[str], domains: Mapping[str, Sequence[Value]],
                 options: Sequence[str], parents: Mapping[str, Sequence[str]],
                 counts: Mapping[str, np.ndarray], decision_parents: Sequence[str],
                 decision_counts: np.ndarray, prior: float = 1.0) -> None:
        self._features = tuple(features)
        if DECISION in self._features or VALUE in self._features:
            raise ValueError(f"feature names {DECISION!r} and {VALUE!r} are reserved for the decision and value nodes")
        self._domains = {f: tuple(domains[f]) for f in self._features}
        for f, dom in self._domains.items():
            for v in dom:
                check_value(f, v)
        self._options = tuple(options)
        if len(set(self._options)) != len(self._options) or not self._options:
            raise ValueError("options must be distinct and non-empty")
        self._parents = {f: tuple(parents.get(f, ())) for f in self._features}
        self._dparents = tuple(decision_parents)
        self.prior = float(prior)
        self._pos = {f: i for i, f in enumerate(self._features)}
        self._index = {f: {value_key(v): j for j, v in enumerate(d)} for f, d in self._domains.items()}
        self._counts = {}
        for f in self._features:
            shape = tuple(len(self._domains[p]) for p in self._parents[f]) + (len(self._domains[f]),)
            c = np.asarray(counts[f], dtype=float)
            if c.shape != shape:
                raise ValueError(f"counts of {f!r} have shape {c.shape}, expected {shape}")
            self._counts[f] = c
        dshape = tuple(len(self._domains[p]) for p in self._dparents) + (len(self._options),)
        dc = np.asarray(decision_counts, dtype=float)
        if dc.shape != dshape:
            raise ValueError(f"decision counts have shape {dc.shape}, expected {dshape}")
        self._dcounts = dc
        self._check_acyclic()
        self._cpts = {f: _normalise(self._counts[f], self.prior) for f in self._features}
        seen_w = dc.sum(axis=-1)
        self._seen = seen_w > 0
        self._utility = _normalise(dc, 0.0)
        self._pa_idx = {self._pos[f]: [self._pos[p] for p in self._parents[f]] for f in self._features}
        self._cpt_idx = {self._pos[f]: self._cpts[f] for f in self._features}
        self._build_lookup()

    # -- structure -------------------------------------------------------------------------
    def _check_acyclic(self) -> None:
        for f, ps in self._parents.items():
            for p in ps:
                if p not in self._pos:
                    raise ValueError(f"parent {p!r} of {f!r} is not a feature")
        # Kahn's algorithm: every feature must get removed once its parents are
        indegree = {f: len(ps) for f, ps in self._parents.items()}
        children: dict[str, list[str]] = {f: [] for f in self._features}
        for f, ps in self._parents.items():
            for p in ps:
                children[p].append(f)
        ready = [f for f, d in indegree.items() if d == 0]
        seen = 0
        while ready:
            f = ready.pop()
            seen += 1
            for c in children[f]:
                indegree[c] -= 1
                if indegree[c] == 0:
                    ready.append(c)
        if seen != len(self._features):
            raise ValueError("the feature graph has a cycle")
        for p in self._dparents:
            if p not in self._pos:
                raise ValueError(f"decision parent {p!r} is not a feature")

    @property
    def features(self) -> tuple[str, ...]:
        return self._features

    @property
    def options(self) -> tuple[str, ...]:
        return self._options

    @property
    def decision_parents(self) -> tuple[str, ...]:
        return self._dparents

    @property
    def domains(self) -> dict[str, tuple[Value, ...]]:
        return dict(self._domains)

    def parents(self, feature: str) -> tuple[str, ...]:
        return self._parents[feature]

    def counts(self, node: str) -> np.ndarray:
        """Weighted counts of a chance node or of the decision (`action`), axes (parents…, node)."""
        return (self._dcounts if node == DECISION else self._counts[node]).copy()

    def cpt(self, node: str) -> np.ndarray:
        """P(node | parents), axes (parents…, node); for `action` the utility table."""
        return (self._utility if node == DECISION else self._cpts[node]).copy()

    @property
    def graph(self) -> nx.DiGraph:
        """The ID: chance nodes, the decision, the value node (a leaf) as a networkx DiGraph."""
        g = nx.DiGraph()
        for f in self._features:
            g.add_node(f, kind="chance", domain=self._domains[f])
        g.add_node(DECISION, kind="decision", domain=self._options)
        g.add_node(VALUE, kind="value")
        for f, ps in self._parents.items():
            g.add_edges_from((p, f) for p in ps)
        g.add_edges_from((p, DECISION) for p in self._dparents)
        g.add_edges_from((p, VALUE) for p in self._dparents)
        g.add_edge(DECISION, VALUE)
        return g

    def to_bn(self) -> nx.DiGraph:
        """Figure 3.3: the decision+value pair as one chance node whose CPT holds the utilities."""
        g = nx.DiGraph()
        for f in self._features:
            g.add_node(f, kind="chance", domain=self._domains[f], cpt=self._cpts[f])
        g.add_node(DECISION, kind="merged", domain=self._options, cpt=self._utility)
        for f, ps in self._parents.items():
            g.add_edges_from((p, f) for p in ps)
        g.add_edges_from((p, DECISION) for p in self._dparents)
        return g

    def table(self, node: str) -> dict[tuple[Value, ...], dict[Value, float]]:
        """A readable table: parent values → {value or option: probability or utility}.

        For the decision only the configurations with demonstration evidence are listed.
        """
        if node == DECISION:
            ps, dom, arr = self._dparents, self._options, self._utility
        else:
            ps, dom, arr = self._parents[node], self._domains[node], self._cpts[node]
        out = {}
        for idx in np.ndindex(*arr.shape[:-1]):
            if node == DECISION and not self._seen[idx]:
                continue
            key = tuple(self._domains[p][i] for p, i in zip(ps, idx))
            out[key] = {v: float(arr[idx][k]) for k, v in enumerate(dom)}
        return out

    # -- solving ---------------------------------------------------------------------------
    def _decision_from_row(self, row: np.ndarray) -> tuple:
        best = float(row.max())
        tied = [o for o, u in zip(self._options, row) if u >= best - TIE]
        utils = tuple(float(u) for u in row)
        if len(tied) == 1:
            return ("choice", tied[0], tuple(tied), utils)
        return ("ambiguous", None, tuple(tied), utils)

    def _build_lookup(self) -> None:
        self._lookup: dict[tuple, tuple] = {}
        k = len(self._options)
        self._unknown = ("unknown_state", None, (), tuple([1.0 / k] * k))
        for idx in zip(*np.nonzero(self._seen)) if self._dparents else ([()] if self._seen else []):
            idx = tuple(int(i) for i in idx)
            key = tuple(value_key(self._domains[p][i]) for p, i in zip(self._dparents, idx))
            self._lookup[key] = self._decision_from_row(self._utility[idx])

    def _make(self, hit: tuple) -> Decision:
        return Decision(hit[0], hit[1], list(hit[2]), dict(zip(self._options, hit[3])))

    def decide(self, state: Mapping[str, Any]) -> Decision:
        """MEU at `state`; a table look-up when every decision parent is observed."""
        try:
            key = tuple([(v.__class__, v) for v in [state[p] for p in self._dparents]])
        except KeyError:
            return self._decide_partial(state)
        hit = self._lookup.get(key)
        if hit is not None:
            return self._make(hit)
        if any(v is None for _, v in key):
            return self._decide_partial(state)
        return self._make(self._unknown)

    def _decide_partial(self, state: Mapping[str, Any]) -> Decision:
        obs: dict[int, int] = {}
        for f in self._features:
            v = state.get(f)
            if v is None:
                continue
            j = self._index[f].get(value_key(v))
            if j is None:
                if f in self._dparents:
                    return self._make(self._unknown)
                continue  # a value never seen on a non-parent is no evidence
            obs[self._pos[f]] = j
        dpos = [self._pos[p] for p in self._dparents]
        missing = [p for p in dpos if p not in obs]
        index = tuple(obs[p] if p in obs else slice(None) for p in dpos)
        if not self._dcounts[index].sum() > 0:
            return self._make(self._unknown)
        post = posterior(self._pa_idx, self._cpt_idx, missing, obs)
        if post is None:
            return self._make(self._unknown)
        util = self._utility[index]  # axes: missing parents (in dpos order) …, option
        eu = np.tensordot(post, util, axes=(list(range(post.ndim)), list(range(post.ndim))))
        return self._make(self._decision_from_row(np.asarray(eu, dtype=float)))

    # -- sampling and update (Algorithm 4.1) -----------------------------------------------
    def _topological(self) -> list[str]:
        g = nx.DiGraph()
        g.add_nodes_from(self._features)
        for f, ps in self._parents.items():
            g.add_edges_from((p, f) for p in ps)
        return list(nx.lexicographical_topological_sort(g, key=self._pos.__getitem__))

    def sample_codes(self, n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Ancestral samples as codes (n × features) and option codes (-1 where unknown)."""
        rng = np.random.default_rng(seed)
        X = np.zeros((n, len(self._features)), dtype=np.int64)

        def draw(table: np.ndarray, ps: Sequence[str]) -> np.ndarray:
            idx = tuple(X[:, self._pos[p]] for p in ps)
            probs = table[idx] if ps else np.broadcast_to(table, (n, table.shape[-1]))
            cum = np.cumsum(probs, axis=1)
            u = rng.random(n)[:, None] * cum[:, -1:]
            return np.minimum((u >= cum).sum(axis=1), probs.shape[1] - 1)

        for f in self._topological():
            X[:, self._pos[f]] = draw(self._cpts[f], self._parents[f])
        y = draw(self._utility, self._dparents)
        seen = self._seen[tuple(X[:, self._pos[p]] for p in self._dparents)] if self._dparents \
            else np.full(n, bool(self._seen))
        y = np.where(seen, y, -1)
        return X, y

    def sample(self, n: int, seed: int = 0) -> list[tuple[dict[str, Value], str | None]]:
        """n samples (state, option); the option is None at states the diagram has no evidence for."""
        X, y = self.sample_codes(n, seed)
        rows = []
        for r in range(n):
            st = {f: self._domains[f][X[r, i]] for i, f in enumerate(self._features)}
            rows.append((st, self._options[y[r]] if y[r] >= 0 else None))
        return rows

    def _extended(self, state: Mapping[str, Any], option: str):
        """Domains/options grown by the correction's new values, counts zero-padded."""
        domains = {f: list(d) for f, d in self._domains.items()}
        for f in self._features:
            v = state.get(f)
            if v is not None:
                check_value(f, v)
                if value_key(v) not in self._index[f]:
                    domains[f] = sorted(domains[f] + [v], key=sort_key)
        options = sorted(set(self._options) | {option})

        def remap(arr: np.ndarray, axes: Sequence[tuple[Sequence, Sequence]]) -> np.ndarray:
            shape = tuple(len(new) for _, new in axes)
            out = np.zeros(shape)
            where = []
            for old, new in axes:
                pos = {value_key(v): i for i, v in enumerate(new)}
                where.append(np.array([pos[value_key(v)] for v in old], dtype=np.int64))
            out[np.ix_(*where)] = arr
            return out

        counts = {}
        for f in self._features:
            axes = [(self._domains[p], domains[p]) for p in self._parents[f]] + [(self._domains[f], domains[f])]
            counts[f] = remap(self._counts[f], axes)
        daxes = [(self._domains[p], domains[p]) for p in self._dparents] + [(self._options, options)]
        dcounts = remap(self._dcounts, daxes)
        return domains, options, counts, dcounts

    def update(self, state: Mapping[str, Any], new_option: str, wrong_option: str | None = None, *,
               n_samples: int | None = None, seed: int = 0, weight: float = 1.0) -> "InfluenceDiagram":
        """Algorithm 4.1: D ← Sample(ID) − I_incorrect + I_new, then re-fit; returns a new diagram.

        By default the "sample" is exact: the diagram's own weighted counts are the data it
        represents, so replacing the inconsistent samples at the corrected parent configuration
        (every option there other than `new_option`) by `new_option` changes the decision at that
        state and nowhere else. With `n_samples` the seed's Monte-Carlo version runs instead:
        n ancestral samples (scaled to the diagram's total weight) replace the counts, which is
        faithful to the text but can move near-tied decisions at other states.
        """
        if not isinstance(new_option, str) or not new_option:
            raise ValueError(f"a correction needs the new option text, got {new_option!r}")
        if wrong_option is not None and wrong_option not in self._options:
            raise ValueError(f"wrong option {wrong_option!r} is not an option of this diagram: {list(self._options)}")
        missing = [p for p in self._dparents if state.get(p) is None]
        if missing:
            raise ValueError(f"a correction's state must give the decision's parents; missing {missing}")
        domains, options, counts, dcounts = self._extended(state, new_option)
        index = {f: {value_key(v): j for j, v in enumerate(d)} for f, d in domains.items()}
        if n_samples is not None:
            counts, dcounts = self._resampled(domains, options, counts, dcounts, n_samples, seed)
        cfg = tuple(index[p][value_key(state[p])] for p in self._dparents)
        k = options.index(new_option)
        row = dcounts[cfg]
        total = float(row.sum())
        row[:] = 0.0
        row[k] = total + weight
        for f in self._features:
            fam = list(self._parents[f]) + [f]
            if all(state.get(x) is not None for x in fam):
                counts[f][tuple(index[x][value_key(state[x])] for x in fam)] += weight
        return InfluenceDiagram(features=self._features, domains=domains, options=options,
                                parents=self._parents, counts=counts, decision_parents=self._dparents,
                                decision_counts=dcounts, prior=self.prior)

    def _resampled(self, domains, options, counts, dcounts, n: int, seed: int):
        X, y = self.sample_codes(n, seed)
        keep = y >= 0
        X, y = X[keep], y[keep]
        total = float(self._dcounts.sum())
        w = total / max(len(X), 1)
        # sampled codes index the old domains; map them into the extended ones
        maps = {f: np.array([{value_key(v): i for i, v in enumerate(domains[f])}[value_key(v)]
                             for v in self._domains[f]], dtype=np.int64) for f in self._features}
        omap = np.array([options.index(o) for o in self._options], dtype=np.int64)
        cols = {f: maps[f][X[:, self._pos[f]]] for f in self._features}
        new_counts = {}
        for f in self._features:
            arr = np.zeros_like(counts[f])
            np.add.at(arr, tuple(cols[x] for x in list(self._parents[f]) + [f]), w)
            new_counts[f] = arr
        darr = np.zeros_like(dcounts)
        np.add.at(darr, tuple(cols[p] for p in self._dparents) + (omap[y],), w)
        return new_counts, darr

    # -- I/O (io.py) ------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return io.to_dict(self)

    def to_json(self) -> str:
        return io.to_json(self)

    @classmethod
    def from_dict(cls, obj: dict) -> "InfluenceDiagram":
        return cls(**io.arguments(obj))

    @classmethod
    def from_json(cls, text: str) -> "InfluenceDiagram":
        return cls(**io.arguments(io.loads(text)))

    def to_bifxml(self, informational: bool = True) -> str:
        return io.to_bifxml(self, informational=informational)

    def to_dot(self) -> str:
        return io.to_dot(self)

    def show(self) -> str:
        return io.show(self)

    def with_options(self, fn) -> "InfluenceDiagram":
        """The same diagram with each option text mapped through fn (options kept sorted): a
        subtask renamed in every call of it changes no decision."""
        mapped = [fn(o) for o in self._options]
        if mapped == list(self._options):
            return self
        if len(set(mapped)) != len(mapped):
            raise ValueError("renaming would merge two options")
        order = sorted(range(len(mapped)), key=lambda i: mapped[i])
        return InfluenceDiagram(features=self._features, domains=self._domains, options=[mapped[i] for i in order],
                                parents=self._parents, counts=self._counts, decision_parents=self._dparents,
                                decision_counts=self._dcounts[..., order], prior=self.prior)

    def __repr__(self) -> str:
        return (f"InfluenceDiagram(features={list(self._features)}, options={len(self._options)}, "
                f"decision_parents={list(self._dparents)})")
