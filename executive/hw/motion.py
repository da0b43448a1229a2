"""Motion primitives: planned up front, then run one slice per tick.

Planning (inverse kinematics for every waypoint, and a collision-free path for every leg: see
`planning.py`) happens when a primitive is created, so a motion that cannot be done is refused
before anything moves — a command never half-runs — and the refusal names what is in the way.
Running is a generator advanced one slice at a time, so a behaviour-tree leaf never blocks and can
be halted between any two slices. Motion is kinematic; each slice is checked again for collisions
(the world may have changed since planning) and advances simulated time by the time the slice
would take at the robot's speeds. A slice that ends in contact backs the robot out to its last
collision-free configuration (`recovery.py`) and the motion reports the contact.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np
import pybullet as p

from executive.hw import planning, recovery
from executive.hw.planning import Allow, NoPath
from executive.hw.world import Held, World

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
FINGER_REACH = 0.0175  # m the fingertips reach past the tool frame along the approach (pr2_model)
FINGER_CLEAR = 0.003  # m the fingertips stay above what a grasped object stands on
CARRY_CLEAR = 0.05  # m a carried object is lifted above its neighbours' tops before the arm tucks
POUR_TILT = 1.75  # rad the source tips over the target (past horizontal: its mouth points down)


class Unreachable(Exception):
    """A motion that cannot be planned; the message says why (refusal reason)."""


class MotionFailed(Exception):
    """A motion that stopped part-way (a collision); the message says why."""

    def __init__(self, message: str, allow: Allow = planning.NOTHING) -> None:
        super().__init__(message)
        self.allow = allow


class Motion:
    """A planned motion, run slice by slice; `step()` returns True once finished (ok or not).

    Before each slice the robot's configuration is recorded; a slice that ends in contact is undone
    back to the latest recorded configuration that touches nothing (the reason then says so).
    """

    def __init__(self, world: World, slices: Iterator[None], description: str) -> None:
        self.world = world
        self.description = description
        self._slices = slices
        self.finished = False
        self.ok = False
        self.reason: str | None = None
        self.slices_run = 0
        self.backed_out = False
        self._trail: list[tuple[recovery.Pose, Allow | None]] = []

    def step(self) -> bool:
        if self.finished:
            return True
        if not self._trail:
            self._trail.append((recovery.record(self.world), None))  # where the motion started
        _LAST_ALLOW[0] = None
        try:
            next(self._slices)
            self.slices_run += 1
            # the configuration this slice reached, with the contacts it was checked against
            self._trail.append((recovery.record(self.world), _LAST_ALLOW[0] or self._trail[-1][1]))
        except StopIteration:
            self.finished, self.ok = True, True
        except MotionFailed as exc:
            where = recovery.back_out(self.world, self._trail)
            self.backed_out = True
            self.finished, self.ok, self.reason = True, False, f"{exc}; {where}"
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


def _allow(ignore=frozenset(), **kw) -> Allow:
    return Allow(ignore=frozenset(ignore), **{k: frozenset(v) if k != "arm" else v for k, v in kw.items()})


# -- checks -----------------------------------------------------------------------------------------
_LAST_ALLOW: list[Allow | None] = [None]  # the contacts the latest slice was checked against


def _check(world: World, allow: Allow) -> None:
    """Raise MotionFailed if the robot (or what it holds) touches anything `allow` does not permit."""
    _LAST_ALLOW[0] = allow
    hit = planning.contact(world, allow)
    if hit:
        raise MotionFailed(f"collision: {hit}", allow)


def _plan(fn, *args, **kw):
    """Run a planning call; a NoPath becomes the refusal (Unreachable) with its reason."""
    try:
        return fn(*args, **kw)
    except NoPath as exc:
        raise Unreachable(str(exc)) from exc


# -- base -------------------------------------------------------------------------------------------
def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _base_poses(start, target) -> list[tuple[tuple[float, float, float], float]]:
    """(pose, seconds) slices from `start` (excluded) to `target`."""
    dist = math.hypot(target[0] - start[0], target[1] - start[1])
    dyaw = _wrap(target[2] - start[2])
    n = max(1, int(math.ceil(max(dist / BASE_SLICE, abs(dyaw) / 0.2))))
    dt = dist / n / BASE_SPEED + abs(dyaw) / n / 0.6
    return [((start[0] + i / n * (target[0] - start[0]), start[1] + i / n * (target[1] - start[1]),
              start[2] + i / n * dyaw), dt) for i in range(1, n + 1)]


def _run_base(world: World, poses, allow: Allow) -> Iterator[None]:
    for (x, y, yaw), dt in poses:
        world.robot.set_base(x, y, yaw)
        world.follow_held()
        world.sim_time += dt
        _check(world, allow)
        yield


def base_motion(world: World, target: tuple[float, float, float], *, ignore: set[str] = frozenset()) -> Motion:
    start = world.robot.base()
    allow = _allow(ignore)
    poses = _base_poses(start, target)
    arms = {a: world.robot.arm_q(a) for a in world.robot.ARMS}
    _plan(planning.check_base_slices, world, [pp for pp, _ in poses], arms, allow,
          f"to ({target[0]:.2f}, {target[1]:.2f})")
    return Motion(world, _run_base(world, poses, allow), f"base to ({target[0]:.2f}, {target[1]:.2f})")


def route_motion(world: World, target: tuple[float, float, float], *, ignore: set[str] = frozenset()) -> Motion:
    """Lift what the arms carry clear of its neighbours, tuck both arms to the ready pose, then drive
    to `target` along a collision-free route (straight if clear, else via waypoints): an arm left
    reaching over a table would sweep it while driving. All of it is planned before the robot moves."""
    from executive.hw.navigation import NoRoute, route
    start = world.robot.base()
    where = f"({target[0]:.2f}, {target[1]:.2f})"
    try:
        poses = route(world, start, target)
    except NoRoute as exc:
        open_doors = [n for n, f in world.doors.items() if f.angle() > 0.05]
        hint = "".join(f" (the {n}'s door stands open: closing it may clear the way)" for n in open_doors)
        raise Unreachable(f"{exc} to {where}{hint}") from exc
    allow = _allow(ignore)
    legs: list[Callable[[], Iterator[None]]] = []
    with planning.scope(world):
        for arm in world.robot.ARMS:
            q = world.robot.arm_q(arm)
            lift = _carry_lift(world, arm, allow)
            if lift:
                legs.append(_leg_path(world, arm, lift, allow, CART_SPEED))
                q = lift[-1]
            home = world.robot.home_q(arm)
            if float(np.max(np.abs(q - home))) > 1e-6:
                path = _plan(planning.arm_path, world, arm, q, home, allow, what=f"the ready pose of the {arm} arm")
                legs.append(_leg_joint(world, arm, path, allow))
            world.robot.set_arm_q(arm, home)  # the next arm plans with this one tucked
            world.follow_held()
        arms = {a: world.robot.home_q(a) for a in world.robot.ARMS}
        here = start
        base_poses = []
        for pose in poses:
            base_poses += _base_poses(here, pose)
            here = pose
        _plan(planning.check_base_slices, world, [pp for pp, _ in base_poses], arms, allow, f"to {where}")

    def slices() -> Iterator[None]:
        for leg in legs:
            yield from leg()
        yield from _run_base(world, base_poses, allow)

    return Motion(world, slices(), f"base to {where} via {len(poses) - 1} waypoints")


def _carry_lift(world: World, arm: str, allow: Allow) -> list[np.ndarray]:
    """A straight lift of the held object until its bottom is CARRY_CLEAR above everything standing
    under and around it ([] when it already is, or the arm holds nothing, or cannot lift)."""
    held = world.held.get(arm)
    if held is None:
        return []
    pos = world.object_pose(held.obj)[0]
    ob = world.objects[held.obj]
    bottom = pos[2] - ob.height / 2
    reach = max(ob.footprint) / 2 + 0.25
    tops = [fb.top for fb in world.fixtures.values()
            if abs(pos[0] - fb.spec.position[0]) < fb.half_x + reach and abs(pos[1] - fb.spec.position[1]) < fb.half_y + reach]
    for name, other in world.objects.items():
        if name == held.obj or world.holder_of(name) is not None:
            continue
        opos = world.object_pose(name)[0]
        if math.hypot(opos[0] - pos[0], opos[1] - pos[1]) < reach:
            tops.append(opos[2] + other.height / 2)
    need = max(tops, default=0.0) + CARRY_CLEAR - bottom
    if need <= 0.005:
        return []
    tpos, tquat = world.robot.tool_pose(arm)
    up = tpos + np.array([0.0, 0.0, need])
    steps = max(2, int(math.ceil(need / CART_SLICE)))
    path = world.robot.cartesian_path(arm, tpos, up, steps, quat=tquat, q_seed=world.robot.arm_q(arm))
    if path is None:
        return []
    try:
        planning.check_arm_slices(world, arm, path[1:], allow, f"lifting {held.obj}")
    except NoPath:
        return []
    return path[1:]


# -- arm legs ---------------------------------------------------------------------------------------
def _leg_joint(world: World, arm: str, path: list[np.ndarray], allow: Allow) -> Callable[[], Iterator[None]]:
    """A planned joint-space leg (waypoints, the first = where the arm is), run in ARM_SLICE slices."""
    slices = planning.densify(path, ARM_SLICE)

    def run() -> Iterator[None]:
        for q in slices:
            step = float(np.max(np.abs(q - world.robot.arm_q(arm))))
            world.robot.set_arm_q(arm, q)
            world.follow_held()
            world.sim_time += step / ARM_SPEED
            _check(world, allow)
            yield

    return run


def _leg_path(world: World, arm: str, path: list[np.ndarray], allow: Allow, speed: float,
              length: float | None = None) -> Callable[[], Iterator[None]]:
    """A Cartesian leg: dense joint waypoints already checked, run one per slice."""
    total = length if length is not None else CART_SLICE * len(path)

    def run() -> Iterator[None]:
        for q in path:
            world.robot.set_arm_q(arm, q)
            world.follow_held()
            world.sim_time += total / max(len(path), 1) / speed
            _check(world, allow)
            yield

    return run


def _gripper_slices(world: World, arm: str, gap: float, steps: int = 4) -> Iterator[None]:
    start = world.robot.gripper_gap(arm)
    for i in range(1, steps + 1):
        world.robot.set_gripper(arm, start + (gap - start) * i / steps)
        world.sim_time += GRIPPER_TIME / steps
        yield


def _solve(world: World, arm: str, pos, what: str, q_seed=None, allow: Allow = planning.NOTHING,
           quat=None) -> np.ndarray:
    """A collision-free IK answer (Unreachable: out of reach, or every answer touches something)."""
    q = _plan(planning.free_ik, world, arm, np.asarray(pos, float), quat, allow,
              q_seed=world.robot.arm_q(arm) if q_seed is None else q_seed, what=what)
    if q is None:
        raise Unreachable(f"the {arm} arm cannot reach {what} from where the robot stands")
    return q


def _cartesian(world: World, arm: str, q_start: np.ndarray, a, b, what: str, quat=None) -> list[np.ndarray]:
    a, b = np.asarray(a, float), np.asarray(b, float)
    steps = max(2, int(math.ceil(np.linalg.norm(b - a) / CART_SLICE)))
    with planning.scope(world):
        world.robot.set_arm_q(arm, q_start)
        path = world.robot.cartesian_path(arm, a, b, steps, quat=quat, q_seed=q_start)
    if path is None:
        raise Unreachable(f"the {arm} arm cannot move straight {what}")
    return path


def _support_chain(world: World, support: str) -> set[str]:
    """A support and what it stands on when it is thin (a placemat, a board)."""
    out = {support}
    fb = world.fixtures.get(support)
    if fb is not None and fb.spec.on is not None and fb.spec.size[2] < 0.03:
        out.add(fb.spec.on)
    return out


def _beneath(world: World, obj: str) -> set[str]:
    """What `obj` stands on: its support (and what a thin support stands on) and objects under it."""
    support = world.support(obj)
    out = _support_chain(world, support) if support in world.fixtures else set()
    st = world.stack(support) if support in world.fixtures else []
    if obj in st:
        out |= set(st[:st.index(obj)])
    return out


def _approach(world: World, arm: str, q_goal: np.ndarray, allow: Allow, what: str) -> Callable[[], Iterator[None]]:
    path = _plan(planning.arm_path, world, arm, world.robot.arm_q(arm), q_goal, allow, what=what)
    return _leg_joint(world, arm, path, allow)


def _other_arm_aside(make):
    """When a motion of one arm is blocked by the other arm (or what it holds), tuck the other arm
    to the ready pose first and plan again with it there (both legs planned before anything moves)."""
    import functools

    @functools.wraps(make)
    def wrapper(world: World, arm: str, *args, **kw) -> Motion:
        try:
            return make(world, arm, *args, **kw)
        except Unreachable as exc:
            other = "left" if arm == "right" else "right"
            held = world.held.get(other)
            msg = str(exc)
            blamed = f"{other} arm" in msg or (held is not None and (f"the {held.obj} is in the way" in msg
                                                                     or f"held {held.obj} " in msg))
            home = world.robot.home_q(other)
            if not blamed or float(np.max(np.abs(world.robot.arm_q(other) - home))) < 1e-6:
                raise
            try:
                path = planning.arm_path(world, other, world.robot.arm_q(other), home, planning.NOTHING,
                                         what=f"the ready pose of the {other} arm")
            except NoPath:
                raise exc from None
            with planning.scope(world):
                world.robot.set_arm_q(other, home)
                world.follow_held()
                motion = make(world, arm, *args, **kw)
            inner, tuck = motion._slices, _leg_joint(world, other, path, planning.NOTHING)

            def slices() -> Iterator[None]:
                yield from tuck()
                yield from inner

            motion._slices = slices()
            return motion

    return wrapper


@_other_arm_aside
def pick_motion(world: World, arm: str, obj: str, *, slip: bool = False) -> Motion:
    """Approach `obj` from above, close the gripper on it, lift. `slip`: the grasp fails (noise).

    The fingertips close on the object's sides and stop FINGER_CLEAR above what it stands on; only
    the gripper may touch the object and only the object what it stands on."""
    pos, orn = world.object_pose(obj)
    ob = world.objects[obj]
    top, bottom = pos[2] + ob.height / 2, pos[2] - ob.height / 2
    grasp_z = max(top - min(GRASP_DEPTH, ob.height / 2), bottom + FINGER_REACH + FINGER_CLEAR)
    grasp = np.array([pos[0], pos[1], min(grasp_z, top)])
    above = grasp + np.array([0, 0, LIFT])
    width = min(ob.footprint)
    beneath = _beneath(world, obj)
    free_allow = _allow()
    grip_allow = _allow(grip={obj}, arm=arm)
    q_above = _solve(world, arm, above, f"above {obj}", q_seed=world.robot.arm_q(arm), allow=free_allow)
    down = _cartesian(world, arm, q_above, above, grasp, f"down to {obj}")
    _plan(planning.check_arm_slices, world, arm, down[1:], grip_allow, f"the {arm} gripper at {obj}")
    approach = _approach(world, arm, q_above, free_allow, f"above {obj}")
    up = list(reversed(down))
    lift_allow = _allow(grip={obj}, rest=beneath, arm=arm)
    with planning.scope(world):  # the lift, planned with the object in the hand
        world.robot.set_arm_q(arm, down[-1])
        tpos, torn = world.robot.tool_pose(arm)
        inv_pos, inv_orn = p.invertTransform(tpos.tolist(), torn.tolist())
        held = Held(obj, p.multiplyTransforms(inv_pos, inv_orn, pos.tolist(), orn.tolist()))
        if not slip:
            world.held[arm] = held
        _plan(planning.check_arm_slices, world, arm, up[1:], lift_allow, f"lifting {obj}")

    def slices() -> Iterator[None]:
        yield from _gripper_slices(world, arm, min(0.09, width + 0.03), 2)
        yield from approach()
        yield from _leg_path(world, arm, down[1:], grip_allow, CART_SPEED, LIFT)()
        yield from _gripper_slices(world, arm, max(width - 0.002, 0.0))
        if not slip:
            world.held[arm] = held
            p.changeDynamics(ob.body, -1, mass=0.0, physicsClientId=world.client)
        else:
            yield from _gripper_slices(world, arm, min(0.09, width + 0.03), 2)
        yield from _leg_path(world, arm, up[1:], lift_allow, CART_SPEED, LIFT)()

    return Motion(world, slices(), f"pick {obj} with {arm} arm")


@_other_arm_aside
def place_motion(world: World, arm: str, target: tuple[float, float, float], support: str) -> Motion:
    """Carry the held object above `target` (its centre), lower it, release, retreat, let it settle."""
    held = world.held[arm]
    obj = held.obj
    ob = world.objects[obj]
    fb = world.fixtures.get(support)
    drop = 0.0
    if fb is not None and fb.spec.kind == "bin":
        # a bin's slots are snug: the fingers stay above its walls and the object drops the rest
        rim = fb.top - (fb.spec.wall if fb.spec.wall else 0.0) + fb.spec.size[2]
        drop = max(0.0, rim + FINGER_CLEAR + 0.005 - (target[2] - ob.height / 2))
        target = (target[0], target[1], target[2] + drop)
    # The object keeps its pose in the tool frame, and the tool ends pointing down with the yaw IK
    # picks near the arm's current joints: solve that orientation first, then the tool position
    # that puts the object's centre at `target` under it (the ready pose is not top-down, so the
    # object's orientation now says nothing about its orientation when it is set down).
    guess = np.asarray(target, float) + np.array([0, 0, held.grasp[0][0] + PLACE_LIFT])
    q_guess = world.robot.solve_ik(arm, guess, None, q_seed=world.robot.arm_q(arm))
    if q_guess is None:
        raise Unreachable(f"the {arm} arm cannot reach above {support} from where the robot stands")
    with planning.scope(world):
        world.robot.set_arm_q(arm, q_guess)
        _, tquat = world.robot.tool_pose(arm)
    rot = np.array(p.getMatrixFromQuaternion(tquat.tolist())).reshape(3, 3)
    tool_at = np.asarray(target, float) - rot @ np.asarray(held.grasp[0]) + np.array([0, 0, 0.002])
    above = tool_at + np.array([0, 0, PLACE_LIFT])
    q_above = _solve(world, arm, above, f"above {support}", q_seed=q_guess, quat=tquat)
    down = _cartesian(world, arm, q_above, above, tool_at, f"down to {support}", quat=tquat)
    under = _support_chain(world, support) | _stack_under(world, obj, target, support)
    set_allow = _allow(rest=under, arm=arm)
    _plan(planning.check_arm_slices, world, arm, down[1:], set_allow, f"setting {obj} down on {support}")
    approach = _approach(world, arm, q_above, _allow(), f"above {support}")
    up = list(reversed(down))
    width = min(ob.footprint)
    release_allow = _allow(grip={obj}, arm=arm)
    with planning.scope(world):  # the retreat, planned with the object left standing
        world.robot.set_arm_q(arm, down[-1])
        world.follow_held()
        del world.held[arm]
        _plan(planning.check_arm_slices, world, arm, up[1:], release_allow, f"the {arm} arm back from {obj}")

    def slices() -> Iterator[None]:
        yield from approach()
        yield from _leg_path(world, arm, down[1:], set_allow, CART_SPEED, PLACE_LIFT)()
        yield from _gripper_slices(world, arm, min(0.09, width + 0.03))
        del world.held[arm]
        p.changeDynamics(ob.body, -1, mass=ob.spec.mass, physicsClientId=world.client)
        yield from _leg_path(world, arm, up[1:], release_allow, CART_SPEED, PLACE_LIFT)()
        world.settle(36 + int(math.ceil(math.sqrt(2 * drop / 9.81) * 240 * 1.5)))
        yield

    return Motion(world, slices(), f"place {obj} on {support} with {arm} arm")


def _stack_under(world: World, obj: str, target, support: str) -> set[str]:
    """Objects on `support` right under `target` (a disk set on another, a bowl on a plate)."""
    out = set()
    for other in world.objects:
        if other == obj or world.holder_of(other) is not None or world.support(other) != support:
            continue
        opos = world.object_pose(other)[0]
        need = (max(world.objects[obj].footprint) + max(world.objects[other].footprint)) / 2
        if abs(opos[0] - target[0]) < need and abs(opos[1] - target[1]) < need and opos[2] < target[2]:
            out.add(other)
    return out


def arm_home_motion(world: World, arm: str) -> Motion:
    q = world.robot.home_q(arm)
    leg = _approach(world, arm, q, _allow(), f"the ready pose of the {arm} arm")
    return Motion(world, leg(), f"{arm} arm home")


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


@_other_arm_aside
def visit_motion(world: World, arm: str, points: list[tuple[float, float, float]], *, ignore: set[str],
                 what: str, dwell: float = 0.0, effect=None, via_home: bool = False,
                 tilt: Callable[[np.ndarray, np.ndarray], list[np.ndarray]] | None = None) -> Motion:
    """Move the tool to the first of `points`, then straight from point to point (gripper down, its
    yaw kept), then back out the same way to where the arm started (or the ready pose, `via_home`).

    Every point is solved, and every leg checked or planned collision-free, before anything moves
    (an unreachable point or a blocked leg refuses the command, naming the obstacle). Straight legs
    keep a carried object level and on a known line; a leg that cannot be straight falls back to a
    planned joint-space move. `tilt(q_last, quat)` may add waypoints at the last point (pouring
    tips the source there). `effect` runs after the last point, before the return, so a halted
    motion changes nothing symbolic.
    """
    allow = _allow(ignore)
    q_now = world.robot.arm_q(arm)
    pre: list[np.ndarray] = []
    q_start = q_now
    if via_home:
        q_start = world.robot.home_q(arm)
        pre = _plan(planning.arm_path, world, arm, q_now, q_start, allow, what=f"the ready pose of the {arm} arm")
    with planning.scope(world):
        world.robot.set_arm_q(arm, q_start)
        world.follow_held()
        first = _solve(world, arm, points[0], what, q_seed=q_start, allow=allow)
        to_first = _plan(planning.arm_path, world, arm, q_start, first, allow, what=what)
        quat = _tool_quat_at(world, arm, first)
        path = [first]  # joint waypoints from the first point on
        for a, b in zip(points, points[1:]):
            steps = max(1, int(math.ceil(math.dist(a, b) / CART_SLICE)))
            leg = world.robot.cartesian_path(arm, a, b, steps, quat=quat, q_seed=path[-1])
            if leg is not None and planning.free_path(world, arm, leg, allow):
                path += leg[1:]
                continue
            q = world.robot.solve_ik(arm, np.asarray(b, float), quat, q_seed=path[-1])
            if q is None or planning.free(world, arm, q, allow):
                q = _solve(world, arm, b, what, q_seed=path[-1], allow=allow)
            path += _plan(planning.arm_path, world, arm, path[-1], q, allow, what=what)[1:]
        if tilt is not None:
            path += tilt(path[-1], quat)
    out = [*to_first, *path[1:]]
    back = list(reversed(out))

    def slices() -> Iterator[None]:
        if pre:
            yield from _leg_joint(world, arm, pre, allow)()
        yield from _leg_joint(world, arm, out, allow)()
        if dwell:
            yield from _dwell(world, dwell)
        if effect is not None:
            effect()
        yield from _leg_joint(world, arm, back, allow)()  # back out the way it came in

    return Motion(world, slices(), what)


def pour_motion(world: World, arm: str, target: str, seconds: float, effect) -> Motion:
    """Hold the source above `target`, tip it over the target (its centre stays above the target's
    middle, its mouth turns down), pour for `seconds`, tip it back, bring the arm back."""
    pos, _ = world.object_pose(target)
    top = pos[2] + world.objects[target].height / 2
    hang = held_bottom_offset(world, arm)
    held = world.held.get(arm)
    swing = 0.0
    if held is not None:  # the source turns about its centre: its corners sweep a circle
        sob = world.objects[held.obj]
        swing = math.hypot(sob.height / 2, max(sob.footprint) / 2) - sob.height / 2
    point = (float(pos[0]), float(pos[1]), float(top + 0.03 + swing + hang))
    high = (point[0], point[1], max(point[2] + 0.15, float(world.robot.tool_pose(arm)[0][2])))
    tilt = (lambda q, quat: _tilt(world, arm, q, quat, {target})) if held is not None else None
    return visit_motion(world, arm, [high, point], ignore={target}, what=f"the {arm} arm over {target}",
                        dwell=seconds, effect=effect, tilt=tilt)


def _tilt(world: World, arm: str, q: np.ndarray, quat: np.ndarray, ignore: set[str]) -> list[np.ndarray]:
    """Waypoints that tip the held object POUR_TILT about a horizontal axis through its centre
    (about the axis across the robot first, then the forward one, whichever the arm can do freely);
    [] when none can (the pour then happens level)."""
    allow = _allow(ignore)
    held = world.held[arm]
    saved = world.robot.arm_q(arm)
    world.robot.set_arm_q(arm, q)
    tpos, tq = world.robot.tool_pose(arm)
    world.robot.set_arm_q(arm, saved)
    world.follow_held()
    rot = np.array(p.getMatrixFromQuaternion(tq.tolist())).reshape(3, 3)
    centre = tpos + rot @ np.asarray(held.grasp[0])
    _, _, yaw = world.robot.base()
    fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    side = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
    # about the axis across the robot first, the way that brings the source's bottom up towards
    # the head camera: it then stays in view in front of the forearm, not behind it
    across = side if arm == "left" else -side
    for axis in (across, -across, -fwd, fwd):
        out, seed, ok = [], q, True
        for f in (0.33, 0.66, 1.0):
            r = _axis_rot(axis, POUR_TILT * f)
            qn = world.robot.solve_ik(arm, centre + r @ (tpos - centre), _quat_of(r @ rot), q_seed=seed,
                                      elbow_weight=0.0, local_first=True)
            if qn is None or float(np.max(np.abs(qn - seed))) > 1.5:
                ok = False
                break
            out.append(qn)
            seed = qn
        if ok and planning.free_path(world, arm, [q, *out], allow):
            return out
    return []


def _axis_rot(axis: np.ndarray, angle: float) -> np.ndarray:
    x, y, z = axis / np.linalg.norm(axis)
    c, s, t = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return np.array([[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
                     [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
                     [t * x * z - s * y, t * y * z + s * x, t * z * z + c]])


def _quat_of(r: np.ndarray) -> np.ndarray:
    """Quaternion (x, y, z, w) of a rotation matrix."""
    tr = float(np.trace(r))
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        return np.array([(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, 0.25 * s])
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k]) * 2
    q = np.zeros(4)
    q[i] = 0.25 * s
    q[j] = (r[j, i] + r[i, j]) / s
    q[k] = (r[k, i] + r[i, k]) / s
    q[3] = (r[k, j] - r[j, k]) / s
    return q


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
