"""Symbolic kitchen process state: what each container holds, chopping, cooking, stove, doors, log.

Amounts, chopped/cooked food and switches are not physical poses, so they live in `world.extra`
(snapshots deep-copy it: undo restores them exactly). Quantities are exact fractions of a
tablespoon (1 cup = 16 tbsp) so that four half-cup pours make exactly two cups.

Cooking is accounted lazily: `sync()` credits the simulated time since the last sync to the food in
every container that was hot (on a stove that is on) at that sync, then re-reads which containers
are hot. Skills sync before and after they act, and heat only changes inside skills, so the
credit is exact at every skill boundary. Every pour, stir, chop, switch and heat change is appended
to an event log, which the recipe goal (`recipe.py`) reads to judge the order of what happened.
"""

from __future__ import annotations

from fractions import Fraction

from executive.language import amount_value

TBSP_PER_CUP = 16
KEY = "kitchen"


def active(world) -> bool:
    return KEY in world.extra


def init(world) -> None:
    """Give the world its kitchen state if its scenario has containers, switches or doors."""
    sc = world.scenario
    containers = [o for o in sc.objects if o.container]
    switches = [f.name for f in sc.fixtures if f.kind == "stove"]
    doors = [f.name for f in sc.fixtures if f.kind == "refrigerator"]
    if not (containers or switches or doors):
        return
    world.extra[KEY] = {
        "contents": {o.name: {i: to_tbsp(a) for i, a in o.contents.items()} for o in containers},
        "chopped": {},
        "cooked": {},
        "switches": {name: False for name in switches},
        "doors": {name: False for name in doors},
        "hot": {o.name: False for o in containers},
        "heated": [],  # containers that have been hot at some time (pans, not bowls)
        "stirred": {o.name: False for o in containers},
        "log": [],
        "synced": world.sim_time,
        # the pot the recipe cooks in: the empty container that starts on a stove (else the first empty one)
        "pan": next((o.name for o in containers if not o.contents and sc.fixture(o.on).kind == "stove"),
                    next((o.name for o in containers if not o.contents), None)),
    }


def state(world) -> dict:
    return world.extra[KEY]


# -- units ----------------------------------------------------------------------------------------
def to_tbsp(amount: str) -> Fraction:
    """'1/2 cup' → 8, '2 tbsp' → 2 (exact); 'all' is not a measured amount."""
    if amount == "all" or amount_value(amount) is None:
        raise ValueError("'all' is not a measured amount")
    qty, unit = amount.split(" ")
    frac = Fraction(qty)
    return frac * (TBSP_PER_CUP if unit == "cup" else 1)


def show(qty: Fraction, unit: str = "cup") -> str:
    """Recipe units: tablespoons for oil-like ingredients, halves/quarters/thirds of a cup otherwise."""
    if qty <= 0:
        return "none"
    cups = qty / TBSP_PER_CUP
    if unit == "cup" and cups.denominator in (1, 2, 3, 4):
        return f"{cups.numerator}/{cups.denominator} cup" if cups.denominator != 1 else f"{cups.numerator} cup"
    return f"{qty.numerator}/{qty.denominator} tbsp" if qty.denominator != 1 else f"{qty.numerator} tbsp"


def unit_of(world, ingredient: str) -> str:
    for o in world.scenario.objects:
        if ingredient in o.contents:
            return o.contents[ingredient].split(" ")[1]
    return "cup"


def amount(world, container: str, ingredient: str) -> Fraction:
    return state(world)["contents"].get(container, {}).get(ingredient, Fraction(0))


# -- process ----------------------------------------------------------------------------------------
def is_hot(world, container: str) -> bool:
    if world.holder_of(container) is not None:
        return False
    where = world.support(container)
    fb = world.fixtures.get(where)
    return fb is not None and fb.spec.kind == "stove" and state(world)["switches"].get(where, False)


def _log(world, event: str, **data) -> None:
    state(world)["log"].append({"t": round(world.sim_time, 6), "event": event, **data})


def sync(world) -> None:
    if not active(world):
        return
    k = state(world)
    dt = world.sim_time - k["synced"]
    if dt > 0:
        for container, hot in k["hot"].items():
            if hot:
                for ingredient, qty in k["contents"][container].items():
                    if qty > 0:
                        k["cooked"][ingredient] = k["cooked"].get(ingredient, 0.0) + dt
    k["synced"] = world.sim_time
    for container in k["hot"]:
        now = is_hot(world, container)
        if now != k["hot"][container]:
            k["hot"][container] = now
            _log(world, "heat", container=container, hot=now)
        if now and container not in k["heated"]:
            k["heated"].append(container)


