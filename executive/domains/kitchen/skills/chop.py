"""`chop X`: chop the food in a container with the knife, on the cutting board."""

from __future__ import annotations

import executive.domains.kitchen.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.domains.kitchen.skills.common import arm_holding_kind, before_kitchen
from executive.domains.kitchen.state import chop
from executive.hw.motion import Motion, stroke_motion
import executive.skills.predicates  # noqa: F401  (registers the generic predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import SkillSpec
from executive.vocabulary import State, Value

CHOP = SkillSpec(
    verb="chop", roles=("object",), summary="chop the food in a container with the knife, on the cutting board",
    preconditions=(
        C("holding_knife", (), "the robot holds the knife"),
        C("choppable", ("object",), "{object} is food that can be chopped"),
        C("on_cutting_board", ("object",), "{object} is on the cutting board"),
        C("not_chopped", ("object",), "{object} holds food not yet chopped"),
        C("at_object", ("object",), "{object} is within reach", when="move_required"),
    ),
    effects=(),
    computed_effects="`<ingredient> state` := chopped for the food {object} holds",
    postconditions=(C("was_chopped", ("object",), "{object} is chopped"),),
    retries=0,
)


def predict_chop(b: Bound, before: State) -> dict[str, Value]:
    food = [i for i, q in before_kitchen(b).contents[b.obj].items() if q > 0]
    return {f"{i} state": "chopped" for i in food}


@skill(CHOP, predict=predict_chop)
def plan_chop(b: Bound) -> Motion:
    arm = arm_holding_kind(b, "knife")
    world, name = b.world, b.obj
    return stroke_motion(world, arm, name, depth=0.0, strokes=3, seconds=20.0, effect=lambda: chop(world, name))
