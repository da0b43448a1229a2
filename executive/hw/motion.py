"""Motion primitives: planned up front, then run one slice per tick.

Planning (inverse kinematics for every waypoint) happens when a primitive is created, so a motion
that cannot be done is refused before anything moves — a command never half-runs. Running is a
generator advanced one slice at a time, so a behaviour-tree leaf never blocks and can be halted
between any two slices. Motion is kinematic; each slice is checked for collisions and advances
simulated time by the time the slice would take at the robot's speeds.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np
import pybullet as p

from executive.hw.world import World

BASE_SPEED = 0.5  # m/s
BASE_SLICE = 0.05  # m per slice
ARM_SPEED = 1.2  # rad/s, largest joint
ARM_SLICE = 0.12  # rad per slice
CART_SPEED = 0.2  # m/s, tool frame
CART_SLICE = 0.02  # m per slice
GRIPPER_TIME = 0.4  # s to open or close
LIFT = 0.12  # m above the object/target for approach and retreat
PLACE_LIFT = 0.2  # m: a carried object comes down from higher, clear of the things standing around
GRASP_DEPTH = 0.012  # m below an object's top where the fingers close


class Unreachable(Exception):
    """A motion that cannot be planned; the message says why (refusal reason)."""


class MotionFailed(Exception):
    """A motion that stopped part-way (a collision); the message says why."""


class Motion:
    """A planned motion, run slice by slice; `step()` returns True once finished (ok or not)."""

    def __init__(self, world: World, slices: Iterator[None], description: str) -> None:
        self.world = world
        self.description = description
        self._slices = slices
        self.finished = False
        self.ok = False
        self.reason: str | None = None
        self.slices_run = 0

    def step(self) -> bool:
        if self.finished:
            return True
        try:
            next(self._slices)
            self.slices_run += 1
        except StopIteration:
            self.finished, self.ok = True, True
        except MotionFailed as exc:
            self.finished, self.ok, self.reason = True, False, str(exc)
        return self.finished

    def run(self) -> bool:
        """Run to the end at once (scripts, tests)."""
        while not self.step():
            pass
        return self.ok

    def halt(self) -> None:
        """Stop between slices: the robot stays where it is (the caller decides whether to undo)."""
        if not self.finished:
            self._slices.close()
            self.finished, self.ok, self.reason = True, False, "halted"


def chain(world: World, motions: list[Callable[[], Iterator[None]]]) -> Iterator[None]:
    for make in motions:
        yield from make()


# -- checks -----------------------------------------------------------------------------------------
def _check(world: World, ignore: set[str], arm: str | None = None) -> None:
    """Raise MotionFailed if the robot (or what it holds) touches anything it should not."""
    others = world.obstacle_bodies(exclude=ignore)
    hits = world.robot.collisions(others, margin=0.0, arm=arm)
    if hits:
        link, body = hits[0]
        raise MotionFailed(f"collision: robot link {link} touches {world.body_name(body)}")
    for h in world.held.values():
        held_body = world.objects[h.obj].body
        for other in others:
            if p.getClosestPoints(held_body, other, 0.0, physicsClientId=world.client):
                raise MotionFailed(f"collision: held {h.obj} touches {world.body_name(other)}")


# -- base -------------------------------------------------------------------------------------------
def base_motion(world: World, target: tuple[float, float, float], *, ignore: set[str] = frozenset()) -> Motion:
    start = world.robot.base()
    return Motion(world, _base_slices(world, start, target, ignore), f"base to ({target[0]:.2f}, {target[1]:.2f})")


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _base_slices(world: World, start, target, ignore: set[str]) -> Iterator[None]:
    dist = math.hypot(target[0] - start[0], target[1] - start[1])
    dyaw = _wrap(target[2] - start[2])
    n = max(1, int(math.ceil(max(dist / BASE_SLICE, abs(dyaw) / 0.2))))
    for i in range(1, n + 1):
        f = i / n
        world.robot.set_base(start[0] + f * (target[0] - start[0]), start[1] + f * (target[1] - start[1]),
                             start[2] + f * dyaw)
        world.follow_held()
        world.sim_time += dist / n / BASE_SPEED + abs(dyaw) / n / 0.6
        _check(world, ignore)
        yield


def route_motion(world: World, target: tuple[float, float, float], *, ignore: set[str] = frozenset()) -> Motion:
    """Tuck both arms to the ready pose, then drive to `target` along a collision-free route (straight
    if clear, else via waypoints): an arm left reaching over a table would sweep it while driving."""
    from executive.hw.navigation import NoRoute, route
    start = world.robot.base()
    try:
        poses = route(world, start, target)
    except NoRoute as exc:
        raise Unreachable(f"{exc} to ({target[0]:.2f}, {target[1]:.2f})") from exc

    def slices() -> Iterator[None]:
        for arm in world.robot.ARMS:
            if float(np.max(np.abs(world.robot.arm_q(arm) - world.robot.home_q(arm)))) > 1e-6:
                yield from _joint_slices(world, arm, world.robot.home_q(arm), ignore)
        here = start
        for pose in poses:
            yield from _base_slices(world, here, pose, ignore)
            here = pose

    return Motion(world, slices(), f"base to ({target[0]:.2f}, {target[1]:.2f}) via {len(poses) - 1} waypoints")


# -- arm --------------------------------------------------------------------------------------------
def _joint_slices(world: World, arm: str, q_to: np.ndarray, ignore: set[str]) -> Iterator[None]:
    q_from = world.robot.arm_q(arm)
    path = world.robot.interpolate(q_from, q_to, max_step_rad=ARM_SLICE)
    for q in path:
        step = float(np.max(np.abs(q - world.robot.arm_q(arm))))
        world.robot.set_arm_q(arm, q)
        world.follow_held()
        world.sim_time += step / ARM_SPEED
        _check(world, ignore)
        yield


def _path_slices(world: World, arm: str, path: list[np.ndarray], length: float, ignore: set[str]) -> Iterator[None]:
    for q in path:
        world.robot.set_arm_q(arm, q)
        world.follow_held()
        world.sim_time += length / max(len(path), 1) / CART_SPEED
        _check(world, ignore)
        yield


def _gripper_slices(world: World, arm: str, gap: float, steps: int = 4) -> Iterator[None]:
    start = world.robot.gripper_gap(arm)
    for i in range(1, steps + 1):
        world.robot.set_gripper(arm, start + (gap - start) * i / steps)
        world.sim_time += GRIPPER_TIME / steps
        yield


def _solve(world: World, arm: str, pos, what: str, q_seed=None) -> np.ndarray:
    q = world.robot.solve_ik(arm, np.asarray(pos, float), None, q_seed=q_seed)
    if q is None:
        raise Unreachable(f"the {arm} arm cannot reach {what} from where the robot stands")
    return q


def _cartesian(world: World, arm: str, q_start: np.ndarray, a, b, what: str) -> list[np.ndarray]:
    a, b = np.asarray(a, float), np.asarray(b, float)
    steps = max(2, int(math.ceil(np.linalg.norm(b - a) / CART_SLICE)))
    saved = world.robot.arm_q(arm)
    world.robot.set_arm_q(arm, q_start)
    try:
        path = world.robot.cartesian_path(arm, a, b, steps)
    finally:
        world.robot.set_arm_q(arm, saved)
    if path is None:
        raise Unreachable(f"the {arm} arm cannot move straight {what}")
    return path


def _support_chain(world: World, support: str) -> set[str]:
    """A support and what it stands on when it is thin (a placemat, a board): fingertips closing on a
    flat object reach below the mat's top."""
    out = {support}
    fb = world.fixtures.get(support)
    if fb is not None and fb.spec.on is not None and fb.spec.size[2] < 0.03:
        out.add(fb.spec.on)
    return out


