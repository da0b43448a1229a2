"""The kitchen domain (risotto, table setting): containers and amounts, food that is chopped and
cooks, stoves, refrigerator doors, recipes — registered with the generic layers through one hook.

A scenario says `domain = "kitchen"`; importing this package registers the kitchen's `Domain`
with `executive.hw.domain` (typed state, how it advances with time, the `kitchen` and `doors`
feature groups, the `recipe` goal field) and its behaviours (pour, stir, chop, turn on/off,
open/close) and predicates with `executive.skills.registry`.
"""

from __future__ import annotations

from executive.domains.kitchen import perception, recipes, state
from executive.domains.kitchen import skills as _skills  # noqa: F401  (registers the kitchen's behaviours)
from executive.hw import domain

KITCHEN = domain.register(domain.Domain(
    name=state.NAME,
    state=state.init,
    advance=state.advance,
    features={"kitchen": perception.features, "doors": perception.door_features},
    goals={"recipe": recipes.recipe_unmet},
    goal_values={"recipe": tuple(recipes.RECIPES)},
))
