"""Encoding of (state, option[, weight]) rows into integer matrices.

Learning, scoring and EM all work on one integer matrix whose last column is the merged
decision node (Figure 3.3), so a decision family is scored exactly like a chance family.
Values keep their Python type (True, 1 and "1" are different values): domains are keyed by
(type, value) because ``True == 1`` and ``hash(True) == hash(1)``.
"""

from __future__ import annotations

import operator
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Union

import numpy as np

Value = Union[str, bool, int]

#: the decision node (and, merged with the value node, the data's last column) and the value node
DECISION = "action"
VALUE = "value"
#: utilities closer than this are a tie
TIE = 1e-9

_TYPE_RANK = {bool: 0, int: 1, str: 2}


def value_key(v: Value) -> tuple[Any, Value]:
    """A hashable key that keeps bool, int and str apart."""
    return (v.__class__, v)


def sort_key(v: Value) -> tuple[int, Any]:
    """Canonical order of a domain: bools, then ints, then strings."""
    try:
        return (_TYPE_RANK[v.__class__], v)
    except KeyError:
        raise TypeError(f"feature value {v!r} must be str, bool or int") from None


def check_value(name: str, v: Any) -> None:
    if v.__class__ not in _TYPE_RANK:
        raise TypeError(
            f"feature {name!r} has value {v!r} of type {type(v).__name__}; values must be str, bool or int")


@dataclass
class Encoded:
    """Rows as codes: X[:, :-1] features (-1 missing), X[:, -1] the option, w the weights."""

    features: tuple[str, ...]
    domains: tuple[tuple[Value, ...], ...]
    options: tuple[str, ...]
    X: np.ndarray
    w: np.ndarray

    @property
    def sizes(self) -> np.ndarray:
        return np.array([len(d) for d in self.domains] + [len(self.options)], dtype=np.int64)

    @property
    def has_missing(self) -> bool:
        return bool((self.X[:, :-1] < 0).any())


def split_row(row: Sequence[Any]) -> tuple[Mapping[str, Any], str, float]:
    if len(row) == 2:
        state, option = row
        weight = 1.0
    elif len(row) == 3:
        state, option, weight = row
    else:
        raise ValueError(f"a row is (state, option) or (state, option, weight), got {len(row)} items")
    if not isinstance(option, str) or not option:
        raise ValueError(f"an option is a non-empty text, got {option!r}")
    weight = float(weight)
    if not weight > 0 or not np.isfinite(weight):
        raise ValueError(f"a row weight must be a positive number, got {weight!r}")
    return state, option, weight


def encode(rows: Iterable[Sequence[Any]], features: Sequence[str] | None = None) -> Encoded:
    """Domains are the values seen in the data, in canonical order; options likewise (sorted).

    Column by column: each cell is numbered by first appearance of its (type, value) in one
    dictionary pass, then the numbers are mapped to the canonical order with one array lookup,
    so encoding costs one dictionary operation per cell.
    """
    rows = list(rows)
    if not rows:
        raise ValueError("cannot learn from no rows: give at least one (state, option)")
    weights = None
    if set(map(len, rows)) == {2}:  # the common (state, option) form, checked column-wise
        states, opts = (list(c) for c in zip(*rows))
        if set(map(type, opts)) != {str} or "" in set(opts):
            for r in rows:
                split_row(r)  # raises, naming the bad option
    else:
        parsed = [split_row(r) for r in rows]
        states = [st for st, _, _ in parsed]
        opts = [o for _, o, _ in parsed]
        weights = [wt for _, _, wt in parsed]
    chosen = features is not None
    if features is None:
        names: set[str] = set().union(*states)
        features = sorted(names)
    features = tuple(features)
    if len(set(features)) != len(features):
        raise ValueError("features must be distinct")
    columns, inv = _distinct_columns(states, opts, features)
    n_rows = len(opts)
    if inv is not None:
        opts = [o for _, o in inv[1]]
        inv = inv[0]
    n = len(opts)
    X = np.full((n, len(features) + 1), -1, dtype=np.int64)
    domains = []
    for i, f in enumerate(features):
        col = columns[i] if columns is not None else list(map(operator.methodcaller("get", f), states))
        kinds = set(map(type, col))
        if bool in kinds and int in kinds:
            # True == 1 as dictionary keys: number (type, value) pairs instead
            keys = [(v.__class__, v) for v in col]
        else:
            keys = col
        first = dict.fromkeys(keys)
        values = [k[1] if keys is not col else k for k in first]
        for v in values:
            if v is not None:
                check_value(f, v)
        dom = sorted((v for v in values if v is not None), key=sort_key)
        pos = {value_key(v): j for j, v in enumerate(dom)}
        code = {k: (-1 if v is None else pos[value_key(v)]) for k, v in zip(first, values)}
        X[:, i] = np.fromiter(map(code.__getitem__, keys), dtype=np.int64, count=len(keys))
        domains.append(tuple(dom))
    if not chosen and any(not d for d in domains):
        # a feature that is only ever None (missing) is no feature of the data
        keep = [i for i, d in enumerate(domains) if d] + [len(features)]
        X = X[:, keep]
        features = tuple(features[i] for i in keep[:-1])
        domains = [domains[i] for i in keep[:-1]]
    options = tuple(sorted(set(opts)))
    opt_index = {o: j for j, o in enumerate(options)}
    X[:, -1] = [opt_index[o] for o in opts]
    if inv is not None:
        X = X[inv]
    w = np.ones(n_rows) if weights is None else np.array(weights, dtype=float)
    return Encoded(features, tuple(domains), options, X, w)


def _distinct_columns(states: Sequence[Mapping[str, Any]], opts: Sequence[str], features: Sequence[str]):
    """(columns, None) of every row, or (columns, (inverse, distinct rows)) of the distinct
    (state, option) rows only, with each row's index among them: demonstrations repeat states
    a lot (2,000 sampled rows of ten variables hold ~700 distinct ones), and encoding costs a
    dictionary operation per cell. Rows are merged only where equal values are identical:
    a column whose values are of more than one type (True == 1) is encoded row by row.
    (None, None) when some state lacks a feature (then `get` reads each cell)."""
    try:  # every state has every feature (the usual case): all cells in one C-level pass
        if len(features) > 1:
            tuples = list(map(operator.itemgetter(*features), states))
        else:
            tuples = [tuple(map(operator.itemgetter(f), states)) for f in features]
            return tuples, None
    except KeyError:
        return None, None
    index: dict = {}
    number = index.setdefault
    inv = [number(key, len(index)) for key in zip(tuples, opts)]  # each row's distinct row, in one pass
    if len(index) == len(inv):
        return list(zip(*tuples)), None
    reps = list(index)
    columns = list(zip(*(t for t, _ in reps)))
    for i, col in enumerate(columns):
        kinds = set(map(type, col))
        kinds.discard(type(None))
        if kinds <= {str}:
            continue  # a text equals only the same text
        every = set(map(type, map(operator.itemgetter(i), tuples)))
        every.discard(type(None))
        if len(every) > 1:
            return list(zip(*tuples)), None
    return columns, (np.array(inv, dtype=np.int64), reps)
