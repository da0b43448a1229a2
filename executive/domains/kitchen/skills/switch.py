"""`turn on X`, `turn off X`: switch a stove (reach its knob)."""

from __future__ import annotations

import executive.domains.kitchen.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.domains.kitchen.skills.common import press
from executive.domains.kitchen.state import switch
from executive.hw.motion import Motion
import executive.skills.predicates  # noqa: F401  (registers the generic predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

TURN_ON = SkillSpec(
    verb="turn on", roles=("object",), summary="turn a stove on (reach its knob)",
    preconditions=(C("switchable", ("object",), "{object} can be switched"),
                   C("is_off", ("object",), "{object} is off"),
                   C("at_object", ("object",), "the robot is at {object}", when="move_required")),
    effects=(E("{object}", "on"),),
    postconditions=(C("switched_on", ("object",), "{object} is on"),), retries=1,
)

TURN_OFF = SkillSpec(
    verb="turn off", roles=("object",), summary="turn a stove off (reach its knob)",
    preconditions=(C("switchable", ("object",), "{object} can be switched"),
                   C("is_on", ("object",), "{object} is on"),
                   C("at_object", ("object",), "the robot is at {object}", when="move_required")),
    effects=(E("{object}", "off"),),
    postconditions=(C("switched_off", ("object",), "{object} is off"),), retries=1,
)


@skill(TURN_ON)
def plan_turn_on(b: Bound) -> Motion:
    world, name = b.world, b.obj
    return press(b, "knob", lambda: switch(world, name, True))


@skill(TURN_OFF)
def plan_turn_off(b: Bound) -> Motion:
    world, name = b.world, b.obj
    return press(b, "knob", lambda: switch(world, name, False))
