"""The kitchen's process state: what each container holds, chopping, cooking, stoves, doors, the log.

Amounts, chopped/cooked food and switches are not physical poses, so they live in a typed
`KitchenState` the world keeps for this domain (snapshots deep-copy it: undo restores it
exactly). Quantities are exact fractions of a tablespoon (1 cup = 16 tbsp) so that four half-cup
pours make exactly two cups.

Cooking is accounted lazily: `advance()` credits the simulated time since the last call to the
food in every container that was hot (on a stove that is on) then, and re-reads which containers
are hot. Skills advance the world before and after they act, and heat only changes inside skills,
so the credit is exact at every skill boundary. Every pour, stir, chop, switch, door and heat
change is appended to the event log, which a recipe (`recipes.py`) reads to judge the order of
what happened.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from executive.hw.world import World
from executive.language import amount_value

TBSP_PER_CUP = 16
NAME = "kitchen"


# -- the event log ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Pour:
    t: float
    source: str
    target: str
    what: str
    qty: Fraction
    hot: bool  # the target was on a lit stove
    chopped: bool  # the ingredient had been chopped
    cooked: float  # seconds the ingredient had cooked so far


@dataclass(frozen=True)
class Stir:
    t: float
    container: str
    hot: bool


@dataclass(frozen=True)
class Chop:
    t: float
    what: str


@dataclass(frozen=True)
class Switch:
    t: float
    fixture: str
    on: bool


@dataclass(frozen=True)
class Door:
    t: float
    fixture: str
    open: bool


@dataclass(frozen=True)
class Heat:
    t: float
    container: str
    hot: bool


Event = Pour | Stir | Chop | Switch | Door | Heat


@dataclass
class KitchenState:
    #: container → ingredient → tablespoons
    contents: dict[str, dict[str, Fraction]]
    switches: dict[str, bool]  # stove → on
    doors: list[str]  # refrigerators (open or closed is their hinge angle, read from the simulator)
    hot: dict[str, bool]  # container → on a lit stove (at the last advance)
    stirred: dict[str, bool]  # container → stirred since the last addition
    #: the pot the recipe cooks in: the empty container that starts on a stove (else the first empty one)
    pan: str | None
    synced: float
    chopped: dict[str, bool] = field(default_factory=dict)  # ingredient → chopped
    cooked: dict[str, float] = field(default_factory=dict)  # ingredient → seconds in a hot container
    heated: list[str] = field(default_factory=list)  # containers that have been hot at some time (pans)
    log: list[Event] = field(default_factory=list)
    hot_since: dict[str, float] = field(default_factory=dict)  # container → sim time it went on a lit stove
    added_at: dict[str, float] = field(default_factory=dict)  # container → sim time of the last pour into it


def active(world: World) -> bool:
    return NAME in world.domain_states


def state(world: World) -> KitchenState:
    k = world.domain_states.get(NAME)
    if not isinstance(k, KitchenState):
        raise LookupError(f"scenario {world.scenario.name} has no kitchen state (no containers, stoves or doors)")
    return k


def init(world: World) -> KitchenState | None:
    """The world's kitchen state, if its scenario has containers, stoves or refrigerators."""
    sc = world.scenario
    containers = [o for o in sc.objects if o.container]
    switches = [f.name for f in sc.fixtures if f.kind == "stove"]
    doors = [f.name for f in sc.fixtures if f.kind == "refrigerator"]
    if not (containers or switches or doors):
        return None
    empty = [o for o in containers if not o.contents]
    pan = next((o.name for o in empty if sc.fixture(o.on).kind == "stove"), empty[0].name if empty else None)
    return KitchenState(
        contents={o.name: {i: to_tbsp(a) for i, a in o.contents.items()} for o in containers},
        switches={name: False for name in switches}, doors=doors,
        hot={o.name: False for o in containers}, stirred={o.name: False for o in containers},
        pan=pan, synced=world.sim_time)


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


def unit_of(world: World, ingredient: str) -> str:
    for o in world.scenario.objects:
        if ingredient in o.contents:
            return o.contents[ingredient].split(" ")[1]
    return "cup"


def amount(world: World, container: str, ingredient: str) -> Fraction:
    return state(world).contents.get(container, {}).get(ingredient, Fraction(0))


# -- process ----------------------------------------------------------------------------------------
def is_hot(world: World, container: str) -> bool:
    if world.holder_of(container) is not None:
        return False
    where = world.support(container)
    fb = world.fixtures.get(where)
    return fb is not None and fb.spec.kind == "stove" and state(world).switches.get(where, False)


