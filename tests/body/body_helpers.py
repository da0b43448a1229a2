"""Shared by the body tests: natural scripts written from the seed's recipe, and contact checks
made with PyBullet directly (independent of the planner's own collision model)."""

from __future__ import annotations

import pybullet as p

from executive.session.teaching import TeachingSession


def session(world, task: str) -> TeachingSession:
    s = TeachingSession(world, None, task=task, instructor="t", scenario=task)
    s.start()
    return s


def fetch_pour(src: str, dst: str, amount: str, back: str = "table") -> list[str]:
    return [f"move to {src}", f"pick up {src}", f"move to {dst}", f"pour {src} into {dst} {amount}",
            f"move to {back}", f"put {src} on {back}"]


def chop_and_add(food: str) -> list[str]:
    """How a new user chops: knife, food to the board, chop, knife *down* (where it is: on the board
    or beside it), the food into the pan, the empty cup back to the table."""
    return ["move to knife", "pick up knife", f"move to {food}", f"pick up {food}", "move to cutting board",
            f"put {food} on cutting board", f"chop {food}", "put knife down", f"pick up {food}",
            "move to sauce pan", f"pour {food} into sauce pan all", "move to table", f"put {food} on table"]


def natural_risotto() -> list[str]:
    """Figure 6.10 in the canonical language, the way a first-time instructor reads it: go to the
    stove and light it first, put knives and spoons *down*, stir with a spoon kept in hand."""
    return (["move to stove", "turn on stove"] + fetch_pour("olive oil", "sauce pan", "2 tbsp")
            + chop_and_add("mushrooms") + ["wait 5 min", "move to sauce pan", "pick up sauce pan", "move to bowl",
                                           "pour sauce pan into bowl all", "move to stove", "put sauce pan on stove"]
            + fetch_pour("olive oil", "sauce pan", "1 tbsp") + chop_and_add("shallots")
            + fetch_pour("rice", "sauce pan", "2 cup")
            + ["move to spoon", "pick up spoon", "move to sauce pan", "stir sauce pan", "wait 2 min", "put spoon down"]
            + fetch_pour("white wine", "sauce pan", "1 cup")
            + ["move to spoon", "pick up spoon", "move to chicken broth", "pick up chicken broth", "move to sauce pan"]
            + ["pour chicken broth into sauce pan 1/2 cup", "stir sauce pan"] * 4
            + ["put spoon down", "move to table", "put chicken broth on table"]
            + ["move to stove", "turn off stove", "move to bowl", "pick up bowl", "move to sauce pan",
               "pour bowl into sauce pan all", "move to table", "put bowl on table"]
            + chop_and_add("chives") + fetch_pour("parmesan cheese", "sauce pan", "1/2 cup")
            + ["move to spoon", "pick up spoon", "stir sauce pan", "put spoon down", "done"])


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
