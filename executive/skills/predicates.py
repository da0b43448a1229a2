"""The generic predicates and guards: where things rest, what is held, where the robot stands.

Each predicate answers (holds?, reason-if-not) for bound roles on the world. It reads
perception-level facts only; the reason it gives is what a person sees when a command is refused,
so it names the rule and the objects involved. Domain predicates (the kitchen's) live with their
domain and register the same way.
"""

from __future__ import annotations

import math

from executive.hw.perception import robot_location
from executive.hw.world import World
from executive.language import duration_seconds
from executive.skills.bound import Bound, Verdict
from executive.skills.registry import guard, predicate

OK: Verdict = (True, "")


# -- guards -------------------------------------------------------------------------------------------
@guard("move_required")
def move_required(world: World) -> bool:
    """The robot must drive to things (not box sorting, where everything is in reach from home)."""
    return world.scenario.robot.move_required


@guard("stacking:hanoi")
def hanoi_rule(world: World) -> bool:
    """The Hanoi stacking rule applies in this world."""
    return world.scenario.rules.stacking == "hanoi"


# -- where the robot is ----------------------------------------------------------------------------------
def at_station(world: World, name: str, tol: float = 0.03) -> bool:
    bx, by, _ = world.robot.base()
    sx, sy, _ = world.station(name)
    return math.hypot(bx - sx, by - sy) <= tol


def at(world: World, name: str) -> Verdict:
    if at_station(world, name) or world.in_reach(name):
        return OK
    return False, f"the robot must be at {name} first (it is {robot_location(world)}); send 'move to {name}'"


@predicate
def at_object(b: Bound) -> Verdict:
    return at(b.world, b.obj)


@predicate
def at_ref(b: Bound) -> Verdict:
    if b.ref is None:  # `put X down`: wherever the robot stands
        return OK
    return at(b.world, b.ref)


@predicate
def reach_ref(b: Bound) -> Verdict:
    return at(b.world, b.reference)


@predicate
def robot_at_object(b: Bound) -> Verdict:
    if at_station(b.world, b.obj) or b.world.in_reach(b.obj):
        return OK
    return False, f"the robot did not arrive at {b.object}"


@predicate
def known_feature(b: Bound) -> Verdict:
    world = b.world
    if b.object in world.objects or b.object in world.fixtures:
        return OK
    names = sorted(list(world.objects) + list(world.fixtures))
    return False, f"unknown feature {b.object}; valid: {', '.join(names)}"


# -- grippers ------------------------------------------------------------------------------------------
@predicate
def not_held(b: Bound) -> Verdict:
    arm = b.world.holder_of(b.obj)
    if arm is None:
        return OK
    return False, f"{b.object} is already in the {arm} gripper"


@predicate
def gripper_free(b: Bound) -> Verdict:
    held = {arm: h.obj for arm, h in b.world.held.items()}
    if b.gripper is not None:
        if b.arm in held:
            return False, f"the {b.gripper} is not free: it holds {held[b.arm]}"
        return OK
    if len(held) >= len(b.world.robot.ARMS):
        desc = " and ".join(f"the {arm} gripper holds {obj}" for arm, obj in sorted(held.items()))
        return False, f"no free gripper: {desc}; put something down first"
    return OK


@predicate
def holding(b: Bound) -> Verdict:
    if b.world.holder_of(b.obj) is not None:
        return OK
    held = [h.obj for h in b.world.held.values()]
    now = f"it holds {', '.join(held)}" if held else "both grippers are empty"
    return False, f"the robot is not holding {b.object} ({now}); pick it up first"


@predicate
def object_held_by_gripper(b: Bound) -> Verdict:
    arm = b.world.holder_of(b.obj)
    if arm is not None and (b.arm is None or arm == b.arm):
        return OK
    return False, f"the grasp failed: {b.object} is not in the {b.gripper or 'gripper'}"


@predicate
def carries_nothing(b: Bound) -> Verdict:
    """A plate with a bowl on it is not picked up from under the bowl."""
    above = b.world.resting_on_top(b.obj)
    if not above:
        return OK
    return False, f"{', '.join(above)} {'rests' if len(above) == 1 else 'rest'} on {b.object}; pick that up first"


# -- stacking rule -------------------------------------------------------------------------------------
@predicate
def top_of_stack(b: Bound) -> Verdict:
    above = b.world.on_top_of(b.obj)
    if not above:
        return OK
    return False, (f"only the top disk moves: {', '.join(above)} {'is' if len(above) == 1 else 'are'} on top of"
                   f" {b.object}")


@predicate
def not_larger_on_smaller(b: Bound) -> Verdict:
    world = b.world
    if b.ref not in world.fixtures:
        return OK
    stack = world.stack(b.ref)
    if not stack:
        return OK
    top = stack[-1]
    mine, theirs = world.scenario.object(b.obj).rank, world.scenario.object(top).rank
    if mine > theirs:
        return False, f"never a larger disk on a smaller: {b.object} is larger than {top} on {b.ref}"
    return OK


# -- put ----------------------------------------------------------------------------------------------
@predicate
def not_onto_self(b: Bound) -> Verdict:
    if b.ref == b.object:
        return False, f"cannot put {b.object} relative to itself"
    return OK


def _shut(world: World, fixture: str) -> bool:
    """Whether `fixture` has a door (the refrigerator) and it is closed, read from its hinge."""
    door = world.doors.get(fixture)
    return door is not None and not door.is_open()


@predicate
def ref_door_open(b: Bound) -> Verdict:
    """Putting something in a fixture with a door (the refrigerator) needs the door open: with it shut the
    arm's plan only meets the door, and a person should hear that, not which link touched what."""
    if b.relation == "down" or b.ref is None or not _shut(b.world, b.ref):
        return OK
    return False, f"the {b.ref}'s door is closed; say 'open {b.ref}' first"


