"""Condition predicates: each answers (holds?, reason-if-not) for bound roles on the world.

A predicate reads perception-level facts (what rests where, what is held, where the robot stands);
the reason it gives is what a person sees when a command is refused, so it names the rule and the
objects involved.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from executive.hw import kitchen
from executive.hw.perception import robot_location
from executive.hw.world import World

Verdict = tuple[bool, str]


@dataclass
class Bound:
    """An instruction's roles bound to world names, plus the world to test them on."""

    world: World
    object: str | None = None
    ref: str | None = None
    relation: str | None = None
    gripper: str | None = None  # "left gripper" / "right gripper" once chosen
    amount: str | None = None
    #: what the world looked like when the preconditions passed (postconditions compare with it)
    before: dict | None = None

    @property
    def arm(self) -> str | None:
        return self.gripper.split(" ")[0] if self.gripper else None

    def as_dict(self) -> dict[str, str | None]:
        return {"object": self.object, "ref": self.ref, "relation": self.relation,
                "gripper": self.gripper, "amount": self.amount}


def at_station(world: World, name: str, tol: float = 0.03) -> bool:
    bx, by, _ = world.robot.base()
    sx, sy, _ = world.station(name)
    return math.hypot(bx - sx, by - sy) <= tol


def _at(b: Bound, name: str) -> Verdict:
    if at_station(b.world, name) or b.world.in_reach(name):
        return True, ""
    return False, f"the robot must be at {name} first (it is {robot_location(b.world)}); send 'move to {name}'"


def at_object(b: Bound) -> Verdict:
    return _at(b, b.object)  # type: ignore[arg-type]


def at_ref(b: Bound) -> Verdict:
    if b.ref is None:  # `put X down`: wherever the robot stands
        return True, ""
    return _at(b, b.ref)


def not_held(b: Bound) -> Verdict:
    arm = b.world.holder_of(b.object)  # type: ignore[arg-type]
    if arm is None:
        return True, ""
    return False, f"{b.object} is already in the {arm} gripper"


def gripper_free(b: Bound) -> Verdict:
    held = {arm: h.obj for arm, h in b.world.held.items()}
    if b.gripper is not None:
        arm = b.arm
        if arm in held:
            return False, f"the {b.gripper} is not free: it holds {held[arm]}"
        return True, ""
    if len(held) >= len(b.world.robot.ARMS):
        desc = " and ".join(f"the {arm} gripper holds {obj}" for arm, obj in sorted(held.items()))
        return False, f"no free gripper: {desc}; put something down first"
    return True, ""


def top_of_stack(b: Bound) -> Verdict:
    above = b.world.on_top_of(b.object)  # type: ignore[arg-type]
    if not above:
        return True, ""
    return False, (f"only the top disk moves: {', '.join(above)} {'is' if len(above) == 1 else 'are'} on top of"
                   f" {b.object}")


def holding(b: Bound) -> Verdict:
    if b.world.holder_of(b.object) is not None:  # type: ignore[arg-type]
        return True, ""
    held = [h.obj for h in b.world.held.values()]
    now = f"it holds {', '.join(held)}" if held else "both grippers are empty"
    return False, f"the robot is not holding {b.object} ({now}); pick it up first"


def accepts(b: Bound) -> Verdict:
    world = b.world
    if b.relation == "down":
        return True, ""
    if b.ref in world.fixtures:
        fixture = world.fixtures[b.ref].spec
        if b.relation in fixture.accepts:
            return True, ""
        if not fixture.accepts:
            return False, f"nothing can be put on or in {b.ref}"
        return False, f"things go {' or '.join(fixture.accepts)} {b.ref}, not {b.relation} it: say 'put {b.object} {fixture.accepts[0]} {b.ref}'"
    if b.ref in world.objects:
        if b.relation in ("left of", "right of"):
            return True, ""
        if world.objects[b.ref].spec.container and world.objects[b.object].spec.container:  # type: ignore[index]
            return False, (f"{b.ref} is a container: to add what {b.object} holds, say"
                           f" 'pour {b.object} into {b.ref} all'")
        return False, (f"{b.ref} is an object, not a place to put things {b.relation}; put it on or in a fixture,"
                       f" or left of / right of {b.ref}")
    return False, f"unknown reference {b.ref}"


