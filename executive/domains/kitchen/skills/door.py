"""`open X`, `close X`: a refrigerator's door, a hinged link the gripper swings by its handle
(`executive/hw/door.py`); whether it is open is read from the hinge's angle."""

from __future__ import annotations

import executive.domains.kitchen.predicates  # noqa: F401  (registers the predicates this spec names)
import executive.skills.predicates  # noqa: F401  (registers the generic predicates this spec names)
from executive.domains.kitchen.state import log_door
from executive.hw.door import door_arm, door_motion
from executive.hw.motion import Motion
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

OPEN = SkillSpec(
    verb="open", roles=("object",), summary="open a door (the refrigerator)",
    preconditions=(C("openable", ("object",), "{object} has a door"),
                   C("is_closed", ("object",), "{object} is closed"),
                   C("at_door", ("object",), "the robot is at {object}", when="move_required")),
    effects=(E("{object}", "open"),),
    postconditions=(C("door_opened", ("object",), "{object} is open"),), retries=1,
)

CLOSE = SkillSpec(
    verb="close", roles=("object",), summary="close a door (the refrigerator)",
    preconditions=(C("openable", ("object",), "{object} has a door"),
                   C("is_open", ("object",), "{object} is open"),
                   C("at_door", ("object",), "the robot is at {object}", when="move_required")),
    effects=(E("{object}", "closed"),),
    postconditions=(C("door_closed", ("object",), "{object} is closed"),), retries=1,
)


def _swing(b: Bound, open_: bool) -> Motion:
    world, name = b.world, b.obj
    b.gripper = f"{door_arm(world, name, open_)} gripper"  # the right hand, or the left when the right is full
    return door_motion(world, name, open_, lambda: log_door(world, name, open_))


@skill(OPEN)
def plan_open(b: Bound) -> Motion:
    return _swing(b, True)


@skill(CLOSE)
def plan_close(b: Bound) -> Motion:
    return _swing(b, False)
