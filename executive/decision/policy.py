"""Policies: what the Decide node asks. A narrow interface over the decision layer's diagrams.

The tree never sees a diagram: it asks `decide(state, stack)` and gets a `Choice` — run this
instruction, call this subtask, return from the current one, or ask for help (ambiguous /
unknown state). Corrections go back through `correct()`, which updates the right diagram
on-line (Algorithm 4.1) and says which diagram changed so the caller can store the new version.

`Policy` is the protocol every caller codes against (the Decide node, teaching sessions,
executions, the library commands): a flat policy and a hierarchical one answer the same
questions, so no caller needs to ask which kind it holds. `resolve()` is the one walk of the
subtask call stack (push on a call, pop on a return, until an instruction, the task's `done`
or a help request) that the Decide node, a selected subtask and the symbolic test worlds share.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Protocol, runtime_checkable

from executive.vocabulary import DONE, Reason

from .diagram import InfluenceDiagram
from .subtask import Subtask

#: how deep subtask calls may nest before the walk gives up (a call cycle, not a real task)
MAX_NESTING = 16


class Action(StrEnum):
    """What a `choice` asks the caller to do."""

    INSTRUCTION = "instruction"  # run this primitive instruction
    CALL = "call"  # push the called subtask's frame
    RETURN = "return"  # the subtask's `done`: pop its frame
    FINISH = "finish"  # the task's `done`


CHOICE = "choice"  # Choice.kind when the diagram chose (otherwise a Reason: ambiguous / unknown_state)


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
    kind: str  # CHOICE, or a Reason (ambiguous | unknown_state | loop)
    action: Action | None = None  # when kind == CHOICE
    text: str | None = None  # concrete option text (instruction, call, or "done")
    options: tuple[str, ...] = ()  # concrete tied options (ambiguous)
    diagram: str = ""
    utilities: dict[str, float] = field(default_factory=dict)

    @property
    def chosen(self) -> bool:
        return self.kind == CHOICE


@runtime_checkable
class Policy(Protocol):
    """What the Decide node, a teaching session and the library ask of a learned task."""

    task: str
    diagrams: dict[str, InfluenceDiagram]
    subtasks: dict[str, Subtask]
    #: the stored document's kind, "hierarchical" or "flat" (library metadata)
    kind: str

    def root(self) -> Frame: ...

    def decide(self, state: Mapping[str, Any], stack: Sequence[Frame]) -> Choice: ...

    def choices(self, stack: Sequence[Frame]) -> list[str]: ...

    def frame_for_call(self, call_text: str, stack: Sequence[Frame] = ()) -> Frame: ...

    def correct(self, state: Mapping[str, Any], stack: Sequence[Frame], new_text: str,
                wrong_text: str | None = None) -> list[str]: ...

    def library(self) -> dict[str, tuple[Subtask, InfluenceDiagram]]: ...

    def rename(self, old: str, new: str) -> None: ...

    def to_json(self) -> str: ...


def resolve(policy: Policy, state: Mapping[str, Any], stack: list[Frame], *,
            stop: Callable[[Choice], bool] | None = None, max_nesting: int = MAX_NESTING) -> Choice:
    """Walk the call stack from `stack[-1]` until something the caller must act on.

    Pushes a frame for every `call` and pops one for every `return` (both in place, so the
    caller's stack follows), and returns the first Choice that is an instruction, the task's
    `finish`, a help request (ambiguous / unknown_state), or one for which `stop` says so
    (checked before it is acted on). A subtask returning from the bottom frame of `stack` is
    returned as it is (the caller's own bottom: a selected subtask ending). More than
    `max_nesting` pushes without an instruction is a call cycle: kind `loop`.
    """
    for _ in range(max_nesting):
        choice = policy.decide(state, stack)
        if not choice.chosen or (stop is not None and stop(choice)):
            return choice
        if choice.action == Action.CALL:
            stack.append(policy.frame_for_call(choice.text or "", stack))
        elif choice.action == Action.RETURN:
            if len(stack) <= 1:
                return choice
            stack.pop()
        else:
            return choice
    return Choice(Reason.LOOP, diagram=stack[-1].diagram)


class FlatPolicy:
    """One diagram for the whole task: options are instruction texts and `done`."""

    kind = "flat"

    def __init__(self, task: str, diagram: InfluenceDiagram) -> None:
        self.task = task
        self.diagrams: dict[str, InfluenceDiagram] = {task: diagram}
        self.subtasks: dict[str, Subtask] = {}

    def root(self) -> Frame:
        return Frame(self.task)

    def decide(self, state: Mapping[str, Any], stack: Sequence[Frame]) -> Choice:
        frame = stack[-1]
        d = self.diagrams[frame.diagram].decide(state)
        if d.kind != CHOICE:
            return Choice(d.kind, options=tuple(d.options), diagram=frame.diagram, utilities=dict(d.utilities))
        action = (Action.FINISH if len(stack) == 1 else Action.RETURN) if d.option == DONE else Action.INSTRUCTION
        return Choice(CHOICE, action, d.option, (d.option,), frame.diagram, dict(d.utilities))

    def choices(self, stack: Sequence[Frame]) -> list[str]:
        """Every option the deciding diagram knows, concrete (what a help request can offer)."""
        return list(self.diagrams[stack[-1].diagram].options)

    def frame_for_call(self, call_text: str, stack: Sequence[Frame] = ()) -> Frame:
        raise KeyError(f"this task has no subtasks; '{call_text}' is not a known subtask")

    def correct(self, state: Mapping[str, Any], stack: Sequence[Frame], new_text: str,
                wrong_text: str | None = None) -> list[str]:
        """Update the deciding diagram so it chooses `new_text` here; returns the changed diagrams' names."""
        frame = stack[-1]
        self.diagrams[frame.diagram] = self.diagrams[frame.diagram].update(state, new_text, wrong_option=wrong_text)
        return [frame.diagram]

    def library(self) -> dict[str, tuple[Subtask, InfluenceDiagram]]:
        return {}

    def rename(self, old: str, new: str) -> None:
        raise KeyError(f"no subtask '{old}'; this task has no subtasks")

    def to_json(self) -> str:
        return self.diagrams[self.task].to_json()