def advance(world: World) -> None:
    if not active(world):
        return
    k = state(world)
    dt = world.sim_time - k.synced
    if dt > 0:
        for container, hot in k.hot.items():
            if hot:
                for ingredient, qty in k.contents[container].items():
                    if qty > 0:
                        k.cooked[ingredient] = k.cooked.get(ingredient, 0.0) + dt
    k.synced = world.sim_time
    for container in k.hot:
        now = is_hot(world, container)
        if now != k.hot[container]:
            k.hot[container] = now
            k.log.append(Heat(_t(world), container, now))
            if now:
                k.hot_since[container] = world.sim_time
            else:
                k.hot_since.pop(container, None)
        if now and container not in k.heated:
            k.heated.append(container)


#: seconds on a lit stove after which a pan counts as hot (oil shimmers after about a minute):
#: what "warm the oil" waits for, so perception can tell the wait's before from its after
WARM_AFTER = 60.0


def heat(world: World, container: str) -> str:
    """How warm a pan is, as the recipe needs it (a Markov feature, DESIGN.md): `cold` off the
    heat (cooling is not modelled), `warming` on a lit stove for less than WARM_AFTER seconds,
    `hot` after that. Without it, warming the oil (`wait 1 min`) changes nothing perception
    shows, and the states before and after the wait, which need different next steps, look equal."""
    since = state(world).hot_since.get(container)
    if since is None or not is_hot(world, container):
        return "cold"
    return "hot" if world.sim_time - since >= WARM_AFTER else "warming"


#: seconds after an addition from which the pan counts as having stood a while (broth is absorbed
#: in about a minute): what "let it absorb" (`wait 1 min` between two additions) waits for
ABSORB_AFTER = 60.0


def since_addition(world: World, container: str) -> str:
    """How long since the last addition to a container, as the recipe needs it (a Markov feature,
    DESIGN.md, like `heat`): `nothing added`, `under a minute`, `a minute or more`. Without it,
    letting the broth absorb (`wait 1 min` between two additions) changes nothing perception
    shows, and the states before and after the wait, which need different next steps, look equal."""
    at = state(world).added_at.get(container)
    if at is None:
        return "nothing added"
    return "a minute or more" if world.sim_time - at >= ABSORB_AFTER else "under a minute"


def _t(world: World) -> float:
    return round(world.sim_time, 6)


def cooked_seconds(world: World, ingredient: str) -> float:
    """Cooking credited so far, including time since the last advance in a hot container."""
    k = state(world)
    extra = 0.0
    dt = world.sim_time - k.synced
    if dt > 0 and any(k.hot[c] and k.contents[c].get(ingredient, 0) > 0 for c in k.hot):
        extra = dt
    return k.cooked.get(ingredient, 0.0) + extra


def pour_quantities(world: World, source: str, amount_text: str,
                    contents: dict[str, dict[str, Fraction]] | None = None) -> dict[str, Fraction]:
    """Ingredient → quantity a pour of `amount_text` would move (raises ValueError with the reason);
    from `contents` when given (what the containers held before a step), else from the state now."""
    held = {i: q for i, q in (state(world).contents if contents is None else contents)[source].items() if q > 0}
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


def pour(world: World, source: str, target: str, amount_text: str) -> dict[str, Fraction]:
    advance(world)
    k = state(world)
    moved = pour_quantities(world, source, amount_text)
    dst = k.contents[target]
    for ingredient, qty in moved.items():
        k.contents[source][ingredient] -= qty
        dst[ingredient] = dst.get(ingredient, Fraction(0)) + qty
        k.log.append(Pour(_t(world), source, target, ingredient, qty, k.hot.get(target, False),
                          k.chopped.get(ingredient, False), cooked_seconds(world, ingredient)))
    k.stirred[target] = False
    k.added_at[target] = world.sim_time
    return moved


def stir(world: World, container: str) -> None:
    advance(world)
    k = state(world)
    k.stirred[container] = True
    k.log.append(Stir(_t(world), container, k.hot.get(container, False)))


def chop(world: World, container: str) -> list[str]:
    k = state(world)
    done = [i for i, q in k.contents[container].items() if q > 0]
    for ingredient in done:
        k.chopped[ingredient] = True
        k.log.append(Chop(_t(world), ingredient))
    return done


def switch(world: World, fixture: str, on: bool) -> None:
    advance(world)
    state(world).switches[fixture] = on
    state(world).log.append(Switch(_t(world), fixture, on))
    advance(world)


def log_door(world: World, fixture: str, open_: bool) -> None:
    """Record that a door was opened or closed (the recipe log); the door itself is a hinged body
    whose angle the motion changed."""
    state(world).log.append(Door(_t(world), fixture, open_))
