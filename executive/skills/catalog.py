"""The basis behaviours' declarations (the registry, apart from the implementations)."""

from __future__ import annotations

from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

MOVE_TO = SkillSpec(
    verb="move to", roles=("object",), summary="drive the base to stand in front of a feature",
    preconditions=(C("known_feature", ("object",), "{object} is a feature of this world"),),
    effects=(E("robot", "at {object}"),),
    postconditions=(C("robot_at_object", ("object",), "the robot stands at {object}"),),
    retries=1,
)

PICK_UP = SkillSpec(
    verb="pick up", roles=("object",), optional_roles=("gripper",),
    summary="grasp a movable object from above with a free gripper (or the one named) and lift it",
    preconditions=(
        C("not_held", ("object",), "{object} is not already held"),
        C("at_object", ("object",), "the robot is at {object}", when="move_required"),
        C("gripper_free", ("gripper",), "a gripper is free"),
        C("top_of_stack", ("object",), "nothing is on top of {object}", when="stacking:hanoi"),
    ),
    effects=(E("{object}", "{gripper}"), E("{gripper}", "{object}")),
    postconditions=(C("object_held_by_gripper", ("object", "gripper"), "{object} is in the {gripper}"),),
    retries=3,
)

PUT = SkillSpec(
    verb="put", roles=("object", "relation", "ref"),
    summary="place a held object on/in a fixture, down where it is, or left/right of a reference",
    preconditions=(
        C("holding", ("object",), "the robot holds {object}"),
        C("not_onto_self", ("object", "ref"), "{ref} is not {object} itself"),
        C("accepts", ("ref", "relation"), "{ref} takes things {relation} it"),
        C("ref_on_surface", ("ref", "relation"), "for left of / right of: {ref} rests on a surface"),
        C("at_ref", ("ref",), "the robot is at {ref}", when="move_required"),
        C("not_larger_on_smaller", ("object", "ref"), "{object} is not larger than the top of {ref}",
          when="stacking:hanoi"),
    ),
    effects=(E("{object}", "{ref}"), E("{gripper}", "empty")),
    postconditions=(C("object_rests_on_ref", ("object", "relation", "ref"), "{object} rests {relation} {ref}"),
                    C("object_beside_ref", ("object", "relation", "ref"),
                      "for left of / right of: {object} lies {relation} {ref} on the same surface, in its frame")),
    retries=2,
)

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
    effects=(E("{ref} <ingredient>", "+ {amount}"), E("stirred since last addition", "false")),
    postconditions=(C("amount_moved", ("object", "ref"), "what left {object} arrived in {ref}, exactly"),),
    retries=0,
)

STIR = SkillSpec(
    verb="stir", roles=("object",), summary="stir a container's contents with the spoon",
    preconditions=(
        C("holding_spoon", (), "the robot holds the spoon"),
        C("stirrable", ("object",), "{object} is a container"),
        C("at_object", ("object",), "{object} is within reach", when="move_required"),
    ),
    effects=(E("stirred since last addition", "true"),),
    postconditions=(C("was_stirred", ("object",), "{object} was stirred"),),
    retries=0,
)

CHOP = SkillSpec(
    verb="chop", roles=("object",), summary="chop the food in a container with the knife, on the cutting board",
    preconditions=(
        C("holding_knife", (), "the robot holds the knife"),
        C("choppable", ("object",), "{object} is food that can be chopped"),
        C("on_cutting_board", ("object",), "{object} is on the cutting board"),
        C("not_chopped", ("object",), "{object} holds food not yet chopped"),
        C("at_object", ("object",), "{object} is within reach", when="move_required"),
    ),
    effects=(E("{object} state", "chopped"),),
    postconditions=(C("was_chopped", ("object",), "{object} is chopped"),),
    retries=0,
)

WAIT = SkillSpec(
    verb="wait", roles=("amount",), summary="let simulated time pass; food on a lit stove cooks",
    preconditions=(), effects=(E("<food> state", "cooking → cooked"),),
    postconditions=(C("time_passed", ("amount",), "{amount} passed"),), retries=0,
)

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

DONE = SkillSpec(verb="done", roles=(), summary="the task is complete", preconditions=(), effects=(),
                 postconditions=(), retries=0)

SKILLS: dict[str, SkillSpec] = {s.verb: s for s in (MOVE_TO, PICK_UP, PUT, POUR, STIR, CHOP, WAIT, TURN_ON,
                                                     TURN_OFF, OPEN, CLOSE, DONE)}


def spec_for(verb: str) -> SkillSpec:
    if verb not in SKILLS:
        raise KeyError(f"no basis behaviour for '{verb}'; implemented: {', '.join(SKILLS)}")
    return SKILLS[verb]


def markdown() -> str:
    """Every skill's semantics table (docs/pre_postconditions.md is this, regenerated)."""
    from executive.skills import run
    out = ["# Basis behaviours: roles, preconditions, effects, postconditions", "",
           "Generated from `executive/skills/catalog.py` by `python -m executive.skills.catalog`; do not edit by hand.",
           "", "## How a skill runs", "", run.__doc__.split("Semantics (see docs/pre_postconditions.md):", 1)[1].strip(),
           "", "A condition marked *when move_required* is checked only in worlds whose robot must drive to things "
           "(not box sorting); *when stacking:hanoi* only under the Hanoi rule. \"At X\" means the base stands at X's "
           "station or X lies in the arms' work zone from where it stands.", ""]
    for spec in SKILLS.values():
        roles = ", ".join(spec.roles) or "—"
        if spec.optional_roles:
            roles += f" (optional: {', '.join(spec.optional_roles)})"
        out += [f"## `{spec.verb}`", "", spec.summary + ".", "", f"Roles: {roles}. Retries: {spec.retries}.", "",
                "| kind | predicate | reads | meaning |", "|---|---|---|---|"]
        for kind, conds in (("pre", spec.preconditions), ("post", spec.postconditions)):
            for c in conds:
                when = f" *(when {c.when})*" if c.when else ""
                out.append(f"| {kind} | `{c.predicate}` | {', '.join(c.roles) or '—'} | {c.text}{when} |")
        for e in spec.effects:
            out.append(f"| effect | | | `{e.feature}` := `{e.value}` |")
        out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    print(markdown())
