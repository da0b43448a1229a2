"""Declarative skill descriptions: roles, preconditions, expected effects, postconditions as data.

A `SkillSpec` is what a basis behaviour promises, apart from how it moves (SkiROS2 style): it can
be checked, printed (`executive skills`, docs/pre_postconditions.md) and used to predict a step's
outcome without running the simulator. Each `Condition` names a predicate registered with
`executive.skills.registry` and the roles it reads; the predicate returns a human-readable reason
when it is false. `registry.skill()` binds a spec to its planner and checks, at import, that every
predicate, guard and role it names exists.
"""

from __future__ import annotations

import string
from collections.abc import Iterator
from dataclasses import dataclass, field

from executive.vocabulary import Value

#: the roles an instruction binds (object, relation, ref, amount, gripper) plus those a planner binds
#: while it plans: `gripper` once an arm is chosen, `support` — the surface an object will rest on
ROLES: tuple[str, ...] = ("object", "relation", "ref", "amount", "gripper", "support")


def placeholders(template: str) -> set[str]:
    """The `{role}` names a text template uses."""
    return {name for _, name, _, _ in string.Formatter().parse(template) if name}


def fill(template: str, bindings: dict[str, str | None]) -> str | None:
    """The template with its roles filled in, or None when one of them is unbound."""
    names = placeholders(template)
    if any(bindings.get(n) is None for n in names):
        return None
    return template.format(**{n: bindings[n] for n in names})


@dataclass(frozen=True)
class Condition:
    predicate: str  # a name registered with registry.predicate
    roles: tuple[str, ...] = ()  # which bound roles it tests: object, ref, gripper, relation, amount
    text: str = ""  # how it reads to a person: "the robot is at {object}"
    #: only checked when this guard (registry.guard) holds for the world, e.g. "move_required"
    when: str | None = None

    def describe(self, bindings: dict[str, str | None]) -> str:
        return self.text.format(**{k: (v if v is not None else "?") for k, v in bindings.items()})


@dataclass(frozen=True)
class Effect:
    """An expected change of one State feature: `feature` (and a text `value`) are templates over roles.

    After a successful step the executive predicts the State from the effects and compares the
    prediction with perception (`skills/effects.py`); an effect whose roles are unbound, or whose
    feature this world does not perceive, predicts nothing.
    """

    feature: str
    value: Value

    def predict(self, bindings: dict[str, str | None]) -> tuple[str, Value] | None:
        feature = fill(self.feature, bindings)
        if feature is None:
            return None
        if isinstance(self.value, str):
            value = fill(self.value, bindings)
            return None if value is None else (feature, value)
        return feature, self.value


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
    #: effects a template cannot say (amounts poured, food cooked): a sentence; the skill's
    #: `predict` function computes them
    computed_effects: str = ""

    def roles_text(self, none: str) -> str:
        """The roles, the optional ones marked; `none` when there are none."""
        text = ", ".join(self.roles) or none
        return text + (f" (optional: {', '.join(self.optional_roles)})" if self.optional_roles else "")

    def rows(self) -> Iterator[tuple[str, Condition | Effect | str]]:
        """What every rendering of a spec lists, in its order: ("pre" | "post", Condition) for the
        conditions, ("effect", Effect) for the templates, ("effect", text) for the computed effects."""
        for kind, conds in (("pre", self.preconditions), ("post", self.postconditions)):
            for c in conds:
                yield kind, c
        for e in self.effects:
            yield "effect", e
        if self.computed_effects:
            yield "effect", self.computed_effects

    def table(self) -> str:
        """The spec as a small text table (for `executive skills` and docs)."""
        lines = [f"{self.verb}: {self.summary}", f"  roles: {self.roles_text('-')}"]
        for kind, row in self.rows():
            if isinstance(row, Condition):
                when = f"   [when {row.when}]" if row.when else ""
                lines.append(f"  {kind:<5} {row.predicate}({', '.join(row.roles)}): {row.text}{when}")
            else:
                lines.append(f"  effect {row.feature} := {row.value}" if isinstance(row, Effect) else f"  effect {row}")
        return "\n".join(lines)
