"""The decision layer: influence diagrams learned from demonstrations (seed ch. 3, 4.1, 4.2.2).

Imports only numpy, scipy, networkx and the standard library; works on plain mappings of
feature → str | bool | int and on option texts, so it is usable without simulator or tree.

Modules, bottom up: data (encoding rows), scores, structure, em, inference, learn (Algorithm 3.1),
io (documents of one diagram), diagram (the ID), matching (Algorithm 4.2); abstraction (options
and features relative to a subtask's parameters), demonstration, identification (Algorithm 4.3),
naming, subtask, suggestions (5.6); policy (Frame, Choice, the Policy protocol, the call-stack
walk, FlatPolicy), policy_io (documents of a hierarchical policy), hierarchy (the hierarchical
policy at run time), learn_hierarchy (learning it), load (a stored policy of either kind).
"""

from .data import DECISION, VALUE
from .demonstration import Demonstration
from .diagram import Decision, InfluenceDiagram
from .hierarchy import HierarchicalPolicy
from .identification import Candidate, find_subtasks, histogram
from .learn import fit, learn, structure_score
from .learn_hierarchy import learn_policy
from .load import policy_from_json
from .matching import Matcher
from .policy import Action, Choice, FlatPolicy, Frame, Policy, resolve
from .subtask import Subtask
from .suggestions import SubtaskMatcher, Suggestion

__all__ = ["DECISION", "VALUE", "Action", "Candidate", "Choice", "Decision", "Demonstration", "FlatPolicy", "Frame",
           "HierarchicalPolicy", "InfluenceDiagram", "Matcher", "Policy", "Subtask", "SubtaskMatcher", "Suggestion",
           "find_subtasks", "fit", "histogram", "learn", "learn_policy", "policy_from_json", "resolve",
           "structure_score"]