def pick_motion(world: World, arm: str, obj: str, *, slip: bool = False) -> Motion:
    """Approach `obj` from above, close the gripper on it, lift. `slip`: the grasp fails (noise)."""
    pos, orn = world.object_pose(obj)
    ob = world.objects[obj]
    top = pos[2] + ob.height / 2
    grasp = np.array([pos[0], pos[1], top - min(GRASP_DEPTH, ob.height / 2)])
    above = grasp + np.array([0, 0, LIFT])
    q_above = _solve(world, arm, above, f"above {obj}", q_seed=world.robot.arm_q(arm))
    down = _cartesian(world, arm, q_above, above, grasp, f"down to {obj}")
    up = list(reversed(down))
    width = min(ob.footprint)
    below = set(world.stack(world.support(obj)))
    ignore_down = {obj} | below | _support_chain(world, world.support(obj))

    def slices() -> Iterator[None]:
        yield from _gripper_slices(world, arm, 0.09, 2)
        yield from _joint_slices(world, arm, q_above, {obj})
        yield from _path_slices(world, arm, down, LIFT, ignore_down)
        yield from _gripper_slices(world, arm, max(width - 0.002, 0.0))
        if not slip:
            tpos, torn = world.robot.tool_pose(arm)
            opos, oorn = world.object_pose(obj)
            inv_pos, inv_orn = p.invertTransform(tpos.tolist(), torn.tolist())
            from executive.hw.world import Held
            world.held[arm] = Held(obj, p.multiplyTransforms(inv_pos, inv_orn, opos.tolist(), oorn.tolist()))
            p.changeDynamics(ob.body, -1, mass=0.0, physicsClientId=world.client)
        else:
            yield from _gripper_slices(world, arm, 0.09, 2)
        yield from _path_slices(world, arm, up, LIFT, ignore_down)

    return Motion(world, slices(), f"pick {obj} with {arm} arm")