def not_onto_self(b: Bound) -> Verdict:
    if b.ref == b.object:
        return False, f"cannot put {b.object} relative to itself"
    return True, ""


def not_larger_on_smaller(b: Bound) -> Verdict:
    world = b.world
    if b.ref not in world.fixtures:
        return True, ""
    stack = world.stack(b.ref)
    if not stack:
        return True, ""
    top = stack[-1]
    mine, theirs = world.scenario.object(b.object).rank, world.scenario.object(top).rank  # type: ignore[arg-type]
    if mine > theirs:
        return False, f"never a larger disk on a smaller: {b.object} is larger than {top} on {b.ref}"
    return True, ""


def ref_on_surface(b: Bound) -> Verdict:
    world = b.world
    if b.relation not in ("left of", "right of"):
        return True, ""
    if b.ref in world.fixtures:
        return False, f"{b.ref} is a fixture; put things {b.relation} an object that rests on a surface (e.g. a plate)"
    arm = world.holder_of(b.ref)  # type: ignore[arg-type]
    if arm is not None:
        return False, f"{b.ref} is not on a surface (it is in the {arm} gripper); put it down first"
    where = world.support(b.ref)  # type: ignore[arg-type]
    if where not in world.fixtures:
        return False, f"{b.ref} is not on a surface (it is on the {where})"
    return True, ""


def object_beside_ref(b: Bound) -> Verdict:
    world = b.world
    if b.relation not in ("left of", "right of"):
        return True, ""
    rel = world.relation(b.object, b.ref)  # type: ignore[arg-type]
    same = world.support(b.object) == world.support(b.ref)  # type: ignore[arg-type]
    if same and rel == f"{b.relation} {b.ref}":
        return True, ""
    return False, f"{b.object} ended {rel} on {world.support(b.object)}, not {b.relation} {b.ref}"  # type: ignore[arg-type]


# -- kitchen --------------------------------------------------------------------------------------------
def _containers(world: World, *, utensil: bool) -> list[str]:
    return [o.name for o in world.scenario.objects if o.container and (not utensil or not o.contents)]


def is_container(b: Bound) -> Verdict:
    world = b.world
    name = b.ref
    if name in world.objects and world.objects[name].spec.container:
        return True, ""
    return False, f"{name} is not something to pour into; containers: {', '.join(_containers(world, utensil=True))}"


def pours_from(b: Bound) -> Verdict:
    world = b.world
    if not world.objects[b.object].spec.container:  # type: ignore[index]
        return False, f"{b.object} holds nothing to pour"
    try:
        kitchen.pour_quantities(world, b.object, b.amount or "all")  # type: ignore[arg-type]
    except ValueError as exc:
        return False, str(exc)
    return True, ""


def reach_ref(b: Bound) -> Verdict:
    return _at(b, b.ref)  # type: ignore[arg-type]


def _holding_kind(b: Bound, kind: str, verb: str) -> Verdict:
    world = b.world
    if any(world.objects[h.obj].spec.kind == kind for h in world.held.values()):
        return True, ""
    held = [h.obj for h in world.held.values()]
    now = f"it holds {', '.join(held)}" if held else "both grippers are empty"
    return False, f"{verb} needs the {kind} in a gripper ({now}); pick up the {kind} first"


def holding_spoon(b: Bound) -> Verdict:
    return _holding_kind(b, "spoon", "stirring")


def holding_knife(b: Bound) -> Verdict:
    return _holding_kind(b, "knife", "chopping")


def stirrable(b: Bound) -> Verdict:
    world = b.world
    if b.object in world.objects and world.objects[b.object].spec.container:
        return True, ""
    return False, f"{b.object} is not something to stir; stir a container: {', '.join(_containers(world, utensil=True))}"


