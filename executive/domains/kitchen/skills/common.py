"""What the kitchen's behaviours share: the arm holding a utensil, a fixture's control point."""

from __future__ import annotations

import math
from collections.abc import Callable

from executive.domains.kitchen.state import KitchenState, NAME
from executive.hw.motion import Motion, Unreachable, press_motion
from executive.skills.bound import Bound


def arm_holding_kind(b: Bound, kind: str) -> str:
    """The arm that holds a `kind` (the spoon, the knife); binds the gripper role."""
    for arm, held in sorted(b.world.held.items()):
        if b.world.objects[held.obj].spec.kind == kind:
            b.gripper = f"{arm} gripper"
            return arm
    raise Unreachable(f"no gripper holds the {kind}")


def before_kitchen(b: Bound) -> KitchenState:
    k = b.start.domain.get(NAME)
    if not isinstance(k, KitchenState):
        raise LookupError("the step started without a kitchen state")
    return k


def control_point(b: Bound, kind: str) -> tuple[float, float, float]:
    """A stove's knob at the middle of its near edge; a door's handle in front of its face."""
    fb = b.world.fixtures[b.obj]
    yaw = fb.spec.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    depth = abs(c) * fb.half_x + abs(s) * fb.half_y
    x, y = fb.spec.position
    if kind == "knob":  # on the front face, below the cooking surface
        d = depth + 0.05
        return (x - d * c, y - d * s, fb.top - 0.28)
    d = depth + 0.07
    return (x - d * c, y - d * s, min(fb.top, 1.0))


def press(b: Bound, kind: str, effect: Callable[[], None]) -> Motion:
    """Reach the fixture's knob or handle with the free arm on its side (the other as a fallback)."""
    world, name = b.world, b.obj
    point = control_point(b, kind)
    fyaw = world.fixtures[name].spec.yaw
    approach = (-0.08 * math.cos(fyaw), -0.08 * math.sin(fyaw))
    bx, by, yaw = world.robot.base()
    side = -(point[0] - bx) * math.sin(yaw) + (point[1] - by) * math.cos(yaw)
    order = sorted(("right", "left"), key=lambda a: (a in world.held, a != ("left" if side > 0 else "right")))
    reasons = []
    for arm in order:
        try:
            motion = press_motion(world, arm, point, f"the {arm} arm to the {name}'s {kind}", effect,
                                  ignore={name}, approach=approach)
        except Unreachable as exc:
            reasons.append(str(exc))
            continue
        b.gripper = f"{arm} gripper"
        return motion
    raise Unreachable("; ".join(reasons))
