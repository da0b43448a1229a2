"""Declarative skill descriptions: roles, preconditions, expected effects, postconditions as data.

Kept apart from the implementations (SkiROS2 style) so that conditions can be checked, printed
(`executive skills`) or used to predict a step's outcome without running the simulator.
Each condition names a predicate in `conditions.PREDICATES` and the roles it applies to; the
predicate returns a human-readable reason when it is false.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Condition:
    predicate: str  # key into conditions.PREDICATES
    roles: tuple[str, ...] = ()  # which bound roles it tests: object, ref, gripper, relation, amount
    text: str = ""  # how it reads to a person: "the robot is at {object}"
    #: only checked when the scenario says so (e.g. "move_required", "stacking:hanoi")
    when: str | None = None

    def describe(self, bindings: dict[str, str | None]) -> str:
        return self.text.format(**{k: (v if v is not None else "?") for k, v in bindings.items()})


@dataclass(frozen=True)
class Effect:
    """An expected change of one State feature: `feature` and `value` are templates over roles."""

    feature: str
    value: str


@dataclass(frozen=True)
class SkillSpec:
    verb: str
    roles: tuple[str, ...]
    preconditions: tuple[Condition, ...]
    effects: tuple[Effect, ...]
    postconditions: tuple[Condition, ...]
    summary: str = ""
    #: retries when a postcondition fails while the preconditions still hold
    retries: int = 3
    optional_roles: tuple[str, ...] = field(default_factory=tuple)

    def table(self) -> str:
        """The spec as a small text table (for `executive skills` and docs)."""
        lines = [f"{self.verb}: {self.summary}", f"  roles: {', '.join(self.roles) or '-'}"
                 + (f" (optional: {', '.join(self.optional_roles)})" if self.optional_roles else "")]
        for title, conds in (("pre", self.preconditions), ("post", self.postconditions)):
            for c in conds:
                when = f"   [when {c.when}]" if c.when else ""
                lines.append(f"  {title:<5} {c.predicate}({', '.join(c.roles)}): {c.text}{when}")
        for e in self.effects:
            lines.append(f"  effect {e.feature} := {e.value}")
        return "\n".join(lines)
