"""The skill registry: one place that binds each SkillSpec to its planner and predicates.

A basis behaviour is one module (or one module per small family) that declares its spec and
decorates its planner with `@skill(SPEC)`; predicates are functions decorated with `@predicate`,
guards (conditions checked only in some worlds) with `@guard`. Registration checks that the parts
agree — every predicate and guard a spec names exists, every role it reads is one it binds, every
template fills from roles — and fails at import with a message that names the skill and what is
wrong, so a typo in a spec never surfaces as a KeyError in the middle of a demonstration.

Apart from the skills (BehaviorTree.CPP's factory, not its nodes): the registry knows nothing of
any skill, and `executive.skills.library` registers the generic ones; a domain registers its own.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import overload

from executive.hw.motion import Motion
from executive.hw.world import World
from executive.skills.bound import Bound, Verdict
from executive.skills.spec import ROLES, Condition, SkillSpec, placeholders
from executive.vocabulary import VERBS, State, Value

Predicate = Callable[[Bound], Verdict]
Guard = Callable[[World], bool]
Planner = Callable[[Bound], Motion]
#: effects no template can say: (bound roles, State before) → predicted feature values
Predictor = Callable[[Bound, State], dict[str, Value]]


class SkillDefinitionError(Exception):
    """A skill, predicate or guard that does not fit together (raised at import: a programming error)."""


@dataclass(frozen=True)
class Skill:
    spec: SkillSpec
    planner: Planner
    predict: Predictor | None = None
    module: str = ""

    @property
    def verb(self) -> str:
        return self.spec.verb


PREDICATES: dict[str, Predicate] = {}
GUARDS: dict[str, Guard] = {}
SKILLS: dict[str, Skill] = {}


def _origin(fn: Callable[..., object]) -> str:
    return f"{getattr(fn, '__module__', '?')}.{getattr(fn, '__qualname__', repr(fn))}"


@overload
def predicate(fn: Predicate) -> Predicate: ...
@overload
def predicate(*, name: str) -> Callable[[Predicate], Predicate]: ...


def predicate(fn: Predicate | None = None, *, name: str | None = None) -> Predicate | Callable[[Predicate], Predicate]:
    """Register a predicate under its function name (or `name`): `@predicate` / `@predicate(name=…)`."""

    def register(f: Predicate) -> Predicate:
        key = name or f.__name__
        old = PREDICATES.get(key)
        if old is not None and _origin(old) != _origin(f):
            raise SkillDefinitionError(f"predicate '{key}' is registered twice: {_origin(old)} and {_origin(f)}")
        PREDICATES[key] = f
        return f

    return register(fn) if fn is not None else register


def guard(name: str) -> Callable[[Guard], Guard]:
    """Register a guard: a condition with `when=name` is checked only where the guard holds."""

    def register(f: Guard) -> Guard:
        old = GUARDS.get(name)
        if old is not None and _origin(old) != _origin(f):
            raise SkillDefinitionError(f"guard '{name}' is registered twice: {_origin(old)} and {_origin(f)}")
        GUARDS[name] = f
        return f

    return register


def _check_condition(spec: SkillSpec, kind: str, cond: Condition) -> list[str]:
    where = f"{kind}condition {cond.predicate}"
    errors = []
    if cond.predicate not in PREDICATES:
        errors.append(f"{where}: no predicate '{cond.predicate}' is registered"
                      f" (register it with @predicate before the skill; known: {', '.join(sorted(PREDICATES))})")
    if cond.when is not None and cond.when not in GUARDS:
        errors.append(f"{where}: unknown guard '{cond.when}'; guards: {', '.join(sorted(GUARDS)) or 'none'}")
    bindable = set(spec.roles) | set(spec.optional_roles) | {"gripper", "support"}
    for role in cond.roles:
        if role not in bindable:
            errors.append(f"{where} reads role '{role}', which {spec.verb} does not bind (roles: {', '.join(sorted(bindable))})")
    for role in placeholders(cond.text):
        if role not in ROLES:
            errors.append(f"{where}: text uses '{{{role}}}', not a role ({', '.join(ROLES)})")
    return errors


def check_spec(spec: SkillSpec, predict: Predictor | None) -> list[str]:
    """Every way `spec` disagrees with the registry (empty: it agrees)."""
    errors = []
    if not spec.verb or spec.verb != spec.verb.strip().lower():
        errors.append(f"verb '{spec.verb}' must be lower-case words")
    for role in (*spec.roles, *spec.optional_roles):
        if role not in ROLES:
            errors.append(f"role '{role}' is not one of {', '.join(ROLES)}")
    if spec.verb not in VERBS and set(spec.roles) - {"object"}:
        errors.append(f"a new verb reads as '{spec.verb} OBJECT' or '{spec.verb}': it can bind only 'object',"
                      f" not {', '.join(r for r in spec.roles if r != 'object')} (other grammar lives in language.py)")
    for kind, conds in (("pre", spec.preconditions), ("post", spec.postconditions)):
        for cond in conds:
            errors += _check_condition(spec, kind, cond)
    for e in spec.effects:
        for text in (e.feature, e.value if isinstance(e.value, str) else ""):
            if "<" in text or any(r not in ROLES for r in placeholders(text)):
                errors.append(f"effect {e.feature} := {e.value}: templates fill only from roles"
                              f" ({', '.join(ROLES)}); say other effects in computed_effects and predict them")
    if spec.computed_effects and predict is None:
        errors.append(f"computed_effects says '{spec.computed_effects}' but no predict function is given")
    if predict is not None and not spec.computed_effects:
        errors.append("a predict function is given but computed_effects does not say what it predicts (docs)")
    return errors


def skill(spec: SkillSpec, *, predict: Predictor | None = None) -> Callable[[Planner], Planner]:
    """Bind `spec` to the decorated planner (and optional `predict`), checked now: `@skill(SPEC)`."""
    if not isinstance(spec, SkillSpec):
        what = getattr(spec, "__name__", repr(spec))
        raise SkillDefinitionError(f"@skill needs the skill's SkillSpec — @skill(SPEC) — got {what}: a planner"
                                   " without a spec cannot be registered")
    errors = check_spec(spec, predict)

    def register(planner: Planner) -> Planner:
        if not callable(planner):
            raise SkillDefinitionError(f"skill '{spec.verb}': @skill(SPEC) decorates the planner function")
        if errors:
            raise SkillDefinitionError(f"skill '{spec.verb}' ({_origin(planner)}) does not agree with the registry:\n  "
                                       + "\n  ".join(errors))
        old = SKILLS.get(spec.verb)
        if old is not None and _origin(old.planner) != _origin(planner):
            raise SkillDefinitionError(f"skill '{spec.verb}' is registered twice: {_origin(old.planner)} and"
                                       f" {_origin(planner)}")
        SKILLS[spec.verb] = Skill(spec, planner, predict, getattr(planner, "__module__", ""))
        return planner

    return register


def skill_for(verb: str) -> Skill:
    if verb not in SKILLS:
        raise KeyError(f"no basis behaviour for '{verb}'; implemented: {', '.join(SKILLS)}")
    return SKILLS[verb]


def spec_for(verb: str) -> SkillSpec:
    return skill_for(verb).spec
