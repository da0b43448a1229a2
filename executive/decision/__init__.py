"""The decision layer: influence diagrams learned from demonstrations (seed ch. 3, 4.1, 4.2.2).

Imports only numpy, scipy, networkx and the standard library; works on plain mappings of
feature → str | bool | int and on option texts, so it is usable without simulator or tree.
"""

from .diagram import DECISION, VALUE, Decision, InfluenceDiagram
from .learn import fit, learn, structure_score
from .matching import Matcher

__all__ = ["DECISION", "VALUE", "Decision", "InfluenceDiagram", "Matcher", "fit", "learn", "structure_score"]
