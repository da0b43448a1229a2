"""Collision-free motion planning for the PR2's arms and base, carried objects included.

Every motion is planned before anything moves (a command never half-runs): each leg is first tried
as the straight line of joint space (the fast path: most legs in these worlds are free), checked
slice by slice; only when that line touches something does a search run — OMPL's RRT-Connect in the
arm's 7-D joint space (docs/motion.md says why OMPL) — followed by a deterministic shortcut pass that
pulls the path straight wherever the straight line between two of its waypoints is free.

The collision model is the whole robot and what it holds against every fixture and every free
object, with only the contacts a motion needs allowed (`Allow`): the gripper on the object it grasps,
a carried object on the surface it is lifted from or set down on. Two held objects are checked
against each other and against the robot's own links.

Planning moves the robot and held objects in PyBullet to test configurations; `scope()` puts them
back exactly, so planning leaves no trace. The search is seeded per query (world seed and query
count), so the same command in the same state plans the same path.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

CHECK_STEP = 0.04      # rad: the largest joint change between two checked configurations
PLAN_TIME = 5.0        # s: a safety net only; RRT-Connect usually answers in a few ms
PLAN_CHECKS = 6000     # collision checks per search: the bound that decides (a slow machine answers alike)
GRIPPER_PARTS = ("wrist_roll_link", "gripper_l_finger_link", "gripper_r_finger_link", "gripper_tool_frame")


class NoPath(Exception):
    """No collision-free path; the message names what is in the way."""


@dataclass(frozen=True)
class Allow:
    """The contacts a motion may make.

    `ignore`: names nothing is checked against (a fixture the whole arm works inside of).
    `grip`: names the gripper of `arm` may touch (the object it closes on).
    `rest`: names a held object may touch (the surface it is lifted from or set down on).
    """

    ignore: frozenset[str] = frozenset()
    grip: frozenset[str] = frozenset()
    rest: frozenset[str] = frozenset()
    arm: str | None = None

    def plus(self, *, ignore=(), grip=(), rest=()) -> "Allow":
        return Allow(self.ignore | frozenset(ignore), self.grip | frozenset(grip), self.rest | frozenset(rest),
                     self.arm)


NOTHING = Allow()


# -- statistics (bench/planning.py reads them) ---------------------------------------------------
@dataclass
class Stats:
    """Per-leg planning records: (kind, CPU seconds, path length, straight-line length, searched)."""

    legs: list[tuple[str, float, float, float, bool]] = field(default_factory=list)
    enabled: bool = False

    def add(self, kind: str, seconds: float, length: float, straight: float, searched: bool) -> None:
        if self.enabled:
            self.legs.append((kind, seconds, length, straight, searched))


STATS = Stats()


# -- the collision model ---------------------------------------------------------------------------
def _gripper_links(world, arm: str) -> frozenset[int]:
    pre = "l" if arm == "left" else "r"
    idx = world.robot.link_index
    return frozenset(idx[f"{pre}_{part}"] for part in GRIPPER_PARTS)


def contact(world, allow: Allow = NOTHING) -> str | None:
    """The first contact the robot or a held object makes that `allow` does not permit, as the
    sentence a refusal or failure shows ("robot link r_elbow_flex_link touches spoon"), else None.

    A broad phase on axis-aligned boxes (PyBullet's `getAABB`, current after every kinematic reset)
    picks the few (link, body) pairs that can touch; only those get an exact closest-point query.
    """
    robot = world.robot
    cid = world.client
    held_names = {h.obj for h in world.held.values()}
    grip_links = _gripper_links(world, allow.arm) if allow.arm is not None and allow.grip else frozenset()
    parts = list(_bodies(world, allow.ignore, held_names))
    names = [name for name, _, _ in parts]
    olo, ohi = _boxes(cid, [(b, link) for _, b, link in parts])
    links = _robot_links(world)
    rlo, rhi = _boxes(cid, [(robot.body, k) for k in links])
    near = _overlaps(rlo, rhi, olo, ohi)
    for j, i in np.argwhere(near.T).tolist():  # by obstacle, then by robot link (the order reported)
        name, body, olink = parts[j]
        link = links[i]
        for pt in p.getClosestPoints(robot.body, body, 0.0, linkIndexA=link, linkIndexB=olink, physicsClientId=cid):
            if pt[8] >= 0.0:
                continue
            if name in allow.grip and link in grip_links:
                continue
            return f"robot link {robot.link_name[link]} touches {_label(world, name, olink)}"
    held = sorted(world.held.items())
    if not held:
        return None
    hbodies = [world.objects[h.obj].body for _, h in held]
    hlo, hhi = _boxes(cid, [(b, -1) for b in hbodies])
    # held objects against obstacles, robot links and each other in one broadcast
    near = _overlaps(hlo, hhi, np.concatenate([olo, rlo, hlo]), np.concatenate([ohi, rhi, hhi]))
    a, b = len(olo), len(olo) + len(rlo)
    near_obs, near_robot, near_held = near[:, :a], near[:, a:b], near[:, b:]
    for i, (arm, h) in enumerate(held):
        hb = hbodies[i]
        for j in np.nonzero(near_obs[i])[0]:
            if names[j] in allow.rest and arm == (allow.arm or arm):
                continue
            _, body, olink = parts[j]
            if any(pt[8] < 0.0 for pt in p.getClosestPoints(hb, body, 0.0, linkIndexB=olink, physicsClientId=cid)):
                return f"held {h.obj} touches {_label(world, names[j], olink)}"
        mine = _gripper_links(world, arm)
        for k in np.nonzero(near_robot[i])[0]:
            link = links[k]
            if link in mine:
                continue
            for pt in p.getClosestPoints(hb, robot.body, 0.0, linkIndexB=link, physicsClientId=cid):
                if pt[8] < 0.0:
                    return f"held {h.obj} touches robot link {robot.link_name[link]}"
        for k in range(i + 1, len(held)):
            if near_held[i, k] and any(pt[8] < 0.0 for pt in p.getClosestPoints(hb, hbodies[k], 0.0,
                                                                                physicsClientId=cid)):
                return f"held {h.obj} touches held {held[k][1].obj}"
    return None


_EPS = 1e-3  # m: boxes this close count as overlapping (the exact query decides)


def _boxes(cid: int, items: list[tuple[int, int]]) -> tuple[np.ndarray, np.ndarray]:
    if not items:
        return np.zeros((0, 3)), np.zeros((0, 3))
    boxes = [p.getAABB(b, link, physicsClientId=cid) for b, link in items]
    return np.array([lo for lo, _ in boxes]), np.array([hi for _, hi in boxes])


def _overlaps(alo, ahi, blo, bhi) -> np.ndarray:
    """(len a, len b) booleans: which boxes of a overlap which of b (within _EPS)."""
    if len(alo) == 0 or len(blo) == 0:
        return np.zeros((len(alo), len(blo)), bool)
    return np.all((alo[:, None, :] <= bhi[None, :, :] + _EPS) & (ahi[:, None, :] >= blo[None, :, :] - _EPS), axis=2)


def _robot_links(world) -> list[int]:
    cached = getattr(world.robot, "_collision_links", None)
    if cached is None:
        n = p.getNumJoints(world.robot.body, physicsClientId=world.client)
        cached = [k for k in range(-1, n)
                  if p.getCollisionShapeData(world.robot.body, k, physicsClientId=world.client)]
        world.robot._collision_links = cached
    return cached


def _bodies(world, ignore: frozenset[str], held: set[str]) -> Iterator[tuple[str, int, int]]:
    """(name, body, link) of everything the robot may touch; an articulated fixture (a refrigerator)
    is one entry per colliding link (its door swings outside the cabinet's box), all under its name."""
    for name, fb in world.fixtures.items():
        if name in ignore:
            continue
        if fb.fridge is not None:
            for link in fb.fridge.links:
                yield name, fb.body, link
        else:
            yield name, fb.body, -1
    for name, ob in world.objects.items():
        if name not in ignore and name not in held:
            yield name, ob.body, -1


def _label(world, name: str, link: int) -> str:
    """What a contact sentence calls the part touched: the fixture's name, or its door ("refrigerator
    door": the closed door is what stands between the arm and what is inside)."""
    fb = world.fixtures.get(name)
    if fb is not None and fb.fridge is not None and link >= 0:
        return f"{name} door"
    return name


def obstacle(reason: str, arm: str | None = None) -> str:
    """What a contact sentence says is in the way ("… touches spoon" → "spoon"; a robot link →
    "left arm"). When the moving `arm`'s own link is touched by a held object, that object is."""
    subject, what = reason.split(" touches ", 1) if " touches " in reason else ("", reason)
    if what.startswith("robot link "):
        link = what[len("robot link "):]
        side = {"l_": "left", "r_": "right"}.get(link[:2])
        if side is not None and side == arm and subject.startswith("held "):
            return subject[len("held "):]
        return f"{side} arm" if side else "robot's body"
    return what.removeprefix("held ")


def _touched_name(world, reason: str) -> str:
    what = reason.rsplit(" touches ", 1)[-1].removeprefix("held ")
    if what not in world.objects and what.endswith(" door") and what[:-5] in world.fixtures:
        what = what[:-5]  # a refrigerator's door is part of the refrigerator
    return what if what in world.objects or what in world.fixtures else "\0"


# -- planning scope ----------------------------------------------------------------------------------
@contextlib.contextmanager
def scope(world):
    """Try configurations freely inside; on exit the robot, held objects and `world.held` are back."""
    robot = world.robot
    joints = [robot.arm_q(a) for a in robot.ARMS]
    base = robot.base()
    held = dict(world.held)
    poses = {n: world.object_pose(n) for n in world.objects}  # a grasp tried in planning moves its object
    doors = world.door_angles()  # a door swing tried in planning turns the door
    try:
        yield
    finally:
        world.set_door_angles(doors)
        robot.set_base(*base)
        for a, q in zip(robot.ARMS, joints):
            robot.set_arm_q(a, q)
        world.held.clear()
        world.held.update(held)
        for n, (pos, orn) in poses.items():
            world.set_object_pose(n, pos, orn)


# -- arm legs --------------------------------------------------------------------------------------
def _at(world, arm: str, q) -> None:
    world.robot.set_arm_q(arm, q)
    world.follow_held()


def _segment_hit(world, arm: str, a: np.ndarray, b: np.ndarray, allow: Allow) -> str | None:
    n = max(1, int(math.ceil(float(np.max(np.abs(b - a))) / CHECK_STEP)))
    for i in range(1, n + 1):
        _at(world, arm, a + (b - a) * (i / n))
        hit = contact(world, allow)
        if hit:
            return hit
    return None


def _length(path: list[np.ndarray]) -> float:
    return float(sum(np.linalg.norm(b - a) for a, b in zip(path, path[1:])))


_queries = [0]


def arm_path(world, arm: str, q_from, q_to, allow: Allow = NOTHING, *, what: str = "there") -> list[np.ndarray]:
    """Joint waypoints from `q_from` to `q_to` (both included) that touch nothing `allow` forbids.

    The straight line when it is free; else an RRT-Connect search, shortcut. Raises NoPath naming
    the obstacle: at the goal ("the spoon is in the way (the stove's knob): …"), or on every path found.
    The world is left as it was.
    """
    a, b = np.asarray(q_from, float), np.asarray(q_to, float)
    t0 = time.process_time()
    with scope(world):
        start_hit = None
        _at(world, arm, a)
        start_hit = contact(world, allow)
        if start_hit:  # never stuck: a robot that starts touching something may move away from it
            allow = allow.plus(ignore=[_touched_name(world, start_hit)])
        _at(world, arm, b)
        goal_hit = contact(world, allow)
        if goal_hit:
            raise NoPath(f"the {obstacle(goal_hit, arm)} is in the way ({what}): {goal_hit}")
        hit = _segment_hit(world, arm, a, b, allow)
        if hit is None:
            STATS.add("arm", time.process_time() - t0, float(np.linalg.norm(b - a)), float(np.linalg.norm(b - a)), False)
            return [a, b]
        path = _search(world, arm, a, b, allow)
        if path is None:
            raise NoPath(f"no free path for the {arm} arm ({what}): the {obstacle(hit, arm)} is in the way: {hit}")
        path = shortcut(world, arm, path, allow)
    STATS.add("arm", time.process_time() - t0, _length(path), float(np.linalg.norm(b - a)), True)
    return path


def free(world, arm: str, q, allow: Allow = NOTHING) -> str | None:
    """The contact the arm makes at `q` (None: free); the world is left as it was."""
    with scope(world):
        _at(world, arm, np.asarray(q, float))
        return contact(world, allow)


def _search(world, arm: str, a: np.ndarray, b: np.ndarray, allow: Allow) -> list[np.ndarray] | None:
    _queries[0] += 1
    seed = 1 + (int(world.seed) * 7919 + int(round(float(np.sum(a) * 1000)))) % 2_000_000_000
    lo, hi = world.robot.joint_limits(arm)
    lo, hi = lo.copy(), hi.copy()
    for i in range(7):
        if not np.isfinite(lo[i]):  # a continuous joint: a turn either way is enough
            lo[i], hi[i] = min(a[i], b[i]) - math.pi, max(a[i], b[i]) + math.pi
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError:  # the wheel is optional: the same search, seeded, in numpy
        return _rrt_connect(world, arm, a, b, allow, lo, hi, seed)

    ou.setLogLevel(ou.LOG_NONE)
    # a fresh setup after re-seeding: every RNG the planner makes is drawn from this seed
    ou.RNG.setSeed(seed)
    space = ob.RealVectorStateSpace(7)
    bounds = ob.RealVectorBounds(7)
    for i in range(7):
        bounds.setLow(i, float(lo[i]))
        bounds.setHigh(i, float(hi[i]))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)

    checks = [0]

    def valid(state) -> bool:
        checks[0] += 1
        _at(world, arm, [state[i] for i in range(7)])
        return contact(world, allow) is None

    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(CHECK_STEP / max(space.getMaximumExtent(), 1e-9))
    start, goal = space.allocState(), space.allocState()
    for i in range(7):
        start[i], goal[i] = float(a[i]), float(b[i])
    ss.setStartAndGoalStates(start, goal)
    planner = og.RRTConnect(si)
    planner.setRange(0.6)
    ss.setPlanner(planner)
    ptc = ob.plannerOrTerminationCondition(ob.timedPlannerTerminationCondition(PLAN_TIME),
                                           ob.PlannerTerminationCondition(lambda: checks[0] > PLAN_CHECKS))
    solved = ss.solve(ptc)
    if not solved or not ss.haveExactSolutionPath():
        return None
    sol = ss.getSolutionPath()
    path = [np.array([sol.getState(k)[i] for i in range(7)]) for k in range(sol.getStateCount())]
    path[0], path[-1] = a, b
    return path


def _rrt_connect(world, arm: str, a: np.ndarray, b: np.ndarray, allow: Allow, lo: np.ndarray, hi: np.ndarray,
                 seed: int, step: float = 0.6) -> list[np.ndarray] | None:
    """RRT-Connect (Kuffner & LaValle 2000) in the arm's joint box, for a machine without the `ompl` wheel
    (found: a pick on the table-setting counter crashed with "No module named 'ompl'" in a plain install).
    Seeded, bounded by PLAN_CHECKS collision checks as the OMPL search is; None when it finds nothing."""
    rng = np.random.default_rng(seed)
    checks = [0]
    t0 = time.process_time()

    def free_segment(p: np.ndarray, q: np.ndarray) -> bool:
        n = max(1, int(math.ceil(float(np.max(np.abs(q - p))) / CHECK_STEP)))
        for i in range(1, n + 1):
            checks[0] += 1
            _at(world, arm, p + (q - p) * (i / n))
            if contact(world, allow):
                return False
        return True

    trees = (([a], [-1]), ([b], [-1]))

    def extend(tree, target: np.ndarray) -> tuple[str, int]:
        nodes, parents = tree
        i = int(np.argmin(np.linalg.norm(np.asarray(nodes) - target, axis=1)))
        d = target - nodes[i]
        dist = float(np.linalg.norm(d))
        new = target if dist <= step else nodes[i] + d * (step / dist)
        if not free_segment(nodes[i], new):
            return "trapped", -1
        nodes.append(new)
        parents.append(i)
        return ("reached" if dist <= step else "advanced"), len(nodes) - 1

    def trace(tree, i: int) -> list[np.ndarray]:
        nodes, parents = tree
        out = []
        while i >= 0:
            out.append(nodes[i])
            i = parents[i]
        return out[::-1]

    grow, other, swapped = trees[0], trees[1], False
    while checks[0] < PLAN_CHECKS and time.process_time() - t0 < PLAN_TIME:
        status, i = extend(grow, lo + rng.random(len(a)) * (hi - lo))
        if status != "trapped":
            target = grow[0][i]
            status2, j = "advanced", -1
            while status2 == "advanced":
                status2, j = extend(other, target)
            if status2 == "reached":
                first, second = (trace(grow, i), trace(other, j)) if not swapped else (trace(other, j), trace(grow, i))
                path = first + second[::-1][1:]
                path[0], path[-1] = a, b
                return path
        grow, other, swapped = other, grow, not swapped
    return None


def shortcut(world, arm: str, path: list[np.ndarray], allow: Allow) -> list[np.ndarray]:
    """Deterministic string pulling: from each kept waypoint jump to the farthest one the straight
    line reaches freely."""
    out = [path[0]]
    i = 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and _segment_hit(world, arm, path[i], path[j], allow) is not None:
            j -= 1
        out.append(path[j])
        i = j
    return out


def densify(path: list[np.ndarray], max_step: float) -> list[np.ndarray]:
    """Slices along `path` (its first point excluded), no joint moving more than `max_step`."""
    out: list[np.ndarray] = []
    for a, b in zip(path, path[1:]):
        n = max(1, int(math.ceil(float(np.max(np.abs(b - a))) / max_step - 1e-9)))
        out += [a + (b - a) * (i / n) for i in range(1, n + 1)]
    return out


# -- poses along a fixed path (Cartesian legs, base slices) ------------------------------------------------
def check_arm_slices(world, arm: str, qs: list[np.ndarray], allow: Allow, what: str) -> None:
    """Raise NoPath if any of the given arm configurations touches what `allow` forbids."""
    t0 = time.process_time()
    with scope(world):
        for q in qs:
            _at(world, arm, q)
            hit = contact(world, allow)
            if hit:
                raise NoPath(f"the {obstacle(hit, arm)} is in the way ({what}): {hit}")
    STATS.add("cartesian", time.process_time() - t0, _length(qs), _length(qs), False)


def check_base_slices(world, poses: list[tuple[float, float, float]], arms: dict[str, np.ndarray],
                      allow: Allow, what: str) -> None:
    """Raise NoPath if the robot, arms at `arms`, touches anything at any of the base poses."""
    t0 = time.process_time()
    with scope(world):
        for a, q in arms.items():
            world.robot.set_arm_q(a, q)
        for x, y, yaw in poses:
            world.robot.set_base(x, y, yaw)
            world.follow_held()
            hit = contact(world, allow)
            if hit:
                raise NoPath(f"no free path for the base ({what}): the {obstacle(hit)} is in the way: {hit}")
    length = sum(math.dist(a[:2], b[:2]) for a, b in zip(poses, poses[1:]))
    STATS.add("base", time.process_time() - t0, length, length, False)


def free_ik(world, arm: str, pos, quat, allow: Allow, *, q_seed, what: str) -> np.ndarray | None:
    """An IK answer for the tool at `pos` (`quat`, None: pointing down) that touches nothing `allow`
    forbids: the nearest to `q_seed` first, then the others IK finds. None: unreachable.
    Raises NoPath naming the obstacle when every answer touches something."""
    from executive.hw import ik
    robot = world.robot
    q = robot.solve_ik(arm, pos, quat, q_seed=q_seed)
    if q is None:
        return None
    hit = free(world, arm, q, allow)
    if hit is None:
        return q
    lo, hi = robot.joint_limits(arm)
    lo, hi = np.where(np.isfinite(lo), lo, -math.pi), np.where(np.isfinite(hi), hi, math.pi)
    rng = np.random.default_rng(world.seed + 17)  # seeded: the same state gives the same answer
    seeds = [robot.home_q(arm)] + [rng.uniform(lo, hi) for _ in range(6)]
    for s in seeds:
        for w in (ik.ELBOW_DROP_COST, 0.0):
            q2 = robot.solve_ik(arm, pos, quat, q_seed=s, elbow_weight=w)
            if q2 is not None and free(world, arm, q2, allow) is None:
                return q2
    raise NoPath(f"the {obstacle(hit, arm)} is in the way ({what}): {hit}")


def free_path(world, arm: str, path: list[np.ndarray], allow: Allow = NOTHING) -> bool:
    """Whether the arm moves along `path` (waypoints, checked in between) touching nothing forbidden."""
    with scope(world):
        return all(_segment_hit(world, arm, np.asarray(a, float), np.asarray(b, float), allow) is None
                   for a, b in zip(path, path[1:]))
