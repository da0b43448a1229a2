"""`stir X`: stir a container's contents with the spoon."""

from __future__ import annotations

import executive.domains.kitchen.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.domains.kitchen.skills.common import arm_holding_kind, before_kitchen
from executive.domains.kitchen.state import stir
from executive.hw.motion import Motion, stroke_motion
import executive.skills.predicates  # noqa: F401  (registers the generic predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import SkillSpec
from executive.vocabulary import State, Value

STIR = SkillSpec(
    verb="stir", roles=("object",), summary="stir a container's contents with the spoon",
    preconditions=(
        C("holding_spoon", (), "the robot holds the spoon"),
        C("stirrable", ("object",), "{object} is a container"),
        C("at_object", ("object",), "{object} is within reach", when="move_required"),
    ),
    effects=(),
    computed_effects="`stirred since last addition` := true when {object} is the pan",
    postconditions=(C("was_stirred", ("object",), "{object} was stirred"),),
    retries=0,
)


def predict_stir(b: Bound, before: State) -> dict[str, Value]:
    return {"stirred since last addition": True} if b.obj == before_kitchen(b).pan else {}


@skill(STIR, predict=predict_stir)
def plan_stir(b: Bound) -> Motion:
    arm = arm_holding_kind(b, "spoon")
    world, name = b.world, b.obj
    return stroke_motion(world, arm, name, depth=0.03, strokes=4, circle=0.015, seconds=8.0,
                         effect=lambda: stir(world, name))
