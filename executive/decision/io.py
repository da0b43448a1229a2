"""Canonical JSON, pyAgrum BIFXML, Graphviz dot and the Figure 4.2(d)-style text view.

Below the diagram class: these functions read a diagram through its public accessors and
`arguments()` turns a JSON document into the constructor's keyword arguments, so diagram.py
can import this module without a circle (its to_json/from_json/... methods delegate here).

The JSON holds the weighted counts (the sufficient statistics), not derived probabilities, so
load → decide is identical and load → update continues where the saved diagram left off. It is
canonical: keys sorted, no whitespace, floats in shortest round-trip form, so save/load/save is
byte-identical. Values keep their JSON type (true, 1 and "1" stay distinct).
"""

from __future__ import annotations

import json
from typing import Any
from xml.sax.saxutils import escape

import numpy as np

from executive.vocabulary import canonical_json

from .data import DECISION, VALUE

FORMAT = "executive.influence-diagram"
VERSION = 1


def _flat(arr: np.ndarray) -> list[float]:
    return [float(x) for x in np.asarray(arr, dtype=float).ravel()]


def to_dict(d: Any) -> dict:
    return {
        "format": FORMAT,
        "version": VERSION,
        "prior": d.prior,
        "features": [
            {"name": f, "domain": list(d.domains[f]), "parents": list(d.parents(f)),
             "counts": _flat(d.counts(f))}
            for f in d.features
        ],
        "decision": {"name": DECISION, "options": list(d.options),
                     "parents": list(d.decision_parents), "counts": _flat(d.counts(DECISION))},
        "value": {"name": VALUE},
    }


def to_json(d: Any) -> str:
    return canonical_json(to_dict(d))


def arguments(obj: dict) -> dict[str, Any]:
    """The InfluenceDiagram constructor's keyword arguments for a JSON document (checked)."""
    if obj.get("format") != FORMAT:
        raise ValueError(f"not an influence diagram document (format {obj.get('format')!r}, expected {FORMAT!r})")
    if obj.get("version") != VERSION:
        raise ValueError(f"influence diagram format version {obj.get('version')!r} is not supported (this reads {VERSION})")
    feats = obj["features"]
    domains = {f["name"]: f["domain"] for f in feats}
    parents = {f["name"]: f["parents"] for f in feats}
    counts = {}
    for f in feats:
        shape = tuple(len(domains[p]) for p in f["parents"]) + (len(f["domain"]),)
        counts[f["name"]] = np.array(f["counts"], dtype=float).reshape(shape)
    dec = obj["decision"]
    dshape = tuple(len(domains[p]) for p in dec["parents"]) + (len(dec["options"]),)
    return dict(
        features=[f["name"] for f in feats], domains=domains, options=dec["options"], parents=parents,
        counts=counts, decision_parents=dec["parents"],
        decision_counts=np.array(dec["counts"], dtype=float).reshape(dshape), prior=obj["prior"])


def loads(text: str, what: str = "influence diagram") -> dict:
    """Parse a stored document, with an error that says which kind of document was malformed."""
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{what} JSON is malformed: {e}") from None
    if not isinstance(obj, dict):
        raise ValueError(f"{what} JSON must be an object, got {type(obj).__name__}")
    return obj


def _label(v) -> str:
    return str(v)


def _variable(kind: str, name: str, labels: list[str]) -> str:
    outs = "".join(f"\t<OUTCOME>{escape(x)}</OUTCOME>\n" for x in labels)
    fast = f"{name}{{{'|'.join(labels)}}}"
    return (f'<VARIABLE TYPE="{kind}">\n\t<NAME>{escape(name)}</NAME>\n'
            f"\t<PROPERTY>fast = {escape(fast)}</PROPERTY>\n{outs}</VARIABLE>\n")


