"""A learned, parametrised subtask: its template, its primitive pattern and how it sees states."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .abstraction import Abstraction


@dataclass(frozen=True)
class Subtask:
    """A learned, parametrised subtask: what it does (template) and how it sees states (abstraction).

    `template` is written over its parameters and may call shorter subtasks (`fetch(A, B)`,
    `put A on B`); `flat` is the same work in primitive instructions, which is what a live
    demonstration is matched against. `owned` are the context features it determines (the
    robot's place, its grippers): its callers do not see them (see hierarchy.py); `hidden` are
    the features its own view leaves out because the subtasks it calls own them.
    """

    name: str
    params: tuple[str, ...]
    template: tuple[str, ...]
    flat: tuple[str, ...]
    abstraction: "Abstraction"
    owned: tuple[str, ...] = ()
    hidden: tuple[str, ...] = ()

    @property
    def signature(self) -> str:
        return f"{self.name}({', '.join(self.params)})"

    def call(self, args: Sequence[str]) -> str:
        return f"{self.name}({', '.join(args)})"

    def view(self, state: Mapping[str, Any], binding: Mapping[str, str]) -> dict[str, Any]:
        rel = self.abstraction.relative(state, binding)
        for f in self.hidden:
            rel.pop(f, None)
        return rel

    def to_dict(self) -> dict:
        return {"name": self.name, "params": list(self.params), "template": list(self.template),
                "flat": list(self.flat), "abstraction": self.abstraction.to_dict(),
                "owned": list(self.owned), "hidden": list(self.hidden)}

    @classmethod
    def from_dict(cls, obj: Mapping) -> "Subtask":
        return cls(obj["name"], tuple(obj["params"]), tuple(obj["template"]), tuple(obj["flat"]),
                   Abstraction.from_dict(obj["abstraction"]), tuple(obj["owned"]), tuple(obj["hidden"]))
