"""`pour X into Y AMOUNT`: pour (part of) what the held container holds into a reachable container."""

from __future__ import annotations

import executive.domains.kitchen.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.domains.kitchen.perception import utensils
from executive.domains.kitchen.skills.common import before_kitchen
from executive.domains.kitchen.state import pour, pour_quantities, show, unit_of
from executive.hw.motion import Motion, Unreachable, pour_motion
import executive.skills.predicates  # noqa: F401  (registers the generic predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import SkillSpec
from executive.vocabulary import State, Value

POUR = SkillSpec(
    verb="pour", roles=("object", "ref", "amount"),
    summary="pour AMOUNT (or all) of what the held container holds into a reachable container",
    preconditions=(
        C("holding", ("object",), "the robot holds {object}"),
        C("not_onto_self", ("object", "ref"), "{ref} is not {object} itself"),
        C("is_container", ("ref",), "{ref} is a container"),
        C("pours_from", ("object", "amount"), "{object} holds at least {amount} (a mixture pours only 'all')"),
        C("reach_ref", ("ref",), "{ref} is within reach", when="move_required"),
    ),
    effects=(),
    computed_effects=("`{ref} <ingredient>` and `{object} <ingredient>` change by what was poured;"
                      " `stirred since last addition` := false when {ref} is the pan"),
    postconditions=(C("amount_moved", ("object", "ref"), "what left {object} arrived in {ref}, exactly"),),
    retries=0,
)


def predict_pour(b: Bound, before: State) -> dict[str, Value]:
    k = before_kitchen(b)
    src, dst = b.obj, b.reference
    moved = pour_quantities(b.world, src, b.amount or "all", contents=k.contents)
    shown = set(utensils(b.world))
    out: dict[str, Value] = {}
    for ingredient, qty in moved.items():
        unit = unit_of(b.world, ingredient)
        if dst in shown:
            out[f"{dst} {ingredient}"] = show(k.contents[dst].get(ingredient, 0) + qty, unit)
        if src in shown:
            out[f"{src} {ingredient}"] = show(k.contents[src].get(ingredient, 0) - qty, unit)
    if dst == k.pan:
        out["stirred since last addition"] = False
    return out


@skill(POUR, predict=predict_pour)
def plan_pour(b: Bound) -> Motion:
    world, src, dst = b.world, b.obj, b.reference
    arm = world.holder_of(src)
    if arm is None:
        raise Unreachable(f"the robot is not holding {src}")
    b.gripper = f"{arm} gripper"
    amount = b.amount or "all"
    moved = pour_quantities(world, src, amount)
    seconds = 2.0 + float(sum(moved.values())) * 0.25  # a tablespoon a quarter second, a cup four seconds

    def effect() -> None:
        pour(world, src, dst, amount)

    return pour_motion(world, arm, dst, seconds, effect)
