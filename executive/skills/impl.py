"""Implementations of the basis behaviours: bound roles → a planned hw Motion.

Each planner may raise `Unreachable` (the command is refused before anything moves). Choosing a
gripper is part of binding: the named one, else the free arm on the object's side, else any free
arm that can reach.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import math

from executive.hw import kitchen
from executive.hw.motion import (Motion, Unreachable, pick_motion, place_motion, pour_motion, press_motion,
                                 route_motion, stroke_motion, wait_motion)
from executive.language import duration_seconds
from executive.skills.conditions import Bound


def _empty(world) -> Motion:
    def slices() -> Iterator[None]:
        yield

    return Motion(world, slices(), "nothing to do")


def plan_move_to(b: Bound) -> Motion:
    world = b.world
    target = _clear_station(world, b.object)  # type: ignore[arg-type]
    bx, by, byaw = world.robot.base()
    if math.hypot(bx - target[0], by - target[1]) < 1e-6 and abs(byaw - target[2]) < 1e-6:
        motion = _empty(world)
    else:
        motion = route_motion(world, target)

    inner = motion._slices

    def slices() -> Iterator[None]:
        yield from inner
        world.robot_at = b.object

    motion._slices = slices()
    return motion


def _clear_station(world, name: str) -> tuple[float, float, float]:
    """The station, or as close behind it as the floor allows while `name` stays within reach."""
    from executive.hw.navigation import pose_clear
    x, y, yaw = world.station(name)
    for back in (0.0, 0.04, 0.08, 0.12, 0.16):
        px, py = x - back * math.cos(yaw), y - back * math.sin(yaw)
        if pose_clear(world, px, py, yaw):
            return (px, py, yaw)
    raise Unreachable(f"the robot cannot stand in front of {name}: it lies too far back for the arms to reach")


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
        parent = world.fixtures[support].spec.on
        if parent and not world.rest_candidates(b.object, support, 1) and world.rest_candidates(b.object, parent, 1):
            support = parent  # a full board: down beside it, not on top of what lies there
        return world.rest_position(b.object, support), support  # type: ignore[arg-type]
    if b.ref in world.fixtures:
        return world.rest_position(b.object, b.ref), b.ref  # type: ignore[arg-type]
    if b.relation in ("left of", "right of") and b.ref in world.objects:
        try:
            return world.beside_position(b.object, b.ref, b.relation), world.support(b.ref)  # type: ignore[arg-type]
        except ValueError as exc:
            raise Unreachable(str(exc)) from exc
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
        # the held object hangs over the robot: put it down on what the robot works at
        at = world.robot_at
        if at in world.objects and world.holder_of(at) is None:
            at = world.support(at)
        if at in world.fixtures and "on" in world.fixtures[at].spec.accepts:
            return at
        raise Unreachable(f"there is no surface under {b.object} to put it down on; say where: put {b.object} on …")
    return best


def plan_put(b: Bound) -> Motion:
    world = b.world
    arm = world.holder_of(b.object)  # type: ignore[arg-type]
    b.gripper = f"{arm} gripper"
    target, support = put_target(b)
    if b.relation in ("left of", "right of") or world.fixtures[support].spec.kind in ("peg", "bin"):
        return place_motion(world, arm, target, support)  # type: ignore[arg-type]
    # an open surface: the first free place the arm can reach
    first: Unreachable | None = None
    for spot in [target, *world.rest_candidates(b.object, support)[1:]]:  # type: ignore[arg-type]
        try:
            return place_motion(world, arm, spot, support)  # type: ignore[arg-type]
        except Unreachable as exc:
            first = first or exc
    raise first  # type: ignore[misc]


def _arm_holding_kind(b: Bound, kind: str) -> str:
    for arm, held in sorted(b.world.held.items()):
        if b.world.objects[held.obj].spec.kind == kind:
            b.gripper = f"{arm} gripper"
            return arm
    raise Unreachable(f"no gripper holds the {kind}")


def plan_pour(b: Bound) -> Motion:
    world = b.world
    arm = world.holder_of(b.object)  # type: ignore[arg-type]
    b.gripper = f"{arm} gripper"
    moved = kitchen.pour_quantities(world, b.object, b.amount or "all")  # type: ignore[arg-type]
    seconds = 2.0 + float(sum(moved.values())) * 0.25  # a tablespoon a quarter second, a cup four seconds

    def effect() -> None:
        kitchen.pour(world, b.object, b.ref, b.amount or "all")  # type: ignore[arg-type]

    return pour_motion(world, arm, b.ref, seconds, effect)  # type: ignore[arg-type]


def plan_stir(b: Bound) -> Motion:
    arm = _arm_holding_kind(b, "spoon")
    return stroke_motion(b.world, arm, b.object, depth=0.03, strokes=4, circle=0.015, seconds=8.0,  # type: ignore[arg-type]
                         effect=lambda: kitchen.stir(b.world, b.object))  # type: ignore[arg-type]


def plan_chop(b: Bound) -> Motion:
    arm = _arm_holding_kind(b, "knife")
    return stroke_motion(b.world, arm, b.object, depth=0.0, strokes=3, seconds=20.0,  # type: ignore[arg-type]
                         effect=lambda: kitchen.chop(b.world, b.object))  # type: ignore[arg-type]


def plan_wait(b: Bound) -> Motion:
    return wait_motion(b.world, duration_seconds(b.amount))  # type: ignore[arg-type]


def _control_point(b: Bound, kind: str) -> tuple[float, float, float]:
    """A stove's knob at the middle of its near edge; a door's handle in front of its face."""
    fb = b.world.fixtures[b.object]  # type: ignore[index]
    yaw = fb.spec.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    depth = abs(c) * fb.half_x + abs(s) * fb.half_y
    x, y = fb.spec.position
    if kind == "knob":  # on the front face, below the cooking surface
        d = depth + 0.05
        return (x - d * c, y - d * s, fb.top - 0.28)
    d = depth + 0.07
    return (x - d * c, y - d * s, min(fb.top, 1.0))


def _press(b: Bound, kind: str, what: str, effect) -> Motion:
    world = b.world
    point = _control_point(b, kind)
    fyaw = world.fixtures[b.object].spec.yaw  # type: ignore[index]
    approach = (-0.08 * math.cos(fyaw), -0.08 * math.sin(fyaw))
    bx, by, yaw = world.robot.base()
    side = -(point[0] - bx) * math.sin(yaw) + (point[1] - by) * math.cos(yaw)
    order = sorted(("right", "left"), key=lambda a: (a in world.held, a != ("left" if side > 0 else "right")))
    reasons = []
    for arm in order:
        try:
            motion = press_motion(world, arm, point, f"the {arm} arm to the {b.object}'s {what}", effect,
                                  ignore={b.object}, approach=approach)  # type: ignore[arg-type]
        except Unreachable as exc:
            reasons.append(str(exc))
            continue
        b.gripper = f"{arm} gripper"
        return motion
    raise Unreachable("; ".join(reasons))


def plan_turn_on(b: Bound) -> Motion:
    return _press(b, "knob", "knob", lambda: kitchen.switch(b.world, b.object, True))  # type: ignore[arg-type]


def plan_turn_off(b: Bound) -> Motion:
    return _press(b, "knob", "knob", lambda: kitchen.switch(b.world, b.object, False))  # type: ignore[arg-type]


def plan_open(b: Bound) -> Motion:
    return _press(b, "handle", "handle", lambda: kitchen.set_door(b.world, b.object, True))  # type: ignore[arg-type]


def plan_close(b: Bound) -> Motion:
    return _press(b, "handle", "handle", lambda: kitchen.set_door(b.world, b.object, False))  # type: ignore[arg-type]


def plan_done(b: Bound) -> Motion:
    return _empty(b.world)


PLANNERS: dict[str, Callable[..., Motion]] = {
    "move to": plan_move_to,
    "pick up": plan_pick_up,
    "put": plan_put,
    "pour": plan_pour,
    "stir": plan_stir,
    "chop": plan_chop,
    "wait": plan_wait,
    "turn on": plan_turn_on,
    "turn off": plan_turn_off,
    "open": plan_open,
    "close": plan_close,
    "done": plan_done,
}
