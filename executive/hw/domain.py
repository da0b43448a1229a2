"""The one hook through which a world family (a *domain*, e.g. the kitchen) extends the generic layers.

A scenario file names its domain (`domain = "kitchen"`); `load()` imports the module that
implements it — a name in `executive.domains` or any importable dotted module path — and that
module registers, at import:

- with this module: a `Domain` (its typed process state, how the state advances with simulated
  time and is shown after an undo, the perception feature groups it adds, the goal fields it
  judges), via `register()`;
- with `executive.skills.registry`: its predicates and skills (`@predicate`, `@skill`).

`hw/` never imports a domain by name: the only way in is this registry, so the generic world,
perception and skills know nothing of kitchens, and a new world family is one package.
"""

from __future__ import annotations

import copy
import importlib
import importlib.util
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

from executive.scenario import GENERIC_GROUPS

if TYPE_CHECKING:
    from executive.hw.world import World
    from executive.scenario import Goal, Scenario

#: built-in domains live here: `domain = "kitchen"` imports `executive.domains.kitchen`
BUILTIN_PACKAGE = "executive.domains"

FeatureValue = str | bool | int


class DomainError(ValueError):
    """A scenario names a domain that does not exist, or uses what its domain does not provide."""


class DomainState(Protocol):
    """A domain's symbolic process state (amounts, switches…): plain data, deep-copied by snapshots."""


@dataclass(frozen=True)
class Domain:
    """What a domain adds to a world. Every hook is optional; each receives the World.

    `state` builds the typed state when a world is created (None: this world needs none);
    `advance` brings it up to the world's simulated time (called before and after every step);
    `restored` re-poses bodies that show the state (a door) after an undo;
    `features` maps a feature-group name (as a scenario lists it in `features`) to the function
    that reports that group; `goals` maps a goal field (`recipe`) to its judge, which returns the
    unmet requirements as sentences; `goal_values` lists, per goal field, the values it accepts.
    """

    name: str
    state: Callable[[World], DomainState | None] = lambda world: None
    advance: Callable[[World], None] = lambda world: None
    restored: Callable[[World], None] = lambda world: None
    features: Mapping[str, Callable[[World], dict[str, FeatureValue]]] = field(default_factory=dict)
    goals: Mapping[str, Callable[[World, Goal], list[str]]] = field(default_factory=dict)
    goal_values: Mapping[str, tuple[str, ...]] = field(default_factory=dict)


DOMAINS: dict[str, Domain] = {}


def register(domain: Domain) -> Domain:
    """Called by a domain module at import. Registering a name twice is a programming error."""
    if domain.name in DOMAINS and DOMAINS[domain.name] is not domain:
        raise DomainError(f"domain '{domain.name}' is registered twice")
    DOMAINS[domain.name] = domain
    return domain


def _module_for(name: str) -> str:
    """`kitchen` → `executive.domains.kitchen` when that exists, else `name` as a module path."""
    builtin = f"{BUILTIN_PACKAGE}.{name}"
    if importlib.util.find_spec(BUILTIN_PACKAGE) is not None:
        try:
            if importlib.util.find_spec(builtin) is not None:
                return builtin
        except ModuleNotFoundError:
            pass
    return name


def builtin_names() -> list[str]:
    import pkgutil
    pkg = importlib.import_module(BUILTIN_PACKAGE)
    return sorted(m.name for m in pkgutil.iter_modules(pkg.__path__))


def load_named(name: str) -> Domain:
    """Import the domain `name` (it registers itself) and return it."""
    if name not in DOMAINS:
        module = _module_for(name)
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name is not None and module.startswith(exc.name):
                raise DomainError(f"unknown domain '{name}'; built-in domains: {', '.join(builtin_names())}"
                                  " (or an importable module that registers one)") from exc
            raise
        if name not in DOMAINS:
            # a module that only registers skills (a small extension) is a domain with no hooks
            register(Domain(name))
    return DOMAINS[name]


def load(scenario: Scenario) -> list[Domain]:
    """The scenario's domains, imported and checked against what the scenario uses."""
    domains = [load_named(n) for n in scenario.domain]
    groups = {g for d in domains for g in d.features}
    for group in scenario.features:
        if group not in GENERIC_GROUPS and group not in groups:
            raise DomainError(f"scenario {scenario.name}: feature group '{group}' is provided by none of its domains"
                              f" ({', '.join(scenario.domain) or 'none'}); generic groups: {', '.join(GENERIC_GROUPS)}"
                              + (f"; its domains add: {', '.join(sorted(groups))}" if groups else ""))
    for gname, goal in scenario.goals.items():
        for fieldname, value in goal.domain_fields().items():
            judges = [d for d in domains if fieldname in d.goals]
            if not judges:
                raise DomainError(f"scenario {scenario.name}: goals.{gname}.{fieldname} needs a domain that judges it;"
                                  f" its domains: {', '.join(scenario.domain) or 'none'}")
            allowed = [v for d in judges for v in d.goal_values.get(fieldname, ())]
            if allowed and value not in allowed:
                raise DomainError(f"scenario {scenario.name}: goals.{gname}.{fieldname}: unknown value '{value}';"
                                  f" valid: {', '.join(allowed)}")
    return domains


def copy_state(state: object) -> object:
    """Snapshots deep-copy a domain's state (it is plain data), so undo restores it exactly."""
    return copy.deepcopy(state)
