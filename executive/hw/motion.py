"""Motion primitives: planned up front, then run one slice per tick.

Planning (inverse kinematics for every waypoint) happens when a primitive is created, so a motion
that cannot be done is refused before anything moves — a command never half-runs. Running is a
generator advanced one slice at a time, so a behaviour-tree leaf never blocks and can be halted
between any two slices. Motion is kinematic; each slice is checked for collisions and advances
simulated time by the time the slice would take at the robot's speeds.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator, Iterator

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
    dist = math.hypot(target[0] - start[0], target[1] - start[1])
    dyaw = _wrap(target[2] - start[2])
    n = max(1, int(math.ceil(max(dist / BASE_SLICE, abs(dyaw) / 0.2))))

    def slices() -> Generator[None, None, None]:
        for i in range(1, n + 1):
            f = i / n
            world.robot.set_base(start[0] + f * (target[0] - start[0]), start[1] + f * (target[1] - start[1]),
                                 start[2] + f * dyaw)
            world.follow_held()
            world.sim_time += dist / n / BASE_SPEED + abs(dyaw) / n / 0.6
            _check(world, ignore)
            yield

    return Motion(world, slices(), f"base to ({target[0]:.2f}, {target[1]:.2f})")


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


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
    ignore_down = {obj} | below | {world.support(obj)}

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
    # the tool pose that puts the object's centre at `target`, keeping the object's current orientation
    _, oorn = world.object_pose(obj)
    inv_pos, inv_orn = p.invertTransform(held.grasp[0], held.grasp[1])
    tool_at, _ = p.multiplyTransforms(list(target), oorn.tolist(), inv_pos, inv_orn)
    tool_at = np.asarray(tool_at) + np.array([0, 0, 0.002])
    above = tool_at + np.array([0, 0, LIFT])
    q_above = _solve(world, arm, above, f"above {support}", q_seed=world.robot.arm_q(arm))
    down = _cartesian(world, arm, q_above, above, tool_at, f"down to {support}")
    up = list(reversed(down))
    neighbours = {o for o in world.objects if o != obj and world.holder_of(o) is None and world.support(o) == support}
    ignore_down = {obj, support} | neighbours

    def slices() -> Iterator[None]:
        yield from _joint_slices(world, arm, q_above, set())
        yield from _path_slices(world, arm, down, LIFT, ignore_down)
        yield from _gripper_slices(world, arm, 0.09)
        del world.held[arm]
        p.changeDynamics(ob.body, -1, mass=ob.spec.mass, physicsClientId=world.client)
        yield from _path_slices(world, arm, up, LIFT, ignore_down)
        world.settle(36)
        yield

    return Motion(world, slices(), f"place {obj} on {support} with {arm} arm")


def arm_home_motion(world: World, arm: str) -> Motion:
    q = world.robot.home_q(arm)
    return Motion(world, _joint_slices(world, arm, q, set()), f"{arm} arm home")
