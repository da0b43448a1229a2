"""`pick up X [with left|right gripper]`: grasp a movable object from above and lift it."""

from __future__ import annotations

from executive.hw.motion import Motion, Unreachable, pick_motion
import executive.skills.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

PICK_UP = SkillSpec(
    verb="pick up", roles=("object",), optional_roles=("gripper",),
    summary="grasp a movable object from above with a free gripper (or the one named) and lift it",
    preconditions=(
        C("not_held", ("object",), "{object} is not already held"),
        C("at_object", ("object",), "the robot is at {object}", when="move_required"),
        C("support_door_open", ("object",), "what {object} is in, if it has a door, is open"),
        C("gripper_free", ("gripper",), "a gripper is free"),
        C("top_of_stack", ("object",), "nothing is on top of {object}", when="stacking:hanoi"),
        C("carries_nothing", ("object",), "nothing rests on {object}'s top"),
    ),
    effects=(E("{object}", "{gripper}"), E("{gripper}", "{object}")),
    postconditions=(C("object_held_by_gripper", ("object", "gripper"), "{object} is in the {gripper}"),),
    retries=3,
)


def arm_preference(b: Bound, obj: str) -> list[str]:
    """Free arms, the one on the object's side first (ties: right, as a right-handed default)."""
    world = b.world
    free = [a for a in ("right", "left") if a not in world.held]
    if b.arm is not None:
        return [b.arm] if b.arm in free else []
    bx, by, _ = world.robot.base()
    oy = world.object_pose(obj)[0][1] - by
    side = "left" if oy > 0.05 else "right"
    return sorted(free, key=lambda a: a != side)


@skill(PICK_UP)
def plan_pick_up(b: Bound) -> Motion:
    """Tries the preferred arm first; with grasp noise the gripper may close on nothing (`slip`)."""
    world = b.world
    slip = world.noise.grasp_failure > 0 and world.rng.random() < world.noise.grasp_failure
    reasons = []
    for arm in arm_preference(b, b.obj):
        try:
            motion = pick_motion(world, arm, b.obj, slip=slip)
        except Unreachable as exc:
            reasons.append(str(exc))
            continue
        b.gripper = f"{arm} gripper"
        return motion
    support = world.support(b.obj)
    fixture = world.fixtures.get(support)
    if reasons and fixture is not None and fixture.spec.kind == "bin":  # a bin's slots are snug (place_motion)
        raise Unreachable(f"{b.obj} sits snug in {support}: the fingers cannot reach down around it there"
                          f" ({'; '.join(reasons)}); to take back the put that placed it there, send 'undo'")
    raise Unreachable("; ".join(reasons) or "no free gripper")
