"""`move to X`: drive the base to stand in front of a feature."""

from __future__ import annotations

import math
from collections.abc import Iterator

from executive.hw.motion import Motion, Unreachable, route_motion
from executive.hw.navigation import clear_behind, in_the_way
from executive.hw.world import World
import executive.skills.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

MOVE_TO = SkillSpec(
    verb="move to", roles=("object",), summary="drive the base to stand in front of a feature",
    preconditions=(C("known_feature", ("object",), "{object} is a feature of this world"),),
    effects=(E("robot", "at {object}"),),
    postconditions=(C("robot_at_object", ("object",), "the robot stands at {object}"),),
    retries=1,
)


def empty_motion(world: World) -> Motion:
    """A motion with one slice that does nothing (the robot is already there; `done`)."""
    def slices() -> Iterator[None]:
        yield

    return Motion(world, slices(), "nothing to do")


def clear_station(world: World, name: str) -> tuple[float, float, float]:
    """The station, or as close behind it as the floor allows while `name` stays within reach."""
    station = world.station(name)
    pose = clear_behind(world, *station)
    if pose is not None:
        return pose
    blocking = in_the_way(world, *station)
    if blocking:
        raise Unreachable(f"the robot cannot stand in front of {name}: {' and '.join(blocking)} "
                          f"{'is' if len(blocking) == 1 else 'are'} in the way")
    raise Unreachable(f"the robot cannot stand in front of {name}: it lies too far back for the arms to reach")


@skill(MOVE_TO)
def plan_move_to(b: Bound) -> Motion:
    world, name = b.world, b.obj
    target = clear_station(world, name)
    bx, by, byaw = world.robot.base()
    if math.hypot(bx - target[0], by - target[1]) < 1e-6 and abs(byaw - target[2]) < 1e-6:
        motion = empty_motion(world)
    else:
        motion = route_motion(world, target)
    inner = motion._slices

    def slices() -> Iterator[None]:
        yield from inner
        world.robot_at = name

    motion._slices = slices()
    return motion
