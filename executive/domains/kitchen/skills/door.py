"""`open X`, `close X`: a refrigerator's door (reach its handle)."""

from __future__ import annotations

import executive.domains.kitchen.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.domains.kitchen.skills.common import press
from executive.domains.kitchen.state import set_door
from executive.hw.motion import Motion
import executive.skills.predicates  # noqa: F401  (registers the generic predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

OPEN = SkillSpec(
    verb="open", roles=("object",), summary="open a door (the refrigerator)",
    preconditions=(C("openable", ("object",), "{object} has a door"),
                   C("is_closed", ("object",), "{object} is closed"),
                   C("at_object", ("object",), "the robot is at {object}", when="move_required")),
    effects=(E("{object}", "open"),),
    postconditions=(C("door_opened", ("object",), "{object} is open"),), retries=1,
)

CLOSE = SkillSpec(
    verb="close", roles=("object",), summary="close a door (the refrigerator)",
    preconditions=(C("openable", ("object",), "{object} has a door"),
                   C("is_open", ("object",), "{object} is open"),
                   C("at_object", ("object",), "the robot is at {object}", when="move_required")),
    effects=(E("{object}", "closed"),),
    postconditions=(C("door_closed", ("object",), "{object} is closed"),), retries=1,
)


@skill(OPEN)
def plan_open(b: Bound) -> Motion:
    world, name = b.world, b.obj
    return press(b, "handle", lambda: set_door(world, name, True))


@skill(CLOSE)
def plan_close(b: Bound) -> Motion:
    world, name = b.world, b.obj
    return press(b, "handle", lambda: set_door(world, name, False))