def choppable(b: Bound) -> Verdict:
    world = b.world
    if b.object in world.objects and world.objects[b.object].spec.choppable:
        return True, ""
    names = [o.name for o in world.scenario.objects if o.choppable]
    return False, f"{b.object} is not something to chop; choppable: {', '.join(names)}"


def on_cutting_board(b: Bound) -> Verdict:
    world = b.world
    where = world.support(b.object)  # type: ignore[arg-type]
    if where in world.fixtures and world.fixtures[where].spec.kind == "board":
        return True, ""
    boards = [n for n, f in world.fixtures.items() if f.spec.kind == "board"]
    return False, f"{b.object} must be on the {boards[0] if boards else 'cutting board'} to chop it (it is on {where})"


def not_chopped(b: Bound) -> Verdict:
    world = b.world
    k = kitchen.state(world)
    have = [i for i, q in k["contents"][b.object].items() if q > 0]  # type: ignore[index]
    if not have:
        return False, f"{b.object} is empty: there is nothing to chop"
    if all(k["chopped"].get(i) for i in have):
        return False, f"the {', '.join(have)} {'is' if len(have) == 1 else 'are'} already chopped"
    return True, ""


def was_chopped(b: Bound) -> Verdict:
    k = kitchen.state(b.world)
    have = [i for i, q in k["contents"][b.object].items() if q > 0]  # type: ignore[index]
    if have and all(k["chopped"].get(i) for i in have):
        return True, ""
    return False, f"{b.object} did not get chopped"


def was_stirred(b: Bound) -> Verdict:
    if kitchen.state(b.world)["stirred"].get(b.object):  # type: ignore[arg-type]
        return True, ""
    return False, f"{b.object} did not get stirred"


def amount_moved(b: Bound) -> Verdict:
    """The source lost exactly what the target gained (per ingredient), and something moved."""
    world = b.world
    before = (b.before or {}).get("contents", {})
    now = kitchen.state(world)["contents"]
    moved = False
    for ingredient in set(before.get(b.object, {})) | set(now[b.object]):  # type: ignore[index]
        lost = before.get(b.object, {}).get(ingredient, 0) - now[b.object].get(ingredient, 0)  # type: ignore[index]
        gained = now[b.ref].get(ingredient, 0) - before.get(b.ref, {}).get(ingredient, 0)  # type: ignore[index]
        if lost != gained:
            return False, f"{ingredient}: {b.object} lost {lost} tbsp but {b.ref} gained {gained} tbsp"
        moved = moved or lost > 0
    return (True, "") if moved else (False, f"nothing was poured from {b.object} into {b.ref}")


def switchable(b: Bound) -> Verdict:
    world = b.world
    if kitchen.active(world) and b.object in kitchen.state(world)["switches"]:
        return True, ""
    names = list(kitchen.state(world)["switches"]) if kitchen.active(world) else []
    return False, f"{b.object} cannot be turned on or off; things to switch: {', '.join(names) or 'none here'}"


def _switch_is(b: Bound, on: bool) -> bool:
    return kitchen.state(b.world)["switches"].get(b.object) is on  # type: ignore[arg-type]


def is_off(b: Bound) -> Verdict:
    return (True, "") if _switch_is(b, False) else (False, f"the {b.object} is already on")


def is_on(b: Bound) -> Verdict:
    return (True, "") if _switch_is(b, True) else (False, f"the {b.object} is already off")


def openable(b: Bound) -> Verdict:
    world = b.world
    if kitchen.active(world) and b.object in kitchen.state(world)["doors"]:
        return True, ""
    names = list(kitchen.state(world)["doors"]) if kitchen.active(world) else []
    return False, f"{b.object} has no door to open or close; doors: {', '.join(names) or 'none here'}"


def _door_is(b: Bound, is_open: bool) -> bool:
    return kitchen.state(b.world)["doors"].get(b.object) is is_open  # type: ignore[arg-type]


