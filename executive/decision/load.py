"""A stored policy of either kind, read back: a hierarchical bundle or a single (flat) diagram."""

from __future__ import annotations

import json

from .diagram import InfluenceDiagram
from .hierarchy import HierarchicalPolicy
from .policy import FlatPolicy, Policy
from .policy_io import FORMAT


def policy_from_json(text: str, task: str | None = None) -> Policy:
    """The policy a stored document holds; a flat diagram needs the task's name."""
    try:
        kind = json.loads(text).get("format")
    except (json.JSONDecodeError, AttributeError) as e:
        raise ValueError(f"a stored policy must be a JSON object: {e}") from None
    if kind == FORMAT:
        return HierarchicalPolicy.from_json(text)
    if task is None:
        raise ValueError("a flat diagram needs the task name")
    return FlatPolicy(task, InfluenceDiagram.from_json(text))
