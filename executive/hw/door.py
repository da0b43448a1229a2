"""Opening and closing a hinged door (a refrigerator's): the gripper takes the handle and the door
turns on its hinge, the hand on the handle all the way.

A door 0.8 m wide sweeps a quarter disc in front of the cabinet that the robot's own station lies in,
so no arm can swing it from where the robot stands. The robot does what people do: it steps back
and to the handle's side (the *door pose*), takes the handle with the arm on the hinge's side,
pulls the door round, stepping sideways behind it once the door has passed its front, lets go,
tucks the arm and returns to its station (which the open door, beside the hinge, leaves free).
With the right hand full it uses the left (`door_arm`), standing in front of the hinge and backing away
as the door comes round (`GUIDE_OTHER_ARM`); with both full it refuses, saying to put one thing down.
Closing is the same in reverse, from the angle the door stands at.

Everything is planned before anything moves (`door_motion` raises Unreachable naming the obstacle):
each swing slice is a door angle, a base pose and an arm configuration whose tool frame holds the
handle bar (found by IK at that base pose), checked against the whole collision model with the door
at that angle — only the holding gripper may touch the refrigerator. The base pose of each slice
is searched near a guide (`GUIDE`, found once offline by a dynamic programme over a grid of base
poses for the seed's refrigerator, in its frame; the search corrects it for other doors and rooms).
Running sets the door's joint, the base and the arm together per slice, so the door's angle in
PyBullet is what perception reads.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from executive.hw import motion as mo
from executive.hw import planning
from executive.hw.planning import Allow, NoPath
from executive.hw.refrigerator import HANDLE_BAR, OPEN_ANGLE, Refrigerator
from executive.hw.world import World

SWING_STEP = 0.06   # rad of door per slice
GRIP_BACK = 0.10    # m: the hand lines up this far out from the handle before it closes on it
BASE_STEP = 0.06    # m: the most the base moves in one swing slice
ARM_JUMP = 1.2      # rad: the most an arm joint moves in one swing slice (the wrist turning over
#                     near its straight pose; the joint-space line between slices is checked too)
ARM = "right"       # the arm on the hinge's side (the hinge is at the face's right edge)

#: (door angle rad, metres in front of the face, metres from the hinge toward the handle, base yaw
#: offset rad): where the base stands while the door turns, for a 0.8 m door (scaled by width)
GUIDE = ((0.0, 1.0, 0.85, -0.15), (1.0, 1.0, 0.85, -0.15), (1.125, 0.95, 0.75, -0.15),
         (1.25, 0.95, 0.65, -0.15), (1.375, 0.95, 0.55, -0.15), (1.5, 0.95, 0.5, -0.15),
         (1.625, 0.95, 0.45, -0.15), (OPEN_ANGLE, 0.95, 0.45, -0.15))
#: offsets tried around the guide (front, side, yaw), nearest first
_AROUND = sorted(((du, dv, dy) for du in (0.0, -0.05, 0.05, -0.1, 0.1) for dv in (0.0, -0.05, 0.05, -0.1, 0.1)
                  for dy in (0.0, -0.1, 0.1)), key=lambda o: (abs(o[0]) + abs(o[1]) + 0.3 * abs(o[2]), o))


#: the same for the other (left) arm, which a right hand full leaves to turn the door: the robot stands
#: in front of the hinge and backs away as the door comes round (found by the same kind of dynamic
#: programme over a grid of base poses, 0.1 m and 0.15 rad, for the seed's refrigerator)
GUIDE_OTHER_ARM = ((0.0, 1.0, 0.1, -0.15), (0.25, 1.0, 0.1, -0.15), (0.5, 1.0, 0.1, -0.15), (0.75, 1.2, 0.0, -0.15),
                   (1.0, 1.3, 0.0, -0.15), (1.25, 1.4, 0.0, -0.15), (1.5, 1.4, 0.0, -0.15), (OPEN_ANGLE, 1.4, 0.0, -0.15))


def _on_handle(world: World, fridge: Refrigerator, arm: str) -> bool:
    """Whether `arm`'s closed hand is on the handle (a swing halted half-way)."""
    return math.dist(world.robot.tool_pose(arm)[0], fridge.handle_point(fridge.angle())) < 0.01 and \
        world.robot.gripper_gap(arm) < 2 * _BAR_GRIP


