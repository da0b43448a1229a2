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
        C("at_ref", ("ref",), "the robot is at {ref}", when="move_required"),
        C("not_larger_on_smaller", ("object", "ref"), "{object} is not larger than the top of {ref}",
          when="stacking:hanoi"),
    ),
    effects=(E("{object}", "{ref}"), E("{gripper}", "empty")),
    postconditions=(C("object_rests_on_ref", ("object", "relation", "ref"), "{object} rests {relation} {ref}"),),
    retries=2,
)

DONE = SkillSpec(verb="done", roles=(), summary="the task is complete", preconditions=(), effects=(),
                 postconditions=(), retries=0)

SKILLS: dict[str, SkillSpec] = {s.verb: s for s in (MOVE_TO, PICK_UP, PUT, DONE)}


def spec_for(verb: str) -> SkillSpec:
    if verb not in SKILLS:
        raise KeyError(f"no basis behaviour for '{verb}'; implemented: {', '.join(SKILLS)}")
    return SKILLS[verb]
