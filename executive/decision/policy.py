"""Policies: what the Decide node asks. A narrow interface over the decision layer's diagrams.

The tree never sees a diagram: it asks `decide(state, stack)` and gets a `Choice` — run this
instruction, call this subtask, return from the current one, or ask for help (ambiguous /
unknown state). Corrections go back through `correct()`, which updates the right diagram
on-line (Algorithm 4.1) and says which diagram changed so the caller can store the new version.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from executive.decision.diagram import InfluenceDiagram

DONE = "done"


@dataclass(frozen=True)
class Frame:
    """One level of the call stack: which diagram decides, with which parameter binding."""

    diagram: str
    binding: tuple[tuple[str, str], ...] = ()
    call: str | None = None  # the subtask call text that opened this frame (None: the task itself)

    @property
    def bound(self) -> dict[str, str]:
        return dict(self.binding)


@dataclass(frozen=True)
class Choice:
    kind: str  # choice | ambiguous | unknown_state
    action: str | None = None  # instruction | call | return | finish  (when kind == choice)
    text: str | None = None  # concrete option text (instruction, call, or "done")
    options: tuple[str, ...] = ()  # concrete tied options (ambiguous)
    diagram: str = ""
    utilities: dict[str, float] = field(default_factory=dict)


class FlatPolicy:
    """One diagram for the whole task: options are instruction texts and `done`."""

    def __init__(self, task: str, diagram: InfluenceDiagram) -> None:
        self.task = task
        self.diagrams: dict[str, InfluenceDiagram] = {task: diagram}

    def root(self) -> Frame:
        return Frame(self.task)

    def decide(self, state: Mapping, stack: list[Frame]) -> Choice:
        frame = stack[-1]
        d = self.diagrams[frame.diagram].decide(state)
        if d.kind != "choice":
            return Choice(d.kind, options=tuple(d.options), diagram=frame.diagram, utilities=dict(d.utilities))
        action = ("finish" if len(stack) == 1 else "return") if d.option == DONE else "instruction"
        return Choice("choice", action, d.option, (d.option,), frame.diagram, dict(d.utilities))

    def choices(self, stack: list[Frame]) -> list[str]:
        """Every option the deciding diagram knows, concrete (what a help request can offer)."""
        return list(self.diagrams[stack[-1].diagram].options)

    def frame_for_call(self, call_text: str, stack: list[Frame]) -> Frame:
        raise KeyError(f"this task has no subtasks; '{call_text}' is not a known subtask")

    def correct(self, state: Mapping, stack: list[Frame], new_text: str,
                wrong_text: str | None = None) -> list[str]:
        """Update the deciding diagram so it chooses `new_text` here; returns the changed diagrams' names."""
        frame = stack[-1]
        self.diagrams[frame.diagram] = self.diagrams[frame.diagram].update(state, new_text, wrong_option=wrong_text)
        return [frame.diagram]


def policy_from_json(text: str, task: str | None = None):
    """A stored policy of either kind: a hierarchical bundle or a single (flat) diagram."""
    import json
    kind = json.loads(text).get("format")
    if kind == "executive.hierarchical-policy":
        from executive.decision.hierarchy import HierarchicalPolicy
        return HierarchicalPolicy.from_json(text)
    if task is None:
        raise ValueError("a flat diagram needs the task name")
    return FlatPolicy(task, InfluenceDiagram.from_json(text))