def place_motion(world: World, arm: str, target: tuple[float, float, float], support: str) -> Motion:
    """Carry the held object above `target` (its centre), lower it, release, retreat, let it settle."""
    held = world.held[arm]
    obj = held.obj
    ob = world.objects[obj]
    # The object keeps its pose in the tool frame, and the tool ends pointing down with the yaw IK
    # picks near the arm's current joints: solve that orientation first, then the tool position
    # that puts the object's centre at `target` under it (the ready pose is not top-down, so the
    # object's orientation now says nothing about its orientation when it is set down).
    guess = np.asarray(target, float) + np.array([0, 0, held.grasp[0][0] + PLACE_LIFT])
    q_guess = _solve(world, arm, guess, f"above {support}", q_seed=world.robot.arm_q(arm))
    saved = world.robot.arm_q(arm)
    world.robot.set_arm_q(arm, q_guess)
    _, tquat = world.robot.tool_pose(arm)
    world.robot.set_arm_q(arm, saved)
    world.follow_held()
    rot = np.array(p.getMatrixFromQuaternion(tquat.tolist())).reshape(3, 3)
    tool_at = np.asarray(target, float) - rot @ np.asarray(held.grasp[0]) + np.array([0, 0, 0.002])
    above = tool_at + np.array([0, 0, PLACE_LIFT])
    q_above = world.robot.solve_ik(arm, above, tquat, q_seed=q_guess)
    if q_above is None:
        raise Unreachable(f"the {arm} arm cannot reach above {support} from where the robot stands")
    saved = world.robot.arm_q(arm)
    world.robot.set_arm_q(arm, q_above)
    try:
        down = world.robot.cartesian_path(arm, above, tool_at, max(2, int(math.ceil(PLACE_LIFT / CART_SLICE))),
                                          quat=tquat, q_seed=q_above)
    finally:
        world.robot.set_arm_q(arm, saved)
        world.follow_held()
    if down is None:
        raise Unreachable(f"the {arm} arm cannot move straight down to {support}")
    up = list(reversed(down))
    neighbours = {o for o in world.objects if o != obj and world.holder_of(o) is None and world.support(o) == support}
    ignore_down = {obj} | _support_chain(world, support) | neighbours

    def slices() -> Iterator[None]:
        yield from _joint_slices(world, arm, q_above, set())
        yield from _path_slices(world, arm, down, PLACE_LIFT, ignore_down)
        yield from _gripper_slices(world, arm, 0.09)
        del world.held[arm]
        p.changeDynamics(ob.body, -1, mass=ob.spec.mass, physicsClientId=world.client)
        yield from _path_slices(world, arm, up, PLACE_LIFT, ignore_down)
        world.settle(36)
        yield

    return Motion(world, slices(), f"place {obj} on {support} with {arm} arm")


def arm_home_motion(world: World, arm: str) -> Motion:
    q = world.robot.home_q(arm)
    return Motion(world, _joint_slices(world, arm, q, set()), f"{arm} arm home")


# -- kitchen arm motions ----------------------------------------------------------------------------
def _joint_to(world: World, arm: str, pos, what: str, q_seed=None) -> np.ndarray:
    return _solve(world, arm, pos, what, q_seed=world.robot.arm_q(arm) if q_seed is None else q_seed)


def _dwell(world: World, seconds: float, slices: int = 2) -> Iterator[None]:
    for _ in range(slices):
        world.sim_time += seconds / slices
        yield


def held_bottom_offset(world: World, arm: str) -> float:
    """How far the held object's bottom hangs below a downward-pointing tool frame (0: empty hand).
    Objects are grasped from above, so the grasp offset lies along the tool's approach axis."""
    held = world.held.get(arm)
    if held is None:
        return 0.0
    return float(held.grasp[0][0] + world.objects[held.obj].height / 2)


def _tool_quat_at(world: World, arm: str, q: np.ndarray) -> np.ndarray:
    saved = world.robot.arm_q(arm)
    world.robot.set_arm_q(arm, q)
    quat = world.robot.tool_pose(arm)[1]
    world.robot.set_arm_q(arm, saved)
    world.follow_held()
    return quat


