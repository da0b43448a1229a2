"""Shared by the body tests: natural scripts written from the seed's recipe, and contact checks
made with PyBullet directly (independent of the planner's own collision model)."""

from __future__ import annotations

import pybullet as p

from executive.session.teaching import TeachingSession
from studies.natural import natural_risotto  # noqa: F401  (re-exported for the tests)


def session(world, task: str) -> TeachingSession:
    s = TeachingSession(world, None, task=task, instructor="t", scenario=task)
    s.start()
    return s


def penetrations(world, allowed: set[frozenset[str]] = frozenset(), depth: float = 1e-3) -> list[str]:
    """Every pair (robot link or held object, other body) PyBullet finds interpenetrating by more
    than `depth`, except the `allowed` name pairs ('gripper' stands for any of an arm's gripper
    links). Held objects are checked against everything, each other and the robot included."""
    robot = world.robot
    names = {fb.body: n for n, fb in world.fixtures.items()}
    names.update({ob.body: n for n, ob in world.objects.items()})
    held = {world.objects[h.obj].body: (arm, h.obj) for arm, h in world.held.items()}
    gripper = {robot.link_index[f"{pre}_{part}"] for pre in ("l", "r")
               for part in ("wrist_roll_link", "gripper_l_finger_link", "gripper_r_finger_link")}
    out = []
    for body, name in names.items():
        if body in held:
            continue
        for pt in p.getClosestPoints(robot.body, body, 0.0, physicsClientId=world.client):
            if pt[8] < -depth:
                part = "gripper" if pt[3] in gripper else robot.link_name[pt[3]]
                if frozenset((part, name)) not in allowed:
                    out.append(f"{robot.link_name[pt[3]]} in {name} ({pt[8]:.4f} m)")
    for hb, (arm, obj) in held.items():
        for body, name in names.items():
            if body == hb:
                continue
            if any(pt[8] < -depth for pt in p.getClosestPoints(hb, body, 0.0, physicsClientId=world.client)):
                if frozenset((obj, name)) not in allowed:
                    out.append(f"held {obj} in {name}")
        own = {robot.link_index[f"{arm[0]}_{part}"] for part in ("wrist_roll_link", "gripper_l_finger_link",
                                                                  "gripper_r_finger_link")}
        for pt in p.getClosestPoints(hb, robot.body, 0.0, physicsClientId=world.client):
            if pt[8] < -depth and pt[4] not in own:
                out.append(f"held {obj} in robot link {robot.link_name[pt[4]]}")
    return sorted(set(out))
