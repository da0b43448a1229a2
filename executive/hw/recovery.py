"""Backing out of a contact: a motion stopped part-way never leaves the world interpenetrating.

A `Motion` records the robot's configuration (every joint, the base, what each gripper holds and
where the held objects are) after each slice, with the contacts that slice was allowed. When a slice ends in contact — something moved into
the path after planning, or a slice the plan did not foresee — the motion walks back along those
records to the latest one that touches nothing, restores it exactly, and reports `failed` with the
contact. The next command then plans from a valid state.
"""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as p

from executive.hw import planning


@dataclass(frozen=True)
class Pose:
    """One configuration of the robot and what it holds (cheap: a few dozen floats)."""

    joints: tuple[float, ...]
    base: tuple[float, float, float]
    held: dict
    held_poses: dict
    doors: dict  # refrigerator → hinge angle (a door swung by the hand moves with it)


def record(world) -> Pose:
    robot = world.robot
    n = p.getNumJoints(robot.body, physicsClientId=world.client)
    joints = tuple(s[0] for s in p.getJointStates(robot.body, list(range(n)), physicsClientId=world.client))
    held_poses = {h.obj: tuple(map(tuple, world.object_pose(h.obj))) for h in world.held.values()}
    return Pose(joints, robot.base(), dict(world.held), held_poses, world.door_angles())


def restore(world, pose: Pose) -> None:
    robot = world.robot
    robot.set_base(*pose.base)
    for j, q in enumerate(pose.joints):
        p.resetJointState(robot.body, j, q, physicsClientId=world.client)
    robot.hold()
    world.set_door_angles(pose.doors)
    was = {h.obj for h in world.held.values()}
    world.held.clear()
    world.held.update(pose.held)
    now = {h.obj for h in world.held.values()}
    for obj in was | now:  # a held object is kinematic (mass 0), a free one has its mass back
        ob = world.objects[obj]
        p.changeDynamics(ob.body, -1, mass=0.0 if obj in now else ob.spec.mass, physicsClientId=world.client)
    for obj, (pos, orn) in pose.held_poses.items():
        world.set_object_pose(obj, pos, orn)
    world.follow_held()


def back_out(world, trail: list[tuple[Pose, "planning.Allow | None"]]) -> str:
    """Restore the latest configuration in `trail` that makes no contact beyond those its slice
    allowed (the motion's start, allow None, when none is free); return where the robot stopped."""
    for k in range(len(trail) - 1, -1, -1):
        pose, allow = trail[k]
        restore(world, pose)
        if allow is None or planning.contact(world, allow) is None:
            if k == 0:
                return "backed out to where the motion started"
            steps = len(trail) - 1 - k
            return "backed out to the last free configuration" + (f" ({steps} slices back)" if steps else "")
    return "backed out to where the motion started"