def visit_motion(world: World, arm: str, points: list[tuple[float, float, float]], *, ignore: set[str],
                 what: str, dwell: float = 0.0, effect=None, via_home: bool = False) -> Motion:
    """Move the tool to the first of `points`, then straight from point to point (gripper down, its
    yaw kept), then back out the same way to where the arm started (or the ready pose, `via_home`).

    Every point is solved before anything moves (an unreachable point refuses the command). Straight
    legs keep a carried object level and on a known line; a leg that cannot be straight falls back to
    a joint-space move. `effect` runs after the last point, before the return, so a halted motion
    changes nothing symbolic.
    """
    q_start = world.robot.home_q(arm) if via_home else world.robot.arm_q(arm)
    first = _solve(world, arm, points[0], what, q_seed=q_start)
    quat = _tool_quat_at(world, arm, first)
    path = [first]  # dense joint waypoints from the first point on
    for a, b in zip(points, points[1:]):
        steps = max(1, int(math.ceil(math.dist(a, b) / CART_SLICE)))
        leg = world.robot.cartesian_path(arm, a, b, steps, quat=quat, q_seed=path[-1])
        if leg is None:
            q = world.robot.solve_ik(arm, np.asarray(b, float), quat, q_seed=path[-1])
            if q is None:
                q = _solve(world, arm, b, what, q_seed=path[-1])
            leg = [path[-1], q]
        path += leg[1:]

    def slices() -> Iterator[None]:
        if via_home:
            yield from _joint_slices(world, arm, q_start, ignore)
        for q in path:
            yield from _joint_slices(world, arm, q, ignore)
        if dwell:
            yield from _dwell(world, dwell)
        if effect is not None:
            effect()
        for q in [*reversed(path[:-1]), q_start]:  # back out the way it came in
            yield from _joint_slices(world, arm, q, ignore)

    return Motion(world, slices(), what)


def pour_motion(world: World, arm: str, target: str, seconds: float, effect) -> Motion:
    """Hold the source just above `target`, pour for `seconds`, bring the arm back."""
    pos, _ = world.object_pose(target)
    top = pos[2] + world.objects[target].height / 2
    hang = held_bottom_offset(world, arm)
    point = (float(pos[0]), float(pos[1]), float(top + 0.03 + hang))
    high = (point[0], point[1], max(point[2] + 0.15, float(world.robot.tool_pose(arm)[0][2])))
    return visit_motion(world, arm, [high, point], ignore={target}, what=f"the {arm} arm over {target}",
                        dwell=seconds, effect=effect)


def stroke_motion(world: World, arm: str, target: str, *, depth: float, strokes: int, seconds: float,
                  effect, circle: float = 0.0) -> Motion:
    """Tool strokes into `target` (chopping: up and down; stirring: a small circle at depth)."""
    pos, _ = world.object_pose(target)
    top = pos[2] + world.objects[target].height / 2
    hang = held_bottom_offset(world, arm)
    above = (float(pos[0]), float(pos[1]), float(top + hang + 0.05))
    high = (above[0], above[1], max(above[2] + 0.1, float(world.robot.tool_pose(arm)[0][2])))
    low = top + hang - depth
    points = [high, above]
    for i in range(strokes):
        if circle:
            a = 2 * math.pi * i / strokes
            points.append((above[0] + circle * math.cos(a), above[1] + circle * math.sin(a), float(low)))
        else:
            points += [(above[0], above[1], float(low)), above]
    points += [above, high]
    ignore = {target, world.support(target)}
    return visit_motion(world, arm, points, ignore=ignore, what=f"the {arm} arm at {target}",
                        dwell=seconds, effect=effect)


def press_motion(world: World, arm: str, point: tuple[float, float, float], what: str, effect,
                 ignore: set[str] = frozenset(), approach: tuple[float, float] = (0.0, 0.0)) -> Motion:
    """Reach a control (a stove knob, a door handle) from `approach` (a horizontal offset, so the hand
    comes at a knob below a cooktop from the front, never over the pans) and come back."""
    before = (point[0] + approach[0], point[1] + approach[1], point[2] + (0.0 if any(approach) else 0.05))
    high = (before[0], before[1], max(before[2], float(world.robot.tool_pose(arm)[0][2])))
    return visit_motion(world, arm, [high, before, point], ignore=set(ignore), what=what, dwell=0.5, effect=effect,
                        via_home=True)


def wait_motion(world: World, seconds: float) -> Motion:
    """Simulated time passes in a few slices (a halt part-way keeps the time already waited)."""
    n = max(1, min(10, int(math.ceil(seconds / 30.0))))

    def slices() -> Iterator[None]:
        for _ in range(n):
            world.sim_time += seconds / n
            yield

    return Motion(world, slices(), f"wait {seconds:g} s")