def cooked_seconds(world, ingredient: str) -> float:
    """Cooking credited so far, including time since the last sync in a hot container."""
    k = state(world)
    extra = 0.0
    dt = world.sim_time - k["synced"]
    if dt > 0 and any(k["hot"][c] and k["contents"][c].get(ingredient, 0) > 0 for c in k["hot"]):
        extra = dt
    return k["cooked"].get(ingredient, 0.0) + extra


def pour_quantities(world, source: str, amount_text: str) -> dict[str, Fraction]:
    """Ingredient → quantity a pour of `amount_text` would move (raises ValueError with the reason)."""
    held = {i: q for i, q in state(world)["contents"][source].items() if q > 0}
    if not held:
        raise ValueError(f"{source} is empty")
    if amount_text == "all":
        return held
    if len(held) > 1:
        raise ValueError(f"{source} holds a mixture ({', '.join(held)}); pour it 'all', not {amount_text}")
    (ingredient, have), = held.items()
    want = to_tbsp(amount_text)
    if want > have:
        raise ValueError(f"there is only {show(have, unit_of(world, ingredient))} of {ingredient} in {source},"
                         f" not {amount_text}")
    return {ingredient: want}


def pour(world, source: str, target: str, amount_text: str) -> dict[str, Fraction]:
    sync(world)
    k = state(world)
    moved = pour_quantities(world, source, amount_text)
    dst = k["contents"][target]
    for ingredient, qty in moved.items():
        k["contents"][source][ingredient] -= qty
        dst[ingredient] = dst.get(ingredient, Fraction(0)) + qty
        _log(world, "pour", source=source, target=target, what=ingredient, qty=qty,
             hot=k["hot"].get(target, False), chopped=k["chopped"].get(ingredient, False),
             cooked=cooked_seconds(world, ingredient))
    k["stirred"][target] = False
    return moved


def stir(world, container: str) -> None:
    sync(world)
    state(world)["stirred"][container] = True
    _log(world, "stir", container=container, hot=state(world)["hot"].get(container, False))


def chop(world, container: str) -> list[str]:
    k = state(world)
    done = [i for i, q in k["contents"][container].items() if q > 0]
    for ingredient in done:
        k["chopped"][ingredient] = True
        _log(world, "chop", what=ingredient)
    return done


def switch(world, fixture: str, on: bool) -> None:
    sync(world)
    state(world)["switches"][fixture] = on
    _log(world, "switch", fixture=fixture, on=on)
    sync(world)


def set_door(world, fixture: str, open_: bool) -> None:
    state(world)["doors"][fixture] = open_
    _log(world, "door", fixture=fixture, open=open_)
    show_doors(world)


def show_doors(world) -> None:
    """Pose every door body as the symbolic state says (after a change, and after undo)."""
    from executive.hw.bodies import pose_door
    if not active(world):
        return
    for name, is_open in state(world)["doors"].items():
        fb = world.fixtures[name]
        if fb.door is not None:
            pose_door(world.client, fb, is_open)


# -- perception ---------------------------------------------------------------------------------------
def utensils(world) -> list[str]:
    """Containers that start empty (sauce pan, bowl): the ones whose contents perception reports."""
    return [o.name for o in world.scenario.objects if o.container and not o.contents]


def food_state(world, ingredient: str) -> str:
    k = state(world)
    spec = next((o for o in world.scenario.objects if ingredient in o.contents), None)
    need = spec.cook_time if spec else 0.0
    cooked = cooked_seconds(world, ingredient)
    where = [c for c, items in k["contents"].items() if items.get(ingredient, 0) > 0]
    if need and cooked >= need:
        in_pan = [c for c in where if c in k["heated"]]
        return "cooked" if in_pan or not where else "set aside"
    if need and cooked > 0 and any(k["hot"][c] for c in where):
        return "cooking"
    return "chopped" if k["chopped"].get(ingredient) else "raw"


def features(world) -> dict[str, str | bool]:
    k = state(world)
    out: dict[str, str | bool] = {}
    for container in utensils(world):
        for ingredient in world.scenario.ingredients:
            out[f"{container} {ingredient}"] = show(amount(world, container, ingredient), unit_of(world, ingredient))
    for o in world.scenario.objects:
        for ingredient in o.contents:
            if o.choppable or o.cook_time:
                out[f"{ingredient} state"] = food_state(world, ingredient)
    for fixture, on in k["switches"].items():
        out[fixture] = "on" if on else "off"
        held = [n for n in world.objects if world.holder_of(n) is None and world.support(n) == fixture]
        out[f"{fixture} holds"] = ", ".join(sorted(held)) or "nothing"
    if k["pan"] is not None:
        out["stirred since last addition"] = bool(k["stirred"][k["pan"]])
    return out


def door_features(world) -> dict[str, str]:
    if not active(world):
        return {}
    return {name: "open" if is_open else "closed" for name, is_open in state(world)["doors"].items()}
