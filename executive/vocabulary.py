"""The shared vocabulary: State, Instruction, SubtaskCall, Step.

Every layer speaks these types. They are deliberately small, immutable and JSON-friendly, so that
perception can produce them, skills can test them, diagrams can take them as evidence and the
library can store them without any layer knowing the others.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Union

from pydantic import BaseModel, ConfigDict, Field

Value = Union[str, bool, int]

#: verbs in their canonical text form, in the order the language lists them
VERBS: tuple[str, ...] = (
    "move to", "pick up", "put", "pour", "stir", "chop", "wait",
    "turn on", "turn off", "open", "close", "done",
)

#: the prepositions `put` takes; `down` takes no reference
PUT_RELATIONS: tuple[str, ...] = ("on", "in", "down", "left of", "right of")

GRIPPERS: tuple[str, ...] = ("left gripper", "right gripper")
#: the order a pick tries free grippers in when nothing says otherwise (the robot's right hand first)
GRASP_ORDER: tuple[str, ...] = ("right gripper", "left gripper")

#: a subtask call's syntax, `name(arg, ...)`: the one pattern language, decision and sessions share
CALL_RE = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\((.*)\)\s*$")


def canonical_json(obj: object) -> str:
    """The one way stored documents are written: sorted keys, no whitespace, UTF-8 text kept,
    no NaN; floats in Python's shortest round-trip form. Save → load → save is byte-identical,
    which is what lets the library version documents by content."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


#: the option that ends a task (or returns from a subtask); one spelling for every layer
DONE = "done"


class Outcome(StrEnum):
    """How an autonomous run ended (the `outcome` of `execute --json`; PROTOCOL.md).

    A StrEnum: its members *are* the public JSON strings, so `json.dumps` and comparisons with
    plain strings keep working while code gets a name the type checker knows.
    """

    SUCCESS = "success"
    NEEDS_HELP = "needs_help"
    FAILED = "failed"
    STOPPED = "stopped"
    RUNNING = "running"  # not finished yet (never in a final report)


class Status(StrEnum):
    """The result of one Step (an instruction the robot was given)."""

    SUCCESS = "success"
    FAILED = "failed"
    REFUSED = "refused"  # a bad command: its precondition failed, it never ran
    UNDONE = "undone"  # taken back by an undo or a correction


class Reason(StrEnum):
    """Why a run needs help or failed (`reason` in feedback and `execute --json`).

    `ambiguous` and `unknown_state` are also what a diagram answers instead of a choice.
    """

    AMBIGUOUS = "ambiguous"  # a tie between the best options
    UNKNOWN_STATE = "unknown_state"  # no evidence for this state
    PRECONDITION = "precondition"  # the chosen instruction's precondition failed
    MAX_STEPS = "max_steps"  # the run hit its step bound
    LOOP = "loop"  # a state revisited with the same choice within a run, or subtask calls in a cycle
    POSTCONDITION = "postcondition"  # a step ran, but its postcondition failed
    FAILED = "failed"  # a step failed with nothing more specific to say (e.g. it was halted)
    HALTED = "halted"  # a step's reason: stopped in motion by a pause, a stop or a correction
    LIBRARY = "library"  # feedback: the library cannot be written, so the robot is held


class ChosenBy(StrEnum):
    """Who chose a Step: an instructor, the task's diagram, or a subtask's diagram."""

    INSTRUCTOR = "instructor"
    DIAGRAM = "diagram"
    SUBTASK = "subtask"


