"""The simulated world: a scenario's bodies, the PR2, what is held, simulated time, snapshots.

The world is the only owner of PyBullet state. Skills ask it questions (what rests where, what is
on top) and hand it motions to run; perception (`perception.py`) reads it into a State; undo
restores a `Snapshot` taken before a step, exactly (poses to the bit, held objects, location, time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from executive.hw.bodies import FixtureBody, ObjectBody, build_fixture, build_object
from executive.hw.pr2 import PR2
from executive.scenario import Scenario

PHYSICS_DT = 1.0 / 240.0
HOME = "home"


@dataclass(frozen=True)
class Noise:
    """Opt-in, seeded imperfection for reliability work; all zero by default (deterministic truth)."""

    grasp_failure: float = 0.0  # probability that a closed gripper fails to hold the object
    misdetection: float = 0.0  # probability that perception reports an object on a wrong fixture


@dataclass
class Held:
    obj: str
    grasp: tuple[tuple[float, float, float], tuple[float, float, float, float]]  # object pose in the tool frame


@dataclass
class Snapshot:
    """Everything needed to put the world back exactly as it was."""

    bodies: dict[int, tuple[tuple[float, ...], tuple[float, ...]]]
    robot_joints: tuple[float, ...]
    robot_base: tuple[float, float, float]
    held: dict[str, Held]
    robot_at: str | None
    sim_time: float
    extra: dict = field(default_factory=dict)


class World:
    """A scenario instantiated in PyBullet (DIRECT by default, GUI on request)."""

    def __init__(self, scenario: Scenario, *, initial: dict[str, str] | None = None, seed: int = 0,
                 noise: Noise | None = None, gui: bool = False, goal: str | None = None) -> None:
        self.scenario = scenario
        self.goal_name = goal or scenario.default_goal
        scenario.goal(self.goal_name)  # validate early: an unknown goal is an input error
        self.noise = noise or Noise()
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        p.setGravity(0, 0, -9.81, physicsClientId=self.client)
        p.setTimeStep(PHYSICS_DT, physicsClientId=self.client)
        p.setPhysicsEngineParameter(deterministicOverlappingPairs=1, physicsClientId=self.client)
        floor_col = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=self.client)
        floor_vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[4, 4, 0.001], rgbaColor=(0.82, 0.82, 0.8, 1),
                                        physicsClientId=self.client)
        self.floor = p.createMultiBody(0, floor_col, floor_vis, [0, 0, 0], physicsClientId=self.client)
        self.fixtures: dict[str, FixtureBody] = {}
        for spec in self._fixture_order():
            below = self.fixtures[spec.on].top if spec.on else 0.0
            self.fixtures[spec.name] = build_fixture(self.client, spec, below)
        hx, hy, hyaw = scenario.robot.home
        self.robot = PR2(self.client, base=(hx, hy, hyaw), torso=scenario.robot.torso, seed=seed)
        self.robot.home()
        self.held: dict[str, Held] = {}
        self.robot_at: str | None = HOME
        self.objects: dict[str, ObjectBody] = {}
        placement = scenario.initial_placement(initial)
        for i, obj in enumerate(scenario.objects):
            self.objects[obj.name] = build_object(self.client, obj, (10.0 + i, 10.0, 1.0))
        self._place_initial(placement)
        self.sim_time = 0.0
        self.extra: dict = {}  # scenario-specific symbolic state (kitchens: amounts, cooking…)
        self.settle(120)
        self.sim_time = 0.0
        self._body_names = {ob.body: name for name, ob in self.objects.items()}
        self._body_names.update({fb.body: name for name, fb in self.fixtures.items()})

    # -- construction ---------------------------------------------------------------------------
    def _fixture_order(self):
        done: set[str] = set()
        pending = list(self.scenario.fixtures)
        while pending:
            progressed = False
            for spec in list(pending):
                if spec.on is None or spec.on in done:
                    done.add(spec.name)
                    pending.remove(spec)
                    progressed = True
                    yield spec
            if not progressed:
                raise ValueError(f"fixtures stand on each other in a cycle: {[f.name for f in pending]}")

    def _place_initial(self, placement: dict[str, str]) -> None:
        by_fixture: dict[str, list[str]] = {}
        for obj, fix in placement.items():
            by_fixture.setdefault(fix, []).append(obj)
        for fix, objs in by_fixture.items():
            if self.scenario.rules.stacking == "hanoi":
                objs.sort(key=lambda o: -self.scenario.object(o).rank)  # larger below smaller
            for obj in objs:
                spec = self.scenario.object(obj)
                xy = spec.position if (spec.position is not None and spec.on == fix) else None
                pos = self.rest_position(obj, fix, xy=xy)
                self.set_object_pose(obj, pos, (0, 0, 0, 1))

    # -- geometry queries -------------------------------------------------------------------------
    def object_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        pos, orn = p.getBasePositionAndOrientation(self.objects[name].body, physicsClientId=self.client)
        return np.array(pos), np.array(orn)

    def set_object_pose(self, name: str, pos, orn) -> None:
        body = self.objects[name].body
        p.resetBasePositionAndOrientation(body, list(pos), list(orn), physicsClientId=self.client)
        p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def holder_of(self, obj: str) -> str | None:
        for arm, held in self.held.items():
            if held.obj == obj:
                return arm
        return None

    def support(self, obj: str) -> str:
        """The fixture `obj` rests on or in (stacked objects report the fixture under the stack)."""
        arm = self.holder_of(obj)
        if arm is not None:
            return f"{arm} gripper"
        pos, _ = self.object_pose(obj)
        bottom = pos[2] - self.objects[obj].height / 2
        best: tuple[float, str] | None = None
        for name, fb in self.fixtures.items():
            shrink = fb.spec.wall if fb.spec.kind == "bin" else -0.01
            if fb.contains_xy(pos[0], pos[1], shrink) and fb.top <= bottom + 0.01:
                if best is None or fb.top > best[0]:
                    best = (fb.top, name)
        return best[1] if best else "floor"

    def stack(self, fixture: str) -> list[str]:
        """Objects resting on `fixture`, bottom first (by height)."""
        objs = [o for o in self.objects if self.holder_of(o) is None and self.support(o) == fixture]
        return sorted(objs, key=lambda o: self.object_pose(o)[0][2])

    def on_top_of(self, obj: str) -> list[str]:
        """Objects stacked above `obj` on the same fixture."""
        if self.holder_of(obj) is not None:
            return []
        st = self.stack(self.support(obj))
        if obj not in st:
            return []
        pos = self.object_pose(obj)[0]
        above = []
        for other in st[st.index(obj) + 1:]:
            opos = self.object_pose(other)[0]
            if math.hypot(opos[0] - pos[0], opos[1] - pos[1]) < 0.5 * max(self.objects[obj].footprint):
                above.append(other)
        return above

    def rest_position(self, obj: str, fixture: str, *, xy: tuple[float, float] | None = None,
                      ignore: set[str] = frozenset()) -> tuple[float, float, float]:
        """Where `obj` would come to rest when put on/in `fixture` (stacks on pegs, slots in bins)."""
        fb = self.fixtures[fixture]
        ob = self.objects[obj]
        others = [o for o in self.objects if o != obj and o not in ignore and self.holder_of(o) is None
                  and self._rests_on(o, fixture)]
        if xy is None:
            xy = self._free_spot(fb, ob, others)
        z = fb.top
        for other in others:
            opos = self.object_pose(other)[0]
            if abs(opos[0] - xy[0]) < (max(ob.footprint) + max(self.objects[other].footprint)) / 2 - 1e-3 and \
                    abs(opos[1] - xy[1]) < (max(ob.footprint) + max(self.objects[other].footprint)) / 2 - 1e-3:
                z = max(z, opos[2] + self.objects[other].height / 2)
        return (float(xy[0]), float(xy[1]), float(z + ob.height / 2 + 1e-4))

    def _rests_on(self, obj: str, fixture: str) -> bool:
        pos = self.object_pose(obj)[0]
        return pos[2] > -1.0 and self.support(obj) == fixture

    def _free_spot(self, fb: FixtureBody, ob: ObjectBody, others: list[str]) -> tuple[float, float]:
        cx, cy = fb.spec.position
        if fb.spec.kind == "peg":
            return (cx, cy)
        # candidate spots on a grid inside the fixture, nearest the robot's reach first
        fx, fy = ob.footprint
        inner_x = fb.half_x - (fb.spec.wall if fb.spec.kind == "bin" else 0.0) - fx / 2 - 0.005
        inner_y = fb.half_y - (fb.spec.wall if fb.spec.kind == "bin" else 0.0) - fy / 2 - 0.005
        pitch = max(fx, fy) + 0.015
        nx = max(1, int(2 * max(inner_x, 0) / pitch) + 1)
        ny = max(1, int(2 * max(inner_y, 0) / pitch) + 1)
        xs = np.linspace(cx - inner_x, cx + inner_x, nx) if nx > 1 else np.array([cx])
        ys = np.linspace(cy - inner_y, cy + inner_y, ny) if ny > 1 else np.array([cy])
        bx, by, _ = self.robot.base()
        spots = sorted(((float(x), float(y)) for x in xs for y in ys),
                       key=lambda s: (round(math.hypot(s[0] - bx - 0.55, s[1] - by), 6), s))
        if fb.spec.kind == "bin":
            spots = sorted(spots, key=lambda s: (round(math.hypot(s[0] - cx, s[1] - cy), 6), s))
        for spot in spots:
            if all(self._clear(spot, ob, o) for o in others):
                return spot
        return spots[0] if spots else (cx, cy)

    def _clear(self, spot: tuple[float, float], ob: ObjectBody, other: str) -> bool:
        opos = self.object_pose(other)[0]
        need = (max(ob.footprint) + max(self.objects[other].footprint)) / 2 + 0.01
        return abs(opos[0] - spot[0]) >= need or abs(opos[1] - spot[1]) >= need

    def station(self, name: str) -> tuple[float, float, float]:
        """The base pose from which the robot works on feature `name` (it faces +x, standing off)."""
        if name == HOME:
            return tuple(self.scenario.robot.home)  # type: ignore[return-value]
        if name in self.objects:
            arm = self.holder_of(name)
            if arm is not None:
                return self.robot.base()
            x, y = self.object_pose(name)[0][:2]
        else:
            x, y = self.fixtures[name].spec.position
        return (float(x - self.scenario.robot.standoff), float(y), 0.0)

    def obstacle_bodies(self, exclude: set[str] = frozenset()) -> list[int]:
        bodies = [fb.body for n, fb in self.fixtures.items() if n not in exclude]
        bodies += [ob.body for n, ob in self.objects.items() if n not in exclude and self.holder_of(n) is None]
        return bodies

    def body_name(self, body: int) -> str:
        return self._body_names.get(body, "floor" if body == self.floor else f"body {body}")

    # -- time and physics -------------------------------------------------------------------------
    def follow_held(self) -> None:
        """Held objects follow their tool frames (kinematic grasp)."""
        for arm, held in self.held.items():
            tpos, torn = self.robot.tool_pose(arm)
            pos, orn = p.multiplyTransforms(tpos.tolist(), torn.tolist(), held.grasp[0], held.grasp[1])
            self.set_object_pose(held.obj, pos, orn)

    def settle(self, steps: int = 48) -> None:
        """Step physics briefly so placed objects come to rest; the robot and held objects hold still."""
        q = [p.getJointState(self.robot.body, j, physicsClientId=self.client)[0]
             for j in range(p.getNumJoints(self.robot.body, physicsClientId=self.client))]
        held_bodies = [self.objects[h.obj].body for h in self.held.values()]
        for b in held_bodies:
            p.changeDynamics(b, -1, mass=0.0, physicsClientId=self.client)
        for _ in range(steps):
            p.stepSimulation(physicsClientId=self.client)
        for j, qj in enumerate(q):
            p.resetJointState(self.robot.body, j, qj, physicsClientId=self.client)
        for name, h in self.held.items():
            p.changeDynamics(self.objects[h.obj].body, -1, mass=self.objects[h.obj].spec.mass,
                             physicsClientId=self.client)
        self.follow_held()
        self.sim_time += steps * PHYSICS_DT

    # -- snapshots --------------------------------------------------------------------------------
    def snapshot(self) -> Snapshot:
        bodies = {}
        for ob in self.objects.values():
            pos, orn = p.getBasePositionAndOrientation(ob.body, physicsClientId=self.client)
            bodies[ob.body] = (tuple(pos), tuple(orn))
        n = p.getNumJoints(self.robot.body, physicsClientId=self.client)
        joints = tuple(p.getJointState(self.robot.body, j, physicsClientId=self.client)[0] for j in range(n))
        return Snapshot(bodies, joints, self.robot.base(), dict(self.held), self.robot_at, self.sim_time,
                        _copy_extra(self.extra))

    def restore(self, snap: Snapshot) -> None:
        for body, (pos, orn) in snap.bodies.items():
            p.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=self.client)
            p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self.robot.set_base(*snap.robot_base)
        for j, qj in enumerate(snap.robot_joints):
            p.resetJointState(self.robot.body, j, qj, physicsClientId=self.client)
        self.held = dict(snap.held)
        self.robot_at = snap.robot_at
        self.sim_time = snap.sim_time
        self.extra = _copy_extra(snap.extra)

    def poses(self) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
        """Every movable object's pose (for tests and physical-truth checks)."""
        return {n: tuple(map(tuple, self.object_pose(n))) for n in self.objects}  # type: ignore[misc]

    # -- goal ---------------------------------------------------------------------------------------
    def goal_unmet(self) -> list[str]:
        """The goal's requirements that do not hold in the physical world (empty = goal reached)."""
        goal = self.scenario.goal(self.goal_name)
        unmet = [f"{obj} is on {self.support(obj)}, not {fix}" for obj, fix in goal.on.items()
                 if self.support(obj) != fix]
        if self.scenario.rules.stacking == "hanoi":
            for fix in {f for f in goal.on.values()}:
                st = self.stack(fix)
                ranks = [self.scenario.object(o).rank for o in st]
                if ranks != sorted(ranks, reverse=True):
                    unmet.append(f"the stack on {fix} is not larger below smaller: {', '.join(st)}")
        return unmet

    def goal_reached(self) -> bool:
        return not self.goal_unmet()

    def close(self) -> None:
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None  # type: ignore[assignment]

    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _copy_extra(extra: dict) -> dict:
    import copy
    return copy.deepcopy(extra)