def is_closed(b: Bound) -> Verdict:
    return (True, "") if _door_is(b, False) else (False, f"the {b.object} is already open")


def is_open(b: Bound) -> Verdict:
    return (True, "") if _door_is(b, True) else (False, f"the {b.object} is already closed")


def time_passed(b: Bound) -> Verdict:
    from executive.language import duration_seconds
    want = duration_seconds(b.amount)  # type: ignore[arg-type]
    waited = b.world.sim_time - (b.before or {}).get("time", b.world.sim_time)
    if waited >= want - 1e-6:
        return True, ""
    return False, f"only {waited:.0f} s of the {want:.0f} s passed"


def object_held_by_gripper(b: Bound) -> Verdict:
    arm = b.world.holder_of(b.object)  # type: ignore[arg-type]
    if arm is not None and (b.arm is None or arm == b.arm):
        return True, ""
    return False, f"the grasp failed: {b.object} is not in the {b.gripper or 'gripper'}"


def object_rests_on_ref(b: Bound) -> Verdict:
    world = b.world
    where = world.support(b.object)  # type: ignore[arg-type]
    target = b.ref if b.ref in world.fixtures else None
    if b.relation == "down" or target is None:
        ok = world.holder_of(b.object) is None and where != "floor"  # type: ignore[arg-type]
        return (True, "") if ok else (False, f"{b.object} did not come to rest on a surface (it is on {where})")
    if where == target:
        return True, ""
    return False, f"{b.object} ended on {where}, not {b.relation} {target}"


def robot_at_object(b: Bound) -> Verdict:
    if at_station(b.world, b.object) or b.world.in_reach(b.object):  # type: ignore[arg-type]
        return True, ""
    return False, f"the robot did not arrive at {b.object}"


def known_feature(b: Bound) -> Verdict:
    world = b.world
    if b.object in world.objects or b.object in world.fixtures:
        return True, ""
    names = sorted(list(world.objects) + list(world.fixtures))
    return False, f"unknown feature {b.object}; valid: {', '.join(names)}"


PREDICATES: dict[str, Callable[[Bound], Verdict]] = {
    "known_feature": known_feature,
    "at_object": at_object,
    "at_ref": at_ref,
    "not_held": not_held,
    "gripper_free": gripper_free,
    "top_of_stack": top_of_stack,
    "holding": holding,
    "accepts": accepts,
    "not_onto_self": not_onto_self,
    "not_larger_on_smaller": not_larger_on_smaller,
    "object_held_by_gripper": object_held_by_gripper,
    "object_rests_on_ref": object_rests_on_ref,
    "robot_at_object": robot_at_object,
    "ref_on_surface": ref_on_surface,
    "object_beside_ref": object_beside_ref,
    "is_container": is_container,
    "pours_from": pours_from,
    "reach_ref": reach_ref,
    "holding_spoon": holding_spoon,
    "holding_knife": holding_knife,
    "stirrable": stirrable,
    "choppable": choppable,
    "on_cutting_board": on_cutting_board,
    "not_chopped": not_chopped,
    "was_chopped": was_chopped,
    "was_stirred": was_stirred,
    "amount_moved": amount_moved,
    "switchable": switchable,
    "is_off": is_off,
    "is_on": is_on,
    "openable": openable,
    "is_closed": is_closed,
    "is_open": is_open,
    "time_passed": time_passed,
}

#: postconditions that read the opposite state of their precondition twin
PREDICATES["switched_on"] = lambda b: (True, "") if _switch_is(b, True) else (False, f"the {b.object} did not turn on")
PREDICATES["switched_off"] = lambda b: (True, "") if _switch_is(b, False) else (False, f"the {b.object} did not turn off")
PREDICATES["door_opened"] = lambda b: (True, "") if _door_is(b, True) else (False, f"the {b.object} did not open")
PREDICATES["door_closed"] = lambda b: (True, "") if _door_is(b, False) else (False, f"the {b.object} did not close")