def _definition(name: str, given: list[str], table: np.ndarray | None) -> str:
    g = "".join(f"\t<GIVEN>{escape(p)}</GIVEN>\n" for p in given)
    t = "" if table is None else "\t<TABLE>" + " ".join(repr(float(x)) for x in table.ravel()) + "</TABLE>\n"
    return f"<DEFINITION>\n\t<FOR>{escape(name)}</FOR>\n{g}{t}</DEFINITION>\n"


def to_bifxml(d: Any, informational: bool = True) -> str:
    """pyAgrum's BIFXML influence diagram (`pyagrum.loadID`).

    `informational=True` draws the decision's parents as information arcs (the seed's picture:
    the features are observed when deciding). With False, only the value node depends on them,
    which is what decide() computes when a parent is missing: the decision marginalises over it.
    The value node's table is the utility table; unseen configurations are uniform.
    """
    parts = ['<?xml version="1.0" ?>\n<BIF VERSION="0.3">\n<NETWORK>\n']
    for f in d.features:
        parts.append(_variable("nature", f, [_label(v) for v in d.domains[f]]))
    parts.append(_variable("decision", DECISION, list(d.options)))
    parts.append(_variable("utility", VALUE, ["0"]))
    for f in d.features:
        parts.append(_definition(f, list(d.parents(f)), d.cpt(f)))
    parts.append(_definition(DECISION, list(d.decision_parents) if informational else [], None))
    parts.append(_definition(VALUE, list(d.decision_parents) + [DECISION], d.cpt(DECISION)))
    parts.append("</NETWORK>\n</BIF>\n")
    return "".join(parts)


def _q(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_dot(d: Any) -> str:
    lines = ["digraph influence_diagram {", "  rankdir=LR;"]
    for f in d.features:
        lines.append(f"  {_q(f)} [shape=ellipse];")
    lines.append(f"  {_q(DECISION)} [shape=box];")
    lines.append(f"  {_q(VALUE)} [shape=diamond];")
    for f in d.features:
        for p in d.parents(f):
            lines.append(f"  {_q(p)} -> {_q(f)};")
    for p in d.decision_parents:
        lines.append(f"  {_q(p)} -> {_q(DECISION)};")
        lines.append(f"  {_q(p)} -> {_q(VALUE)};")
    lines.append(f"  {_q(DECISION)} -> {_q(VALUE)};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _num(x: float) -> str:
    s = f"{x:.4f}".rstrip("0")
    return s + "0" if s.endswith(".") else s


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(header)]
    fmt = "  ".join("{:<%d}" % w for w in widths)
    return [fmt.format(*header).rstrip()] + [fmt.format(*r).rstrip() for r in rows]


def show(d: Any) -> str:
    """Structure, then each table listing its non-zero entries, as in Figure 4.2(d)."""
    out = ["Structure"]
    for f in d.features:
        ps = d.parents(f)
        out.append(f"  chance   {f}" + (f" | {', '.join(ps)}" if ps else "")
                   + f"  {{{', '.join(_label(v) for v in d.domains[f])}}}")
    out.append(f"  decision {DECISION}" + (f" | {', '.join(d.decision_parents)}" if d.decision_parents else "")
               + f"  {{{', '.join(d.options)}}}")
    out.append(f"  value    {VALUE} | {', '.join(list(d.decision_parents) + [DECISION])}")
    for f in d.features:
        ps = list(d.parents(f))
        rows = [[_label(v) for v in key] + [_label(val), _num(p)]
                for key, dist in d.table(f).items() for val, p in dist.items() if p > 0]
        out += ["", f"{f}" + (f" | {', '.join(ps)}" if ps else "")]
        out += _table(ps + [f, "Value"], rows)
    ps = list(d.decision_parents)
    rows = [[_label(v) for v in key] + [o, _num(u)]
            for key, dist in d.table(DECISION).items() for o, u in dist.items() if u > 0]
    out += ["", f"{VALUE} | {', '.join(ps + [DECISION])}"]
    out += _table(ps + ["Action", "Value"], rows)
    return "\n".join(out) + "\n"