class State(Mapping[str, Value]):
    """An immutable mapping feature → discrete value; hashable, ordered by feature name.

    Hashable so that a state can key a table (diagrams, counts); ordered so that its JSON and its
    printed form are stable across runs (determinism of records and of byte-identical saves).
    """

    __slots__ = ("_items", "_dict", "_hash")

    def __init__(self, data: Mapping[str, Value] | None = None, **kw: Value) -> None:
        merged = dict(data or {})
        merged.update(kw)
        for key, value in merged.items():
            if not isinstance(key, str):
                raise TypeError(f"state feature names must be strings, got {key!r}")
            if not isinstance(value, (str, bool, int)):
                raise TypeError(
                    f"state feature {key!r} has value {value!r} of type {type(value).__name__};"
                    " values must be str, bool or int (perception discretises)")
        self._items = tuple(sorted(merged.items()))
        self._dict = dict(self._items)
        self._hash = hash(self._items)

    def __getitem__(self, key: str) -> Value:
        return self._dict[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._dict)

    def __len__(self) -> int:
        return len(self._items)

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        if isinstance(other, State):
            return self._items == other._items
        if isinstance(other, Mapping):
            return self._dict == dict(other)
        return NotImplemented

    def __repr__(self) -> str:
        return f"State({self._dict!r})"

    def to_dict(self) -> dict[str, Value]:
        return dict(self._items)

    def replace(self, **changes: Value) -> "State":
        merged = dict(self._items)
        merged.update(changes)
        return State(merged)

    def with_features(self, changes: Mapping[str, Value]) -> "State":
        merged = dict(self._items)
        merged.update(changes)
        return State(merged)

    def diff(self, other: Mapping[str, Value]) -> dict[str, tuple[Value | None, Value | None]]:
        """Features whose value differs: name → (self's value, other's value)."""
        keys = set(self) | set(other)
        return {k: (self.get(k), other.get(k)) for k in sorted(keys) if self.get(k) != other.get(k)}


@dataclass(frozen=True)
class Instruction:
    """One imperative sentence: verb + object + optional relation + reference + amount/gripper.

    `text` prints the canonical form; `executive.language.parse` reads it back exactly.
    """

    verb: str
    obj: str | None = None
    relation: str | None = None  # on | in | down | left of | right of | into
    ref: str | None = None
    amount: str | None = None  # "2 tbsp", "1/2 cup", "all", "5 min", "30 s"
    gripper: str | None = None  # left gripper | right gripper

    @property
    def text(self) -> str:
        parts = [self.verb]
        if self.obj is not None:
            parts.append(self.obj)
        if self.relation is not None:
            parts.append(self.relation)
        if self.ref is not None:
            parts.append(self.ref)
        if self.amount is not None:
            parts.append(self.amount)
        if self.gripper is not None:
            parts.append(f"with {self.gripper}")
        return " ".join(parts)

    def __str__(self) -> str:
        return self.text

    @property
    def objects(self) -> tuple[str, ...]:
        """The world names this instruction refers to (object first, then reference)."""
        return tuple(x for x in (self.obj, self.ref) if x is not None)


@dataclass(frozen=True)
class SubtaskCall:
    """A call of a learned subtask with bound parameters: `fetch(mushrooms, cutting board)`."""

    name: str
    args: tuple[str, ...] = field(default_factory=tuple)

    @property
    def text(self) -> str:
        return f"{self.name}({', '.join(self.args)})"

    def __str__(self) -> str:
        return self.text


Option = Union[Instruction, SubtaskCall]

StepResult = Status  # the former name, kept for callers


class Step(BaseModel):
    """(state before, instruction, who chose it, result, state after) plus the seed's measures.

    A demonstration and an execution are both lists of Steps. `refused` steps are the seed's bad
    commands: recorded (they are measures) but never executed and never learned from.
    """

    model_config = ConfigDict(extra="forbid")

    index: int
    instruction: str
    chosen_by: ChosenBy = ChosenBy.INSTRUCTOR
    instructor: str | None = None
    result: Status = Status.SUCCESS
    reason: str | None = None
    state_before: dict[str, Value] = Field(default_factory=dict)
    state_after: dict[str, Value] = Field(default_factory=dict)
    retries: int = 0
    sim_time: float = 0.0  # simulated seconds the step took
    wall_time: float = 0.0  # wall seconds the step took
    started_at: float = 0.0  # unix time the step started
    parent: str | None = None  # the subtask call this step ran inside, if any

    @property
    def learnable(self) -> bool:
        """Only executed steps are evidence of what to do; refusals and undone steps are not."""
        return self.result in (Status.SUCCESS, Status.FAILED)
