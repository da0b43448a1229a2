"""Perception: the physical world read into a discrete State, once per decision.

What the robot "sees" is computed from poses (where each object rests), the grasp record (what
each gripper holds) and the base pose (where the robot stands); it is never copied from what a
skill intended. The opt-in misdetection noise is seeded so reliability tests repeat exactly.
Feature groups a domain adds (the kitchen's contents, stoves, doors) come from the domain hook.
"""

from __future__ import annotations

from executive.hw.world import HOME, World
from executive.vocabulary import GRIPPERS, State


def true_placement(world: World) -> dict[str, str]:
    """Each movable object → the fixture it rests on/in or the gripper holding it (no noise)."""
    return {name: world.support(name) for name in world.objects}


def robot_location(world: World) -> str:
    """`at X` when the base stands at X's station (X last moved to), else `home` or `elsewhere`."""
    at = world.robot_at
    bx, by, byaw = world.robot.base()
    if at is None:
        return "elsewhere"
    if at == HOME:
        hx, hy, _ = world.scenario.robot.home
        return HOME if abs(bx - hx) < 0.02 and abs(by - hy) < 0.02 else "elsewhere"
    return f"at {at}"


def perceive(world: World, *, exact: bool = False) -> State:
    """The State now. `exact`: without misdetection noise and without drawing from the world's
    random generator (the executive's own checks must not change what a noisy run perceives)."""
    features: dict[str, str | bool | int] = {}
    groups = world.scenario.features
    if "objects" in groups:
        placement = true_placement(world)
        if world.noise.misdetection > 0 and not exact:
            fixtures = world.scenario.fixture_names
            for obj, where in placement.items():
                if not where.endswith("gripper") and world.rng.random() < world.noise.misdetection:
                    placement[obj] = fixtures[int(world.rng.integers(len(fixtures)))]
        features.update(placement)
    if "grippers" in groups:
        for gripper in GRIPPERS:
            arm = gripper.split(" ")[0]
            held = world.held.get(arm)
            features[gripper] = held.obj if held else "empty"
    if "robot" in groups:
        features["robot"] = robot_location(world)
    if "rooms" in groups:
        bx, by, _ = world.robot.base()
        features["robot room"] = world.scenario.room_of(bx, by)
    if "layout" in groups:
        features.update(layout(world))
    if "stacks" in groups:
        features.update(stacks(world))
    for d in world.domains:
        for group, report in d.features.items():
            if group in groups:
                features.update(report(world))
    return State(features)


def stacks(world: World) -> dict[str, str]:
    """`plate 1 carries` → `bowl 1` (or `nothing`) for every object with a flat top: what rests on it."""
    tops = [name for name, ob in world.objects.items() if ob.spec.flat_top]
    if not tops:
        return {}
    under = {o: world.resting_under(o) for o in world.objects}
    return {f"{name} carries": ", ".join(sorted(o for o, u in under.items() if u == name)) or "nothing"
            for name in tops}


def layout(world: World) -> dict[str, str]:
    """`bowl 1 layout` → `left of plate 1`: each setting item relative to the anchor item (the first
    kind of the goal's settings, the plate) on the same surface, in that surface's frame; `none`
    while it is not on a setting fixture with an anchor."""
    settings = world.scenario.goal(world.goal_name).settings
    if settings is None:
        return {}
    anchor_kind, *kinds = settings.each
    anchors: dict[str, str] = {}
    for name, ob in world.objects.items():
        if ob.spec.kind == anchor_kind and world.holder_of(name) is None:
            anchors.setdefault(world.support(name), name)
    out = {}
    for name, ob in world.objects.items():
        if ob.spec.kind not in kinds:
            continue
        where = world.support(name)
        anchor = anchors.get(where) if where in settings.fixtures else None
        out[f"{name} layout"] = world.relation(name, anchor) if anchor else "none"
    return out
