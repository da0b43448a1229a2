"""The kitchen's predicates: containers, amounts, utensils, chopping, stoves and doors."""

from __future__ import annotations

import math
from collections.abc import Callable

from executive.domains.kitchen.state import NAME, KitchenState, active, pour_quantities, state
from executive.hw.world import World
from executive.skills.bound import Bound, Verdict
from executive.skills.predicates import at
from executive.skills.registry import predicate

OK: Verdict = (True, "")


def _containers(world: World) -> list[str]:
    """The containers one pours into or stirs: those that start empty (sauce pan, bowl)."""
    return [o.name for o in world.scenario.objects if o.container and not o.contents]


@predicate
def is_container(b: Bound) -> Verdict:
    world, name = b.world, b.reference
    if name in world.objects and world.objects[name].spec.container:
        return OK
    return False, f"{name} is not something to pour into; containers: {', '.join(_containers(world))}"


@predicate
def pours_from(b: Bound) -> Verdict:
    world = b.world
    if not world.objects[b.obj].spec.container:
        return False, f"{b.object} holds nothing to pour"
    try:
        pour_quantities(world, b.obj, b.amount or "all")
    except ValueError as exc:
        return False, str(exc)
    return OK


def _holding_kind(b: Bound, kind: str, verb: str) -> Verdict:
    world = b.world
    if any(world.objects[h.obj].spec.kind == kind for h in world.held.values()):
        return OK
    held = [h.obj for h in world.held.values()]
    now = f"it holds {', '.join(held)}" if held else "both grippers are empty"
    return False, f"{verb} needs the {kind} in a gripper ({now}); pick up the {kind} first"


@predicate
def holding_spoon(b: Bound) -> Verdict:
    return _holding_kind(b, "spoon", "stirring")


@predicate
def holding_knife(b: Bound) -> Verdict:
    return _holding_kind(b, "knife", "chopping")


@predicate
def stirrable(b: Bound) -> Verdict:
    """A pot or bowl food is cooked or mixed in; not an ingredient's own jar ("stir the rice" once the rice is
    in the pan means the pan: the refusal names it, as the robot cannot tell a person's 'rice' from its jar)."""
    world = b.world
    pots = _containers(world)
    spec = world.objects[b.obj].spec if b.object in world.objects else None
    if spec is not None and spec.container and (not spec.contents or not pots):
        return OK
    if spec is not None and spec.container:
        food = list(spec.contents)
        have = state(world).contents
        where = [c for c in pots if any(have.get(c, {}).get(i, 0) > 0 for i in food)]
        said = " and ".join(food)
        if where:
            return False, (f"the {said} {'is' if len(food) == 1 else 'are'} in the {where[0]} now: to stir {'it' if len(food) == 1 else 'them'},"
                           f" say 'stir {where[0]}'")
        return False, (f"{b.object} is where the {said} is kept, not something to stir; stir what it goes into:"
                       f" {', '.join(pots)}")
    return False, f"{b.object} is not something to stir; stir a container: {', '.join(pots)}"


@predicate
def choppable(b: Bound) -> Verdict:
    world = b.world
    if b.object in world.objects and world.objects[b.obj].spec.choppable:
        return OK
    names = [o.name for o in world.scenario.objects if o.choppable]
    ready = [n for n in names if _on_a_board(world, n)]  # "chop it" at the board: what lies on it is meant
    if len(ready) == 1:
        return False, f"{b.object} is not something to chop; on the {_on_a_board(world, ready[0])} is {ready[0]}: say 'chop {ready[0]}'"
    return False, f"{b.object} is not something to chop; choppable: {', '.join(names)}"


def _on_a_board(world: World, name: str) -> str | None:
    """The board `name` rests on, if it is a movable object on one."""
    if name not in world.objects or world.holder_of(name) is not None:
        return None
    where = world.support(name)
    return where if where in world.fixtures and world.fixtures[where].spec.kind == "board" else None


@predicate
def on_cutting_board(b: Bound) -> Verdict:
    world = b.world
    if b.obj not in world.objects:  # a fixture ("chop the cutting board"): choppable says why not
        return False, f"{b.object} is not food on the cutting board"
    where = world.support(b.obj)
    if where in world.fixtures and world.fixtures[where].spec.kind == "board":
        return OK
    boards = [n for n, f in world.fixtures.items() if f.spec.kind == "board"]
    return False, f"{b.object} must be on the {boards[0] if boards else 'cutting board'} to chop it (it is on {where})"


def _food(b: Bound) -> list[str]:
    return [i for i, q in state(b.world).contents.get(b.obj, {}).items() if q > 0]