def door_arm(world: World, name: str, open_: bool) -> str:
    """The hand that turns `name`'s door: one already on its handle, else the hinge-side (right) hand when
    it is free, else the other (found: a newcomer carrying a cup in the right hand was told to put it down
    before 'open the fridge'). Both full: Unreachable saying to put one thing down."""
    fridge = world.doors[name]
    other = "left" if ARM == "right" else "right"
    for arm in (ARM, other):
        if world.held.get(arm) is None and _on_handle(world, fridge, arm):
            return arm
    for arm in (ARM, other):
        if world.held.get(arm) is None:
            return arm
    raise mo.Unreachable(f"both grippers are full ({world.held[ARM].obj} in the {ARM}, {world.held[other].obj} in the"
                         f" {other}): turning the {name}'s door needs a free hand; put one of them down first, then"
                         f" {'open' if open_ else 'close'} {name}")


def _guide(fridge: Refrigerator, angle: float, arm: str = ARM) -> tuple[float, float, float]:
    """The guide's base pose (world x, y, yaw) at `angle` for the arm on the handle, interpolated."""
    pts = GUIDE if arm == ARM else GUIDE_OTHER_ARM
    for (a0, *g0), (a1, *g1) in zip(pts, pts[1:]):
        if angle <= a1 or (a1, *g1) == pts[-1]:
            t = min(max((angle - a0) / (a1 - a0), 0.0), 1.0)
            u, v, dyaw = (x0 + t * (x1 - x0) for x0, x1 in zip(g0, g1))
            break
    return _base_from(fridge, u, v, dyaw)


def _base_from(fridge: Refrigerator, u: float, v: float, dyaw: float) -> tuple[float, float, float]:
    g = fridge.geometry
    scale = g.width / 0.8
    hx, hy = g.hinge
    x, y = fridge.to_world(hx - u * scale, hy + v * scale)
    return (x, y, fridge.yaw + dyaw)


def _grip_quat(fridge: Refrigerator, angle: float, up: bool) -> np.ndarray:
    """The tool frame holding the bar: x into the door, fingers opening along it, z vertical."""
    x = fridge.pull_direction(angle)
    z = np.array([0.0, 0.0, 1.0 if up else -1.0])
    return mo._quat_of(np.stack([x, np.cross(z, x), z], axis=1))


def _held_q(world: World, fridge: Refrigerator, angle: float, seed: np.ndarray | None, allow: Allow,
            point=None, arm: str = ARM) -> np.ndarray | None:
    """Arm joints holding the handle at `angle` from the base pose the robot has now, free of contact."""
    target = np.asarray(fridge.handle_point(angle) if point is None else point, float)
    best = None
    for up in (True, False):
        q = world.robot.solve_ik(arm, target, _grip_quat(fridge, angle, up), q_seed=seed,
                                 local_first=seed is not None)
        if q is None or (seed is not None and float(np.max(np.abs(q - seed))) > ARM_JUMP):
            continue
        free = planning.free(world, arm, q, allow) is None
        if free and seed is not None and float(np.max(np.abs(q - seed))) > planning.CHECK_STEP:
            free = planning.free_path(world, arm, [seed, q], allow)
        if free:
            cost = 0.0 if seed is None else float(np.max(np.abs(q - seed)))
            if best is None or cost < best[0]:
                best = (cost, q)
    return None if best is None else best[1]


