"""An instruction's roles bound to world names: what predicates, planners and effects read."""

from __future__ import annotations

from dataclasses import dataclass, field

from executive.hw.world import World
from executive.vocabulary import Instruction, State

Verdict = tuple[bool, str]


class Unbound(LookupError):
    """A predicate or planner read a role the instruction does not bind (a spec bug, not bad input)."""


@dataclass(frozen=True)
class Before:
    """The world when the preconditions passed: postconditions and effects compare with it."""

    time: float
    state: State
    #: each domain's process state, deep-copied (e.g. the kitchen's contents before a pour)
    domain: dict[str, object] = field(default_factory=dict)


@dataclass
class Bound:
    """An instruction's roles bound to world names, plus the world to test them on."""

    world: World
    object: str | None = None
    ref: str | None = None
    relation: str | None = None
    gripper: str | None = None  # "left gripper" / "right gripper" once chosen
    amount: str | None = None
    #: the surface the object will rest on (a fixture, or the object it goes on); set by a planner
    support: str | None = None
    before: Before | None = None

    @classmethod
    def of(cls, world: World, instruction: Instruction) -> "Bound":
        return cls(world, object=instruction.obj, ref=instruction.ref, relation=instruction.relation,
                   gripper=instruction.gripper, amount=instruction.amount)

    # typed access: a role a spec declares is bound; reading one that is not is a spec bug
    def _need(self, role: str) -> str:
        value = getattr(self, role)
        if value is None:
            raise Unbound(f"role '{role}' is not bound for this instruction")
        return value

    @property
    def obj(self) -> str:
        return self._need("object")

    @property
    def reference(self) -> str:
        return self._need("ref")

    @property
    def quantity(self) -> str:
        return self._need("amount")

    @property
    def arm(self) -> str | None:
        return self.gripper.split(" ")[0] if self.gripper else None

    @property
    def start(self) -> Before:
        if self.before is None:
            raise Unbound("the step has not started: no 'before' record")
        return self.before

    def as_dict(self) -> dict[str, str | None]:
        return {"object": self.object, "ref": self.ref, "relation": self.relation,
                "gripper": self.gripper, "amount": self.amount, "support": self.support}