@predicate
def not_chopped(b: Bound) -> Verdict:
    have = _food(b)
    if not have:
        return False, f"{b.object} is empty: there is nothing to chop"
    if all(state(b.world).chopped.get(i) for i in have):
        return False, f"the {', '.join(have)} {'is' if len(have) == 1 else 'are'} already chopped"
    return OK


@predicate
def was_chopped(b: Bound) -> Verdict:
    have = _food(b)
    if have and all(state(b.world).chopped.get(i) for i in have):
        return OK
    return False, f"{b.object} did not get chopped"


@predicate
def was_stirred(b: Bound) -> Verdict:
    if state(b.world).stirred.get(b.obj):
        return OK
    return False, f"{b.object} did not get stirred"


@predicate
def amount_moved(b: Bound) -> Verdict:
    """The source lost exactly what the target gained (per ingredient), and something moved."""
    src, dst = b.obj, b.reference
    before_state = b.start.domain.get(NAME)
    before = before_state.contents if isinstance(before_state, KitchenState) else {}
    now = state(b.world).contents
    moved = False
    for ingredient in set(before.get(src, {})) | set(now[src]):
        lost = before.get(src, {}).get(ingredient, 0) - now[src].get(ingredient, 0)
        gained = now[dst].get(ingredient, 0) - before.get(dst, {}).get(ingredient, 0)
        if lost != gained:
            return False, f"{ingredient}: {src} lost {lost} tbsp but {dst} gained {gained} tbsp"
        moved = moved or lost > 0
    return OK if moved else (False, f"nothing was poured from {src} into {dst}")


# -- stoves and doors ------------------------------------------------------------------------------------
def _one_of(b: Bound, names: list[str], refusal: str, listing: str) -> Verdict:
    """OK when the object is one of `names` (the kitchen's switches or its doors); else `refusal` and
    the names there are, so a refused person learns what would do."""
    if b.object in names:
        return OK
    return False, f"{b.object} {refusal}; {listing}: {', '.join(names) or 'none here'}"


@predicate
def switchable(b: Bound) -> Verdict:
    names = list(state(b.world).switches) if active(b.world) else []
    return _one_of(b, names, "cannot be turned on or off", "things to switch")


@predicate
def openable(b: Bound) -> Verdict:
    names = list(state(b.world).doors) if active(b.world) else []
    return _one_of(b, names, "has no door to open or close", "doors")


def _switch_on(b: Bound) -> bool | None:
    return state(b.world).switches.get(b.obj)


def _door_open(b: Bound) -> bool | None:
    """Read from the door's hinge angle in the simulator (perception), not from a remembered flag."""
    fridge = b.world.doors.get(b.obj)
    return None if fridge is None else fridge.is_open()


def _flag(name: str, reading: Callable[[Bound], bool | None], value: bool, refusal: str) -> None:
    """Register predicate `name`: the object's switch or door (`reading`) is `value`; else `refusal`."""
    def check(b: Bound) -> Verdict:
        return OK if reading(b) is value else (False, refusal.format(object=b.object))
    check.__name__ = check.__qualname__ = name
    predicate(check)


#: the switch and door states behaviours require before (preconditions) and check after (postconditions)
for _name, _reading, _value, _refusal in (
        ("is_off", _switch_on, False, "the {object} is already on"),
        ("is_on", _switch_on, True, "the {object} is already off"),
        ("switched_on", _switch_on, True, "the {object} did not turn on"),
        ("switched_off", _switch_on, False, "the {object} did not turn off"),
        ("is_closed", _door_open, False, "the {object} is already open"),
        ("is_open", _door_open, True, "the {object} is already closed"),
        ("door_opened", _door_open, True, "the {object} did not open"),
        ("door_closed", _door_open, False, "the {object} did not close")):
    _flag(_name, _reading, _value, _refusal)


@predicate
def at_door(b: Bound) -> Verdict:
    """At the refrigerator's station, or still where a door swing left the base (a halted `open`
    stops with the base beside the door, where the door itself may stand on the station: the robot
    must be able to finish or undo the swing from there)."""
    ok, reason = at(b.world, b.obj)
    fridge = b.world.doors.get(b.obj)
    if ok or fridge is None:
        return ok, reason
    x, y, yaw = b.world.robot.base()
    hx, hy = fridge.to_world(*fridge.geometry.hinge)
    turned = abs((yaw - fridge.yaw + math.pi) % (2 * math.pi) - math.pi)
    if math.hypot(x - hx, y - hy) <= 1.6 * fridge.geometry.width + 0.3 and turned <= 0.5:
        return OK
    return ok, reason