def _swing(world: World, fridge: Refrigerator, name: str, angles: list[float], allow: Allow,
           ends=None, start=None, arm: str = ARM) -> list[tuple[float, tuple[float, float, float], np.ndarray]]:
    """(angle, base pose, arm joints) per slice along `angles`, the other arm at the ready pose.
    `ends(angle, q)` must accept the first and the last slice's arm (the hand can get on and off the
    handle there); `start` (base pose, arm joints): the hand already holds the handle there."""
    out: list[tuple[float, tuple[float, float, float], np.ndarray]] = []
    other = "left" if arm == "right" else "right"
    world.robot.set_arm_q(other, world.robot.home_q(other))
    world.follow_held()
    prev_base, prev_q = None, None
    if start is not None:
        prev_base, prev_q = start
        out.append((angles[0], *start))
        angles = angles[1:] or angles
    for angle in angles:
        fridge.set_angle(angle)
        gx, gy, gyaw = _guide(fridge, angle, arm)
        c, s = math.cos(fridge.yaw), math.sin(fridge.yaw)
        found = None
        # near the guide first, then near where the base stood at the last slice
        candidates = [(gx - du * c - dv * s, gy - du * s + dv * c, gyaw + dy) for du, dv, dy in _AROUND]
        if prev_base is not None:
            px, py, pyaw = prev_base
            candidates += [(px - du * c - dv * s, py - du * s + dv * c, pyaw + dy) for du, dv, dy in _AROUND]
        for base in candidates:
            if prev_base is not None and (math.dist(base[:2], prev_base[:2]) > BASE_STEP
                                          or abs(mo._wrap(base[2] - prev_base[2])) > 0.12):
                continue
            world.robot.set_base(*base)
            world.robot.set_arm_q(arm, world.robot.home_q(arm) if prev_q is None else prev_q)
            world.follow_held()
            q = _held_q(world, fridge, angle, prev_q, allow, arm=arm)
            at_end = angle == angles[-1] or (angle == angles[0] and start is None)
            if q is not None and ends is not None and at_end and not ends(angle, q):
                q = None
            if q is not None:
                found = (base, q)
                break
        if found is None:
            world.robot.set_base(*(prev_base or (gx, gy, gyaw)))
            world.robot.set_arm_q(arm, world.robot.home_q(arm) if prev_q is None else prev_q)
            hit = planning.contact(world, allow)
            why = f"the {planning.obstacle(hit, arm)} is in the way: {hit}" if hit else \
                f"the {arm} hand cannot follow the handle from anywhere the base has room to stand"
            raise NoPath(f"the {name}'s door cannot turn past {math.degrees(angle):.0f}°: {why}")
        prev_base, prev_q = found
        out.append((angle, *found))
    return out


def _angles(start: float, goal: float) -> list[float]:
    n = max(1, int(math.ceil(abs(goal - start) / SWING_STEP)))
    return [start + (goal - start) * i / n for i in range(n + 1)]


