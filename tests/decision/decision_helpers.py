"""Shared builders for the decision tests: random diagrams, fetch rows, pyAgrum loading."""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pyagrum as gum

from executive.decision import InfluenceDiagram


def fetch_rows(copies: int = 1) -> list[tuple[dict, str]]:
    """Figure 4.2: move to A, pick up A, move to B, done, over Feature/Graspable/Gripper State."""
    demo = [
        ({"Feature": "A", "Graspable": False, "Gripper State": "empty"}, "move to"),
        ({"Feature": "A", "Graspable": True, "Gripper State": "empty"}, "pick up"),
        ({"Feature": "B", "Graspable": False, "Gripper State": "full"}, "move to"),
        ({"Feature": "B", "Graspable": True, "Gripper State": "full"}, "done"),
    ]
    return demo * copies


def random_diagram(seed: int, n_features: int = 5, n_options: int = 3, max_parents: int = 2,
                   n_dparents: int = 2, unseen: float = 0.0) -> InfluenceDiagram:
    """A random DAG over features (arcs from earlier to later) with random positive counts."""
    rng = np.random.default_rng(seed)
    names = [f"f{i}" for i in range(n_features)]
    domains = {f: [f"v{j}" for j in range(int(rng.integers(2, 4)))] for f in names}
    parents = {}
    for i, f in enumerate(names):
        k = int(rng.integers(0, min(i, max_parents) + 1))
        parents[f] = sorted(rng.choice(names[:i], size=k, replace=False).tolist()) if k else []
    counts = {}
    for f in names:
        shape = tuple(len(domains[p]) for p in parents[f]) + (len(domains[f]),)
        counts[f] = rng.gamma(1.0, 5.0, size=shape)
    dparents = sorted(rng.choice(names, size=n_dparents, replace=False).tolist())
    options = [f"option {k}" for k in range(n_options)]
    dshape = tuple(len(domains[p]) for p in dparents) + (n_options,)
    dcounts = rng.gamma(1.0, 5.0, size=dshape)
    if unseen:
        mask = rng.random(dshape[:-1]) < unseen
        dcounts[mask] = 0.0
    return InfluenceDiagram(features=names, domains=domains, options=options, parents=parents,
                            counts=counts, decision_parents=dparents, decision_counts=dcounts, prior=0.5)


def load_pyagrum_id(diagram: InfluenceDiagram, informational: bool = True) -> gum.InfluenceDiagram:
    fd, path = tempfile.mkstemp(suffix=".bifxml")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(diagram.to_bifxml(informational=informational))
        return gum.loadID(path)
    finally:
        os.unlink(path)


def pyagrum_solve(pid: gum.InfluenceDiagram, evidence: dict) -> tuple[float, str, dict[str, float]]:
    """(MEU, optimal option, expected utility of each option) from ShaferShenoyLIMIDInference."""
    ie = gum.ShaferShenoyLIMIDInference(pid)
    ie.setEvidence({k: str(v) for k, v in evidence.items()})
    ie.makeInference()
    meu = ie.MEU()["mean"]
    var = pid.variableFromName("action")
    eu = ie.posteriorUtility("action")
    labels = [var.label(i) for i in range(var.domainSize())]
    utils = {lab: float(eu[{"action": lab}]) for lab in labels}
    pol = ie.optimalDecision("action")
    at = {k: str(v) for k, v in evidence.items() if k in pol.names}
    best = max(labels, key=lambda lab: float(pol[dict(at, action=lab)]))
    return meu, best, utils