@predicate
def support_door_open(b: Bound) -> Verdict:
    """Taking something out of a fixture with a door needs the door open (as for putting it in)."""
    if b.object is None or b.object not in b.world.objects:
        return OK
    support = b.world.support(b.obj)
    if not _shut(b.world, support):
        return OK
    return False, f"{b.object} is in the {support}, whose door is closed; say 'open {support}' first"


@predicate
def accepts(b: Bound) -> Verdict:
    world = b.world
    if b.relation == "down":
        return OK
    ref = b.reference
    if ref in world.fixtures:
        fixture = world.fixtures[ref].spec
        if b.relation in fixture.accepts:
            return OK
        if not fixture.accepts:
            return False, f"nothing can be put on or in {ref}"
        return False, (f"things go {' or '.join(fixture.accepts)} {ref}, not {b.relation} it:"
                       f" say 'put {b.object} {fixture.accepts[0]} {ref}'")
    if ref in world.objects:
        if b.relation in ("left of", "right of"):
            return OK
        spec, mine = world.objects[ref].spec, world.objects[b.obj].spec
        if b.relation == "on" and spec.flat_top:
            return carries(world, ref, b.obj)
        if spec.flat_top:  # "put the bowl in the plate": a flat top takes things on it
            return False, f"things go on {ref} (it has a flat top), not {b.relation} it: say 'put {b.object} on {ref}'"
        if spec.container and mine.container:
            return False, (f"{ref} is a container: to add what {b.object} holds, say"
                           f" 'pour {b.object} into {ref} all'")
        tops = [o.name for o in world.scenario.objects if o.flat_top and o.name != b.object]
        on_what = f"on an object with a flat top ({', '.join(tops)})" if tops else ""
        under = world.support(ref)  # "on top of the blue disk" on a peg: the stack is the peg's
        stack = ""
        if b.relation == "on" and under in world.fixtures and "on" in world.fixtures[under].spec.accepts:
            above = world.on_top_of(ref)  # (with nothing above it, the session reads it as onto the stack)
            stack = (f"; {ref} is under {', '.join(above)}, and only the top of a stack takes things: 'put"
                     f" {b.object} on {under}' puts it on {above[-1]}") if above else \
                f"; to stack it on {ref}, say 'put {b.object} on {under}'"
        return False, (f"{ref} is an object without a flat top, not a place to put things {b.relation}; put it on or"
                       f" in a fixture{', ' + on_what if on_what else ''}, or left of / right of {ref}{stack}")
    return False, f"unknown reference {ref}"


def carries(world: World, ref: str, obj: str) -> Verdict:
    """Whether `ref`'s flat top can take `obj`: it rests on a surface, nothing is on it, `obj` fits."""
    arm = world.holder_of(ref)
    if arm is not None:
        return False, f"{ref} is in the {arm} gripper; put it down before putting things on it"
    above = world.resting_on_top(ref)
    if above:
        return False, f"{ref} already carries {', '.join(above)}"
    fx, fy = world.objects[obj].footprint
    rx, ry = world.objects[ref].footprint
    if max(fx, fy) > max(rx, ry) + 1e-9 or min(fx, fy) > min(rx, ry) + 1e-9:
        return False, (f"{obj} ({fx * 100:.1f} × {fy * 100:.1f} cm) does not fit on the top of {ref}"
                       f" ({rx * 100:.1f} × {ry * 100:.1f} cm)")
    return OK


@predicate
def ref_on_surface(b: Bound) -> Verdict:
    world = b.world
    if b.relation not in ("left of", "right of"):
        return OK
    ref = b.reference
    if ref in world.fixtures:
        return False, f"{ref} is a fixture; put things {b.relation} an object that rests on a surface (e.g. a plate)"
    arm = world.holder_of(ref)
    if arm is not None:
        return False, f"{ref} is not on a surface (it is in the {arm} gripper); put it down first"
    where = world.support(ref)
    if where not in world.fixtures:
        return False, f"{ref} is not on a surface (it is on the {where})"
    return OK


@predicate
def object_rests_on_ref(b: Bound) -> Verdict:
    world = b.world
    obj = b.obj
    where = world.support(obj)
    if b.relation == "on" and b.ref in world.objects:
        under = world.resting_under(obj)
        if under == b.ref:
            return OK
        return False, f"{obj} ended on {under or where}, not on {b.ref}"
    target = b.ref if b.ref in world.fixtures else None
    if b.relation == "down" or target is None:
        ok = world.holder_of(obj) is None and where != "floor"
        return OK if ok else (False, f"{obj} did not come to rest on a surface (it is on {where})")
    if where == target:
        return OK
    return False, f"{obj} ended on {where}, not {b.relation} {target}"


@predicate
def object_beside_ref(b: Bound) -> Verdict:
    world = b.world
    if b.relation not in ("left of", "right of"):
        return OK
    obj, ref = b.obj, b.reference
    rel = world.relation(obj, ref)
    same = world.support(obj) == world.support(ref)
    if same and rel == f"{b.relation} {ref}":
        return OK
    return False, f"{obj} ended {rel} on {world.support(obj)}, not {b.relation} {ref}"


# -- time ---------------------------------------------------------------------------------------------
@predicate
def time_passed(b: Bound) -> Verdict:
    want = duration_seconds(b.quantity)
    waited = b.world.sim_time - b.start.time
    if waited >= want - 1e-6:
        return OK
    return False, f"only {waited:.0f} s of the {want:.0f} s passed"