def door_motion(world: World, name: str, open_: bool, effect) -> mo.Motion:
    """Open (to OPEN_ANGLE) or close (to 0) the door of fixture `name`, from the angle it stands at.

    Legs: both arms to the ready pose; the base from the station to where the arm can reach out;
    the arm out; the base to the door pose; the hand onto the handle; the swing; the hand off the
    handle; the base a step back; the arm to the ready pose; the base back to where it started.
    A swing halted half-way (the hand still on the handle) goes on from where it stopped and ends at
    the station. `effect` runs when the swing is done (a halted motion changes nothing symbolic).
    Raises Unreachable (with the obstacle) when any leg is blocked.
    """
    fridge = world.doors[name]
    start_angle = fridge.angle()
    arm = door_arm(world, name, open_)
    goal = OPEN_ANGLE if open_ else 0.0
    start = world.robot.base()
    # a halted swing left the hand on the handle: the swing goes on from there
    holding = _on_handle(world, fridge, arm)
    # back to where the robot stood afterwards (its station, when a halted swing left it beside the door)
    station = _station(world, name) if holding else start
    free = mo._allow()
    grip = Allow(grip=frozenset({name}), arm=arm)
    legs: list = []
    with planning.scope(world):
        for each in world.robot.ARMS:  # the ready pose first, as before any drive
            if holding and each == arm:
                continue
            q, home = world.robot.arm_q(each), world.robot.home_q(each)
            if float(np.max(np.abs(q - home))) > 1e-6:
                path = mo._plan(planning.arm_path, world, each, q, home, free, what=f"the ready pose of the {each} arm")
                legs.append(mo._leg_joint(world, each, path, free))
            world.robot.set_arm_q(each, home)
            world.follow_held()

        def ends(angle: float, q: np.ndarray) -> bool:  # the hand gets on and off the handle here
            return _off_path(world, fridge, angle, q, free, arm) is not None

        try:
            swing = _swing(world, fridge, name, _angles(start_angle, goal), grip, ends,
                           start=(start, world.robot.arm_q(arm)) if holding else None, arm=arm)
        except NoPath as exc:
            raise mo.Unreachable(str(exc)) from exc
        first_angle, first_pose, q_first = swing[0]
        onto, untuck, drive_in, away_in = [], [], [], start
        if not holding:
            fridge.set_angle(first_angle)
            world.robot.set_base(*first_pose)
            onto = list(reversed(_off_path(world, fridge, first_angle, q_first, free, arm)))
            away_in, untuck, drive_in = _clear_away(world, first_pose, onto[0], start, free, f"the {name}'s handle",
                                                    arm)
        last_angle, last_pose, q_last = swing[-1]
        fridge.set_angle(last_angle)
        world.robot.set_base(*last_pose)
        off = _off_path(world, fridge, last_angle, q_last, free, arm)
        away_out, tuck, drive_out = _clear_away(world, last_pose, off[-1], station, free,
                                                f"back from the {name}'s door", arm)
    drive_in = _reverse(drive_in, away_in)
    step_in = mo._base_poses(away_in, first_pose) if not holding else []
    step_out = mo._base_poses(last_pose, away_out)

    def slices() -> Iterator[None]:
        for leg in legs:
            yield from leg()
        if not holding:
            yield from mo._run_base(world, drive_in, free)
            yield from mo._gripper_slices(world, arm, 0.09, 2)
            yield from mo._leg_joint(world, arm, list(reversed(untuck)), free)()
            yield from mo._run_base(world, step_in, free)
            yield from mo._leg_path(world, arm, onto[1:], free, mo.CART_SPEED, GRIP_BACK)()
            yield from mo._gripper_slices(world, arm, _BAR_GRIP, 2)
        prev = swing[0]
        for angle, base, q in swing[1:]:
            fridge.set_angle(angle)
            world.robot.set_base(*base)
            world.robot.set_arm_q(arm, q)
            world.follow_held()
            moved = math.dist(fridge.handle_point(angle), fridge.handle_point(prev[0]))
            world.sim_time += max(moved / mo.CART_SPEED, math.dist(base[:2], prev[1][:2]) / mo.BASE_SPEED)
            mo._check(world, grip)
            prev = (angle, base, q)
            yield
        if effect is not None:
            effect()
        yield from mo._gripper_slices(world, arm, 0.09, 2)
        yield from mo._leg_path(world, arm, off[1:], free, mo.CART_SPEED, GRIP_BACK)()
        yield from mo._run_base(world, step_out, free)
        yield from mo._leg_joint(world, arm, tuck, free)()
        yield from mo._run_base(world, drive_out, free)

    verb = "open" if open_ else "close"
    return mo.Motion(world, slices(), f"{verb} the {name} with the {arm} arm")


_BAR_GRIP = HANDLE_BAR + 0.002  # the fingers close on the bar's sides (kinematic hold)


def _pre_point(fridge: Refrigerator, angle: float) -> np.ndarray:
    return np.asarray(fridge.handle_point(angle)) - GRIP_BACK * fridge.pull_direction(angle)


