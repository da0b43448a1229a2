"""Implementations of the basis behaviours: bound roles → a planned hw Motion.

Each planner may raise `Unreachable` (the command is refused before anything moves). Choosing a
gripper is part of binding: the named one, else the free arm on the object's side, else any free
arm that can reach.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

from executive.hw.motion import Motion, Unreachable, base_motion, pick_motion, place_motion
from executive.skills.conditions import Bound, at_station


def _empty(world) -> Motion:
    def slices() -> Iterator[None]:
        yield

    return Motion(world, slices(), "nothing to do")


def plan_move_to(b: Bound) -> Motion:
    world = b.world
    target = world.station(b.object)  # type: ignore[arg-type]
    if at_station(world, b.object, tol=1e-6):  # type: ignore[arg-type]
        motion = _empty(world)
    else:
        motion = base_motion(world, target)

    inner = motion._slices

    def slices() -> Iterator[None]:
        yield from inner
        world.robot_at = b.object

    motion._slices = slices()
    return motion


def arm_preference(b: Bound, obj: str) -> list[str]:
    """Free arms, the one on the object's side first (ties: right, as a right-handed default)."""
    world = b.world
    free = [a for a in ("right", "left") if a not in world.held]
    if b.gripper is not None:
        return [b.arm] if b.arm in free else []  # type: ignore[list-item]
    bx, by, _ = world.robot.base()
    oy = world.object_pose(obj)[0][1] - by
    side = "left" if oy > 0.05 else "right" if oy < -0.05 else "right"
    return sorted(free, key=lambda a: a != side)


def plan_pick_up(b: Bound, *, slip: bool = False) -> Motion:
    reasons = []
    for arm in arm_preference(b, b.object):  # type: ignore[arg-type]
        try:
            motion = pick_motion(b.world, arm, b.object, slip=slip)  # type: ignore[arg-type]
        except Unreachable as exc:
            reasons.append(str(exc))
            continue
        b.gripper = f"{arm} gripper"
        return motion
    raise Unreachable("; ".join(reasons) or "no free gripper")


def put_target(b: Bound) -> tuple[tuple[float, float, float], str]:
    world = b.world
    if b.relation == "down":
        support = _surface_in_front(b)
        return world.rest_position(b.object, support), support  # type: ignore[arg-type]
    if b.ref in world.fixtures:
        return world.rest_position(b.object, b.ref), b.ref  # type: ignore[arg-type]
    raise Unreachable(f"cannot put {b.object} {b.relation} {b.ref} in this world")


def _surface_in_front(b: Bound) -> str:
    """The fixture below the held object's current position, else the robot's table."""
    world = b.world
    pos = world.object_pose(b.object)[0]  # type: ignore[arg-type]
    best = None
    for name, fb in world.fixtures.items():
        if fb.contains_xy(pos[0], pos[1], 0.02) and fb.top < pos[2] and "on" in fb.spec.accepts:
            if best is None or fb.top > world.fixtures[best].top:
                best = name
    if best is None:
        raise Unreachable(f"there is no surface under {b.object} to put it down on")
    return best


def plan_put(b: Bound) -> Motion:
    arm = b.world.holder_of(b.object)  # type: ignore[arg-type]
    b.gripper = f"{arm} gripper"
    target, support = put_target(b)
    return place_motion(b.world, arm, target, support)  # type: ignore[arg-type]


def plan_done(b: Bound) -> Motion:
    return _empty(b.world)


PLANNERS: dict[str, Callable[..., Motion]] = {
    "move to": plan_move_to,
    "pick up": plan_pick_up,
    "put": plan_put,
    "done": plan_done,
}
