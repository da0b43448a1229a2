"""`put X on|in Y`, `put X down`, `put X left of|right of Y`: place a held object.

Y may be a fixture (a table, a bin, a placemat), or an object with a flat top that can carry X
(a bowl on a plate, a cup on a saucer): X then rests on Y's top, within Y's footprint, checked
physically after the release. Relative placement puts X beside Y on Y's surface, in that
surface's frame.
"""

from __future__ import annotations

from executive.hw.door import ARM as DOOR_ARM
from executive.hw.motion import Motion, Unreachable, place_motion
import executive.skills.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

PUT = SkillSpec(
    verb="put", roles=("object", "relation", "ref"),
    summary=("place a held object on/in a fixture, on an object with a flat top, down where it is, or"
             " left/right of a reference"),
    preconditions=(
        C("holding", ("object",), "the robot holds {object}"),
        C("not_onto_self", ("object", "ref"), "{ref} is not {object} itself"),
        C("accepts", ("ref", "relation"), "{ref} takes things {relation} it (an object: it has a flat top,"
          " nothing on it, and {object} fits on it)"),
        C("ref_on_surface", ("ref", "relation"), "for left of / right of: {ref} rests on a surface"),
        C("at_ref", ("ref",), "the robot is at {ref}", when="move_required"),
        C("ref_door_open", ("ref", "relation"), "a {ref} with a door is open (to put things in it)"),
        C("not_larger_on_smaller", ("object", "ref"), "{object} is not larger than the top of {ref}",
          when="stacking:hanoi"),
    ),
    effects=(E("{object}", "{support}"), E("{gripper}", "empty")),
    postconditions=(C("object_rests_on_ref", ("object", "relation", "ref"),
                      "{object} rests {relation} {ref} (on an object: on its top, within its footprint)"),
                    C("object_beside_ref", ("object", "relation", "ref"),
                      "for left of / right of: {object} lies {relation} {ref} on the same surface, in its frame")),
    retries=2,
)


def put_target(b: Bound) -> tuple[tuple[float, float, float], str]:
    """Where the object's centre goes and what it will rest on (a fixture, or the object carrying it)."""
    world, obj = b.world, b.obj
    if b.relation == "down":
        support = surface_in_front(b)
        parent = world.fixtures[support].spec.on
        if parent and not world.rest_candidates(obj, support, 1) and world.rest_candidates(obj, parent, 1):
            support = parent  # a full board: down beside it, not on top of what lies there
        return world.rest_position(obj, support), support
    ref = b.reference
    if ref in world.fixtures:
        return world.rest_position(obj, ref), ref
    if b.relation == "on" and ref in world.objects:
        return world.on_top_position(obj, ref), ref
    if b.relation in ("left of", "right of") and ref in world.objects:
        try:
            return world.beside_position(obj, ref, b.relation), world.support(ref)
        except ValueError as exc:
            raise Unreachable(str(exc)) from exc
    raise Unreachable(f"cannot put {obj} {b.relation} {ref} in this world")


def surface_in_front(b: Bound) -> str:
    """The fixture below the held object's current position, else the robot's table."""
    world = b.world
    pos = world.object_pose(b.obj)[0]
    best = None
    for name, fb in world.fixtures.items():
        if fb.contains_xy(pos[0], pos[1], 0.02) and fb.top < pos[2] and "on" in fb.spec.accepts:
            if best is None or fb.top > world.fixtures[best].top:
                best = name
    if best is None:
        # the held object hangs over the robot: put it down on what the robot works at
        at = world.robot_at
        if at is not None and at in world.objects and world.holder_of(at) is None:
            at = world.support(at)
        if at is not None and at in world.fixtures and "on" in world.fixtures[at].spec.accepts:
            return at
        raise Unreachable(f"there is no surface under {b.object} to put it down on; say where: put {b.object} on …")
    return best


@skill(PUT)
def plan_put(b: Bound) -> Motion:
    world, obj = b.world, b.obj
    arm = world.holder_of(obj)
    if arm is None:
        raise Unreachable(f"the robot is not holding {obj}")
    b.gripper = f"{arm} gripper"
    target, support = put_target(b)
    # what perception will report it on, and what the motion sets it down over: the fixture under
    # a carrying object's stack (the motion allows the objects of that stack under the target)
    b.support = world.support(support) if support in world.objects else support
    if support in world.objects or b.relation in ("left of", "right of") or \
            world.fixtures[support].spec.kind in ("peg", "bin"):
        return place_motion(world, arm, target, b.support)
    # an open surface: the first free place the arm can reach
    first: Unreachable | None = None
    for spot in [target, *world.rest_candidates(obj, support)[1:]]:
        try:
            return place_motion(world, arm, spot, support)
        except Unreachable as exc:
            first = first or exc
    if support in world.doors and arm != DOOR_ARM and first is not None:
        raise Unreachable(_door_side_reach(world, obj, arm, support)) from first
    raise first or Unreachable(f"no free place on {support} for {obj}")


def _door_side_reach(world, obj: str, arm: str, fixture: str) -> str:
    """Why a put into a cabinet with a door fails with the arm on the handle's side, and what works: the
    hinge stands on the other side, so only the hinge-side arm reaches in past the open door's cabinet
    edge (found: 'put cup 4 in refrigerator' with the cup in the left hand was refused as "robot link
    l_forearm_roll_link touches refrigerator")."""
    other = world.held.get(DOOR_ARM)
    free_first = f"free the {DOOR_ARM} gripper (it holds {other.obj}), then " if other is not None else ""
    return (f"{obj} is out of reach in the {fixture} for the {arm} arm: its door hinges on the {DOOR_ARM}, so only the"
            f" {DOOR_ARM} arm reaches inside; {free_first}put {obj} down where it can be picked up again (e.g. on a"
            f" counter), 'pick up {obj} with {DOOR_ARM} gripper' and put it in {fixture} with that hand")