def _station(world: World, name: str) -> tuple[float, float, float]:
    """The fixture's station, or as little behind it as the floor's clearance needs (as `move to`)."""
    from executive.hw.navigation import clear_behind
    station = world.station(name)
    return clear_behind(world, *station) or station


def _reverse(poses, start):
    """Base slices run backwards: from the last pose to `start` (the timing of each kept)."""
    pts = [start] + [pp for pp, _ in poses]
    return [(pts[i - 1], poses[i - 1][1]) for i in range(len(poses), 0, -1)]


def _drive(world: World, a, b, arms, allow: Allow, what: str):
    """Base slices from `a` to `b` (arms at `arms`): straight, else sideways first then forward, else
    forward first (the open door stands beside the straight line)."""
    yaw = b[2]
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = b[0] - a[0], b[1] - a[1]
    fwd = dx * c + dy * s
    side = (a[0] + fwd * c, a[1] + fwd * s, yaw)          # forward first, then sideways
    lateral = (b[0] - fwd * c, b[1] - fwd * s, a[2])      # sideways first, then forward
    last: NoPath | None = None
    for via in ((), (lateral,), (side,)):
        poses, here = [], a
        for target in (*via, b):
            poses += mo._base_poses(here, target)
            here = target
        try:
            planning.check_base_slices(world, [pp for pp, _ in poses], arms, allow, what)
            return poses
        except NoPath as exc:
            last = exc
    raise last


def _clear_away(world: World, pose, q_off: np.ndarray, station, allow: Allow, what: str, arm: str = ARM):
    """Where the base steps back to from `pose` (the arm held still at `q_off`, just off the handle)
    until the arm can tuck to the ready pose and the base drive to `station`; returns that base pose,
    the tuck path and the drive's slices. Raises Unreachable naming what is in the way."""
    other = "left" if arm == "right" else "right"
    held_still = {arm: q_off, other: world.robot.home_q(other)}
    home = {a: world.robot.home_q(a) for a in world.robot.ARMS}
    c, s = math.cos(pose[2]), math.sin(pose[2])
    back, left = (-c, -s), (-s, c)  # the robot's backward and leftward (away from the hinge)
    diag = ((back[0] + left[0]) / math.sqrt(2), (back[1] + left[1]) / math.sqrt(2))
    last: Exception | None = None
    tries = [(0.0, back)] + [(r, d) for r in (0.1, 0.2, 0.3, 0.4, 0.5) for d in (back, left, diag)]
    for r, (dx, dy) in tries:
        away = (pose[0] + r * dx, pose[1] + r * dy, pose[2])
        try:
            with planning.scope(world):
                if r:
                    planning.check_base_slices(world, [pp for pp, _ in mo._base_poses(pose, away)], held_still,
                                               allow, what)
                world.robot.set_base(*away)
                tuck = planning.arm_path(world, arm, q_off, home[arm], allow, what=f"the ready pose of the {arm} arm")
                drive = _drive(world, away, station, home, allow, what)
            return away, tuck, drive
        except NoPath as exc:
            last = exc
    raise mo.Unreachable(str(last))


def _off_path(world: World, fridge: Refrigerator, angle: float, q: np.ndarray, allow: Allow, arm: str = ARM):
    """The open hand's straight way off the handle held at `q`, GRIP_BACK out along the door's normal
    (joint waypoints, `q` first), touching nothing; None when the arm cannot move so."""
    gap = world.robot.gripper_gap(arm)
    with planning.scope(world):
        world.robot.set_arm_q(arm, q)
        quat = world.robot.tool_pose(arm)[1]
        world.robot.set_gripper(arm, 0.09)
        try:
            a = np.asarray(fridge.handle_point(angle))
            path = world.robot.cartesian_path(arm, a, _pre_point(fridge, angle), 5, quat=quat, q_seed=q)
            if path is None or float(np.max(np.abs(path[0] - q))) > 1e-3 or \
                    not planning.free_path(world, arm, path, allow):
                return None
            return path
        finally:
            world.robot.set_gripper(arm, gap)
