"""The simulated world: a scenario's bodies, the PR2, what is held, simulated time, snapshots.

The world is the only owner of PyBullet state. Skills ask it questions (what rests where, what is
on top) and hand it motions to run; perception (`perception.py`) reads it into a State; undo
restores a `Snapshot` taken before a step, exactly (poses to the bit, held objects, location, time,
and each domain's process state).

A world family's own state (the kitchen's amounts, switches, doors) is not kept here: the
scenario names its domain, and the domain hook (`domain.py`) gives the world a typed state, keeps
it up to date with simulated time (`advance()`), judges the goal fields it owns and reports its
perception features. Stacking rules are looked up by name (`rules.py`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from executive.hw import domain as domains
from executive.hw import rules
from executive.hw.bodies import FixtureBody, ObjectBody, build_fixture, build_object
from executive.hw.pr2 import PR2
from executive.hw.refrigerator import Refrigerator
from executive.scenario import Scenario, ScenarioError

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
    domain_states: dict[str, object] = field(default_factory=dict)
    doors: dict[str, float] = field(default_factory=dict)  # refrigerator → hinge angle (rad)


class World:
    """A scenario instantiated in PyBullet (DIRECT by default, GUI on request)."""

    def __init__(self, scenario: Scenario, *, initial: dict[str, str] | None = None, seed: int = 0,
                 noise: Noise | None = None, gui: bool = False, goal: str | None = None) -> None:
        self.scenario = scenario
        self.domains = domains.load(scenario)
        try:
            self.stacking = rules.rule(scenario.rules.stacking)
        except KeyError as exc:
            raise ScenarioError(f"scenario {scenario.name}: rules.stacking: {exc.args[0]}") from exc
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
        #: each domain's typed process state by domain name (snapshots deep-copy it)
        self.domain_states: dict[str, object] = {}
        self.settle(120)
        self._forget_contacts()
        self.sim_time = 0.0
        for d in self.domains:
            state = d.state(self)
            if state is not None:
                self.domain_states[d.name] = state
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
            for obj in self.stacking.initial_order(self.scenario, objs):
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

    def resting_under(self, obj: str, tol: float = 0.01) -> str | None:
        """The object `obj` rests on directly: its bottom within `tol` of that object's top and its centre
        over that object's footprint (a bowl on a plate); None when it rests on a fixture or is held."""
        if self.holder_of(obj) is not None:
            return None
        pos = self.object_pose(obj)[0]
        bottom = pos[2] - self.objects[obj].height / 2
        for other, ob in self.objects.items():
            if other == obj or self.holder_of(other) is not None:
                continue
            opos = self.object_pose(other)[0]
            top = opos[2] + ob.height / 2
            fx, fy = ob.footprint
            if abs(bottom - top) <= tol and abs(pos[0] - opos[0]) <= fx / 2 and abs(pos[1] - opos[1]) <= fy / 2:
                return other
        return None

    def resting_on_top(self, obj: str) -> list[str]:
        """The objects resting directly on `obj`'s top (what a plate carries)."""
        return sorted(o for o in self.objects if o != obj and self.resting_under(o) == obj)

    def on_top_position(self, obj: str, ref: str) -> tuple[float, float, float]:
        """Where `obj`'s centre goes to rest on the middle of `ref`'s flat top."""
        rpos = self.object_pose(ref)[0]
        top = rpos[2] + self.objects[ref].height / 2
        return (float(rpos[0]), float(rpos[1]), float(top + self.objects[obj].height / 2 + 1e-4))

    def rest_position(self, obj: str, fixture: str, *, xy: tuple[float, float] | None = None,
                      ignore: frozenset[str] | set[str] = frozenset()) -> tuple[float, float, float]:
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

    def rest_candidates(self, obj: str, fixture: str, limit: int = 8) -> list[tuple[float, float, float]]:
        """Several free resting places on `fixture`, best first (a planner tries them in turn when the
        arm cannot reach the first)."""
        fb = self.fixtures[fixture]
        ob = self.objects[obj]
        others = [o for o in self.objects if o != obj and self.holder_of(o) is None and self._rests_on(o, fixture)]
        spots = self._free_spots(fb, ob, others)[:limit]
        return [self.rest_position(obj, fixture, xy=xy) for xy in spots]

    def _free_spot(self, fb: FixtureBody, ob: ObjectBody, others: list[str]) -> tuple[float, float]:
        spots = self._free_spots(fb, ob, others)
        if spots:
            return spots[0]
        return self._all_spots(fb, ob)[0] if self._all_spots(fb, ob) else fb.spec.position

    def _all_spots(self, fb: FixtureBody, ob: ObjectBody) -> list[tuple[float, float]]:
        return self._free_spots(fb, ob, [], free_only=False)

    def _free_spots(self, fb: FixtureBody, ob: ObjectBody, others: list[str], *,
                    free_only: bool = True) -> list[tuple[float, float]]:
        cx, cy = fb.spec.position
        if fb.spec.kind == "peg":
            return [(cx, cy)]
        # candidate spots on a grid inside the fixture, nearest the robot's reach first
        fx, fy = ob.footprint
        inner_x = fb.half_x - fb.inner_margin - fx / 2 - 0.005
        inner_y = fb.half_y - fb.inner_margin - fy / 2 - 0.005
        # bins: slots a box apart; open surfaces: a fine grid, so an object can go right beside another
        pitch = max(fx, fy) + 0.015 if fb.spec.kind == "bin" else 0.025
        nx = max(1, int(2 * max(inner_x, 0) / pitch) + 1)
        ny = max(1, int(2 * max(inner_y, 0) / pitch) + 1)
        xs = np.linspace(cx - inner_x, cx + inner_x, nx) if nx > 1 else np.array([cx])
        ys = np.linspace(cy - inner_y, cy + inner_y, ny) if ny > 1 else np.array([cy])
        bx, by, byaw = self.robot.base()
        rx, ry = bx + 0.55 * math.cos(byaw), by + 0.55 * math.sin(byaw)
        spots = sorted(((float(x), float(y)) for x in xs for y in ys),
                       key=lambda s: (round(math.hypot(s[0] - rx, s[1] - ry), 6), s))
        if fb.spec.kind in ("bin", "placemat"):  # centred: a place setting is laid out around its middle
            spots = sorted(spots, key=lambda s: (round(math.hypot(s[0] - cx, s[1] - cy), 6), s))
        children = [f for f in self.fixtures.values() if f.spec.on == fb.name]
        if fb.spec.kind not in ("bin", "peg"):
            # within the arms' reach from where the robot stands first, so that it can also come back
            # for the object later (a spot deep on a stove would put the base inside the stove)
            def reachable(sp: tuple[float, float]) -> bool:
                dx, dy = sp[0] - bx, sp[1] - by
                fwd = dx * math.cos(byaw) + dy * math.sin(byaw)
                return fwd <= 0.72 and abs(-dx * math.sin(byaw) + dy * math.cos(byaw)) <= 0.25
            spots = sorted(spots, key=lambda sp: not reachable(sp))
        placed = [(self.object_pose(o)[0][:2], max(self.objects[o].footprint)) for o in others]
        mine = max(ob.footprint)
        # room for the open fingers beside an object on an open surface (a bin's slots are snug)
        gap = 0.01 if fb.spec.kind == "bin" else 0.035
        if not free_only or not spots:
            return spots
        # every spot against every placed object at once (the same float operations as one by one)
        pts = np.array(spots)
        ok = np.ones(len(spots), bool)
        if placed:
            at = np.array([xy for xy, _ in placed])
            need = (mine + np.array([m for _, m in placed])) / 2 + gap
            ok &= np.all((np.abs(at[None, :, 0] - pts[:, None, 0]) >= need) |
                         (np.abs(at[None, :, 1] - pts[:, None, 1]) >= need), axis=1)
        for c in children:
            ok &= ~_overlaps_many(pts, ob.footprint, c, 0.05)
        return [spot for spot, free in zip(spots, ok.tolist()) if free]

    def _clear(self, spot: tuple[float, float], ob: ObjectBody, other: str) -> bool:
        opos = self.object_pose(other)[0]
        need = (max(ob.footprint) + max(self.objects[other].footprint)) / 2 + 0.01
        return abs(opos[0] - spot[0]) >= need or abs(opos[1] - spot[1]) >= need

    def station(self, name: str) -> tuple[float, float, float]:
        """The base pose from which the robot works on feature `name`.

        It faces the fixture's `yaw` (an object: the yaw of the fixture it rests on) and stands
        `standoff` behind the work point: an object's centre, a small fixture's centre, or a point
        0.12 m inside the near edge of a deep one (a table, a counter, a refrigerator). A refrigerator's
        station is moved a little back and to the handle's side (`Refrigerator.station_offset`), so the
        ready pose's hands clear the closed door's handle and the elbows clear the open door.
        """
        if name == HOME:
            hx, hy, hyaw = self.scenario.robot.home
            return (hx, hy, hyaw)
        standoff = self.scenario.robot.standoff
        if name in self.objects:
            arm = self.holder_of(name)
            if arm is not None:
                return self.robot.base()
            x, y = self.object_pose(name)[0][:2]
            support = self.fixtures.get(self.support(name))
            yaw = support.spec.yaw if support is not None else 0.0
        else:
            fb = self.fixtures[name]
            yaw = fb.spec.yaw
            x, y = fb.spec.position
            c, s = math.cos(yaw), math.sin(yaw)
            depth = abs(c) * fb.half_x + abs(s) * fb.half_y
            inset = max(depth - 0.12, 0.0)
            x, y = x - inset * c, y - inset * s
            if fb.fridge is not None:  # clear of the door's handle closed and of the door open
                back, left = fb.fridge.station_offset()
                x, y = x - back * c - left * s, y - back * s + left * c
        return (float(x - standoff * math.cos(yaw)), float(y - standoff * math.sin(yaw)), float(yaw))

    def in_reach(self, name: str) -> bool:
        """Whether `name` lies in the arms' top-down work zone from where the base stands now."""
        if name in self.objects:
            if self.holder_of(name) is not None:
                return True
            x, y = self.object_pose(name)[0][:2]
        elif name in self.fixtures:
            bx, by, yaw = self.robot.base()
            for reach in (0.55, 0.65):  # the arms work on a big fixture where it lies in front of them
                if self.fixtures[name].contains_xy(bx + reach * math.cos(yaw), by + reach * math.sin(yaw), 0.04):
                    return True
            sx, sy, syaw = self.station(name)
            standoff = self.scenario.robot.standoff
            x, y = sx + standoff * math.cos(syaw), sy + standoff * math.sin(syaw)
        else:
            return False
        bx, by, yaw = self.robot.base()
        dx, dy = x - bx, y - by
        fwd = dx * math.cos(yaw) + dy * math.sin(yaw)
        side = -dx * math.sin(yaw) + dy * math.cos(yaw)
        return 0.45 <= fwd <= 0.78 and abs(side) <= 0.25

    def frame_yaw(self, fixture: str) -> float:
        fb = self.fixtures.get(fixture)
        return fb.spec.yaw if fb is not None else 0.0

    def beside_position(self, obj: str, ref: str, side: str, gap: float = 0.02) -> tuple[float, float, float]:
        """Where `obj` rests `side` ('left of' / 'right of') `ref`, on `ref`'s surface, in that surface's
        frame (its +y is left). Raises ValueError when it would leave the surface or touch something."""
        support = self.support(ref)
        fb = self.fixtures[support]
        yaw = fb.spec.yaw
        rpos = self.object_pose(ref)[0]
        # half widths along the frame's y axis (objects stand axis-aligned in the world)
        ly = (-math.sin(yaw), math.cos(yaw))

        def half_along(o: str) -> float:
            fx, fy = self.objects[o].footprint
            return abs(ly[0]) * fx / 2 + abs(ly[1]) * fy / 2

        sign = 1.0 if side == "left of" else -1.0
        d = half_along(ref) + half_along(obj) + gap
        x, y = rpos[0] + sign * d * ly[0], rpos[1] + sign * d * ly[1]
        ox, oy = self.objects[obj].footprint
        # slide along the frame's forward axis (not sideways) to keep a long object on the surface
        cx, cy = fb.spec.position
        lim_x, lim_y = fb.half_x - ox / 2, fb.half_y - oy / 2
        if abs(ly[0]) < 1e-9 and lim_x >= 0:
            x = min(max(x, cx - lim_x), cx + lim_x)
        elif abs(ly[1]) < 1e-9 and lim_y >= 0:
            y = min(max(y, cy - lim_y), cy + lim_y)
        if abs(x - fb.spec.position[0]) + ox / 2 > fb.half_x + 1e-6 or \
                abs(y - fb.spec.position[1]) + oy / 2 > fb.half_y + 1e-6:
            raise ValueError(f"there is no room {side} {ref} on {support}")
        for other in self.objects:
            if other in (obj, ref) or self.holder_of(other) is not None or self.support(other) != support:
                continue
            opos = self.object_pose(other)[0]
            px, py = self.objects[other].footprint
            if abs(opos[0] - x) < (ox + px) / 2 + 0.005 and abs(opos[1] - y) < (oy + py) / 2 + 0.005:
                raise ValueError(f"the place {side} {ref} on {support} is taken by {other}")
        z = fb.top + self.objects[obj].height / 2 + 1e-4
        return (float(x), float(y), float(z))

    def relation(self, obj: str, ref: str) -> str:
        """How `obj` lies relative to `ref` in the frame of the surface under `ref`."""
        support = self.support(ref)
        yaw = self.frame_yaw(support)
        a, b = self.object_pose(obj)[0], self.object_pose(ref)[0]
        dx, dy = a[0] - b[0], a[1] - b[1]
        fwd = dx * math.cos(yaw) + dy * math.sin(yaw)
        left = -dx * math.sin(yaw) + dy * math.cos(yaw)
        fx, fy = self.objects[ref].footprint
        if abs(fwd) < fx / 2 and abs(left) < fy / 2 and a[2] > b[2]:
            return f"on {ref}"
        if abs(left) >= abs(fwd):
            return f"{'left of' if left > 0 else 'right of'} {ref}"
        return f"{'behind' if fwd > 0 else 'in front of'} {ref}"

    def obstacle_bodies(self, exclude: frozenset[str] | set[str] = frozenset()) -> list[int]:
        bodies = [fb.body for n, fb in self.fixtures.items() if n not in exclude]
        bodies += [ob.body for n, ob in self.objects.items() if n not in exclude and self.holder_of(n) is None]
        return bodies

    # -- articulated fixtures (refrigerator doors) ---------------------------------------------------
    @property
    def doors(self) -> dict[str, Refrigerator]:
        """Every fixture with a hinged door, by name (fixed once the world is built)."""
        doors = self.__dict__.get("_doors")
        if doors is None:
            doors = self._doors = {n: fb.fridge for n, fb in self.fixtures.items() if fb.fridge is not None}
        return doors

    def door_angles(self) -> dict[str, float]:
        return {n: f.angle() for n, f in self.doors.items()}

    def set_door_angles(self, angles: dict[str, float]) -> None:
        doors = self.doors
        for n, a in angles.items():
            doors[n].set_angle(a)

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
                        {k: domains.copy_state(v) for k, v in self.domain_states.items()}, self.door_angles())

    def restore(self, snap: Snapshot) -> None:
        for body, (pos, orn) in snap.bodies.items():
            p.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=self.client)
            p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self.robot.set_base(*snap.robot_base)
        for j, qj in enumerate(snap.robot_joints):
            p.resetJointState(self.robot.body, j, qj, physicsClientId=self.client)
        self.robot.hold()  # restoring joints does not restore motor targets (DESIGN.md)
        self.set_door_angles(snap.doors)
        self.held = dict(snap.held)
        self.robot_at = snap.robot_at
        self.sim_time = snap.sim_time
        self.domain_states = {k: domains.copy_state(v) for k, v in snap.domain_states.items()}
        for d in self.domains:
            d.restored(self)
        self._forget_contacts()

    def _forget_contacts(self) -> None:
        """Drop what the physics engine remembers of past contacts, keeping every pose.

        Bullet keeps contact manifolds, and the impulses accumulated in them warm-start the next
        settle, so a world restored to a snapshot used to settle a placed object up to ~1 mm away
        from where a freshly built world puts it (a daemon reusing one world recorded poses a replay
        could not reproduce). Moving the objects apart for one step empties the manifolds; both a
        new world and a restored one then start from the same physics state: the same poses give
        the same settle, whatever happened before.
        """
        poses = {ob.body: p.getBasePositionAndOrientation(ob.body, physicsClientId=self.client)
                 for ob in self.objects.values()}
        robot = self.robot.body
        q = [p.getJointState(robot, j, physicsClientId=self.client)[0]
             for j in range(p.getNumJoints(robot, physicsClientId=self.client))]
        for i, body in enumerate(poses):
            p.resetBasePositionAndOrientation(body, [50.0 + 5.0 * i, 50.0, 50.0], [0, 0, 0, 1],
                                              physicsClientId=self.client)
        p.stepSimulation(physicsClientId=self.client)
        for body, (pos, orn) in poses.items():
            p.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=self.client)
            p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        for j, qj in enumerate(q):  # the one step must not move the robot either
            p.resetJointState(robot, j, qj, physicsClientId=self.client)

    def poses(self) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
        """Every movable object's pose (for tests and physical-truth checks)."""
        out: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {}
        for n in self.objects:
            pos, orn = self.object_pose(n)
            out[n] = (tuple(float(v) for v in pos), tuple(float(v) for v in orn))
        return out

    # -- goal ---------------------------------------------------------------------------------------
    def goal_unmet(self) -> list[str]:
        """The goal's requirements that do not hold (empty = goal reached): placements in the
        physical world, place settings, and a recipe judged from the record of what happened."""
        goal = self.scenario.goal(self.goal_name)
        unmet = []
        for d in self.domains:  # goal fields a domain owns (a recipe), judged by that domain
            for fieldname, judge in d.goals.items():
                if fieldname in goal.domain_fields():
                    unmet += judge(self, goal)
        if goal.settings is not None:
            unmet += self._settings_unmet(goal.settings)
        unmet += [f"{obj} is on {self.support(obj)}, not {fix}" for obj, fix in goal.on.items()
                 if self.support(obj) != fix]
        unmet += self.stacking.goal_unmet(self, goal)
        return unmet

    # -- domain state ---------------------------------------------------------------------------------
    def advance(self) -> None:
        """Bring every domain's process state up to the current simulated time (before/after a step)."""
        for d in self.domains:
            d.advance(self)

    def _settings_unmet(self, settings) -> list[str]:
        unmet = []
        for fixture in settings.fixtures:
            here = [o for o in self.objects if self.holder_of(o) is None and self.support(o) == fixture]
            for kind in settings.each:
                n = sum(1 for o in here if self.objects[o].spec.kind == kind)
                if n != 1:
                    unmet.append(f"{fixture} holds {n} {kind}{'s' if n != 1 else ''}, not 1")
            anchor_kind = settings.each[0]
            anchor = next((o for o in here if self.objects[o].spec.kind == anchor_kind), None)
            for kind, relation in settings.layout.items():
                item = next((o for o in here if self.objects[o].spec.kind == kind), None)
                if item is None or anchor is None:
                    continue  # already reported as a missing item
                now = self.relation(item, anchor)
                if now != f"{relation} {anchor}":
                    unmet.append(f"{item} lies {now} on {fixture}, not {relation} {anchor}")
        return unmet

    def goal_reached(self) -> bool:
        return not self.goal_unmet()

    def close(self) -> None:
        """Disconnect once (closing twice is harmless: the client id is forgotten as -1)."""
        if self.client >= 0 and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = -1

    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _overlaps_many(spots: np.ndarray, footprint: tuple[float, float], fb: FixtureBody, gap: float) -> np.ndarray:
    """Whether an object at each of `spots` (n × 2) would stand on, or within `gap` of, fixture `fb`
    (a board on a table)."""
    cx, cy = fb.spec.position
    return (np.abs(spots[:, 0] - cx) < fb.half_x + footprint[0] / 2 + gap) & \
        (np.abs(spots[:, 1] - cy) < fb.half_y + footprint[1] / 2 + gap)

