"""The kitchen's perception feature groups: `kitchen` (contents, food, stoves, stirring) and `doors`."""

from __future__ import annotations

from executive.domains.kitchen.state import (active, amount, cooked_seconds, heat, show, since_addition, state,
                                             unit_of)
from executive.hw.world import World


def utensils(world: World) -> list[str]:
    """Containers that start empty (sauce pan, bowl): the ones whose contents perception reports."""
    return [o.name for o in world.scenario.objects if o.container and not o.contents]


def food_state(world: World, ingredient: str) -> str:
    k = state(world)
    spec = next((o for o in world.scenario.objects if ingredient in o.contents), None)
    need = spec.cook_time if spec else 0.0
    cooked = cooked_seconds(world, ingredient)
    where = [c for c, items in k.contents.items() if items.get(ingredient, 0) > 0]
    if need and cooked >= need:
        in_pan = [c for c in where if c in k.heated]
        return "cooked" if in_pan or not where else "set aside"
    if need and cooked > 0 and any(k.hot[c] for c in where):
        return "cooking"
    return "chopped" if k.chopped.get(ingredient) else "raw"


def features(world: World) -> dict[str, str | bool | int]:
    """`sauce pan olive oil` → `2 tbsp`, `mushrooms state` → `chopped`, `stove` → `on`, `stove holds`,
    `stirred since last addition`, `sauce pan heat` (cold / warming / hot: the pan) and `time since last
    addition` (nothing added / under a minute / a minute or more: the pan)."""
    if not active(world):
        return {}
    k = state(world)
    out: dict[str, str | bool | int] = {}
    for container in utensils(world):
        for ingredient in world.scenario.ingredients:
            out[f"{container} {ingredient}"] = show(amount(world, container, ingredient), unit_of(world, ingredient))
    for o in world.scenario.objects:
        for ingredient in o.contents:
            if o.choppable or o.cook_time:
                out[f"{ingredient} state"] = food_state(world, ingredient)
    # where each object rests, read once for every switch (support() reads poses and tests every fixture)
    resting = {n: world.support(n) for n in world.objects} if k.switches else {}
    for fixture, on in k.switches.items():
        out[fixture] = "on" if on else "off"
        held = [n for n, where in resting.items() if where == fixture]
        out[f"{fixture} holds"] = ", ".join(sorted(held)) or "nothing"
    if k.pan is not None:
        out["stirred since last addition"] = bool(k.stirred[k.pan])
        out[f"{k.pan} heat"] = heat(world, k.pan)
        out["time since last addition"] = since_addition(world, k.pan)
    return out


def door_features(world: World) -> dict[str, str | bool | int]:
    """Each refrigerator → `open` / `closed`, read from its door's hinge angle (open past
    `refrigerator.OPEN_THRESHOLD`, 45°: an arm fits through)."""
    if not active(world):
        return {}
    return {name: "open" if fridge.is_open() else "closed" for name, fridge in world.doors.items()}
