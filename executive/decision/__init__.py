"""The decision layer: influence diagrams learned from demonstrations (seed ch. 3, 4.1, 4.2.2).

Imports only numpy, scipy, networkx and the standard library; works on plain mappings of
feature → str | bool | int and on option texts, so it is usable without simulator or tree.
"""

from .diagram import DECISION, VALUE, Decision, InfluenceDiagram
from .learn import fit, learn, structure_score
from .matching import Matcher
from .hierarchy import HierarchicalPolicy, learn_policy
from .subtasks import Candidate, Demonstration, Subtask, SubtaskMatcher, Suggestion, find_subtasks, histogram

__all__ = ["DECISION", "VALUE", "Candidate", "Decision", "Demonstration", "HierarchicalPolicy", "InfluenceDiagram",
           "Matcher", "Subtask", "SubtaskMatcher", "Suggestion", "find_subtasks", "fit", "histogram", "learn",
           "learn_policy", "structure_score"]
