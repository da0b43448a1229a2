"""Condition predicates: each answers (holds?, reason-if-not) for bound roles on the world.

A predicate reads perception-level facts (what rests where, what is held, where the robot stands);
the reason it gives is what a person sees when a command is refused, so it names the rule and the
objects involved.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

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
    if at_station(b.world, name):
        return True, ""
    return False, f"the robot must be at {name} first (it is {robot_location(b.world)}); send 'move to {name}'"


def at_object(b: Bound) -> Verdict:
    return _at(b, b.object)  # type: ignore[arg-type]


def at_ref(b: Bound) -> Verdict:
    return _at(b, b.ref)  # type: ignore[arg-type]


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
        return False, f"things go {' or '.join(fixture.accepts)} {b.ref}, not {b.relation} it: say 'put {b.object} {fixture.accepts[0]} {b.ref}'"
    if b.ref in world.objects:
        if b.relation in ("left of", "right of"):
            return True, ""
        return False, f"{b.ref} is an object, not a place to put things {b.relation}; put it on or in a fixture"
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
    if at_station(b.world, b.object):  # type: ignore[arg-type]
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
}
