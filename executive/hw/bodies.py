"""PyBullet bodies for a scenario's fixtures and movable objects, built from primitive shapes.

Every body is created up front (DESIGN: restoring a state after adding a body fails), so a world
never adds or removes bodies after construction; undo and resets only move them.
"""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as p

from executive.hw import refrigerator
from executive.scenario import Fixture, MovableObject

#: how far a peg's visual rod rises above its pad
PEG_ROD_HEIGHT = 0.13
PEG_ROD_RADIUS = 0.007


@dataclass
class FixtureBody:
    spec: Fixture
    body: int
    bottom: float  # z of the fixture's underside
    top: float  # z of the surface things rest on (bins: the inner floor)
    #: a refrigerator: the articulated body (cabinet, hinged door, handle); `body` is its cabinet
    fridge: refrigerator.Refrigerator | None = None

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def half_x(self) -> float:
        return self.spec.size[0] / 2

    @property
    def half_y(self) -> float:
        return self.spec.size[1] / 2

    @property
    def inner_margin(self) -> float:
        """How far inside the footprint things can stand (a bin's or a refrigerator's walls)."""
        if self.spec.kind == "bin":
            return self.spec.wall
        return refrigerator.WALL if self.fridge is not None else 0.0

    def contains_xy(self, x: float, y: float, shrink: float = 0.0) -> bool:
        cx, cy = self.spec.position
        return abs(x - cx) <= self.half_x - shrink and abs(y - cy) <= self.half_y - shrink


@dataclass
class ObjectBody:
    spec: MovableObject
    body: int

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def height(self) -> float:
        return self.spec.size[2]

    @property
    def footprint(self) -> tuple[float, float]:
        return self.spec.size[0], self.spec.size[1]


def _box(client: int, half: tuple[float, float, float], colour) -> tuple[int, int]:
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=colour, physicsClientId=client)
    return col, vis


def build_fixture(client: int, spec: Fixture, below_top: float) -> FixtureBody:
    """Create one fixture standing on a surface whose top is at z = `below_top`."""
    sx, sy, sz = spec.size
    x, y = spec.position
    bottom = below_top
    if spec.kind == "bin":
        w = spec.wall
        halves = [(sx / 2, sy / 2, w / 2),  # floor
                  (w / 2, sy / 2, sz / 2), (w / 2, sy / 2, sz / 2),
                  (sx / 2, w / 2, sz / 2), (sx / 2, w / 2, sz / 2)]
        frames = [(0, 0, -sz / 2 + w / 2), (sx / 2 - w / 2, 0, 0), (-sx / 2 + w / 2, 0, 0),
                  (0, sy / 2 - w / 2, 0), (0, -sy / 2 + w / 2, 0)]
        col = p.createCollisionShapeArray([p.GEOM_BOX] * 5, halfExtents=halves,
                                          collisionFramePositions=frames, physicsClientId=client)
        vis = p.createVisualShapeArray([p.GEOM_BOX] * 5, halfExtents=halves, visualFramePositions=frames,
                                       rgbaColors=[spec.colour] * 5, physicsClientId=client)
        body = p.createMultiBody(0, col, vis, [x, y, bottom + sz / 2], physicsClientId=client)
        return FixtureBody(spec, body, bottom, bottom + w)
    if spec.kind == "refrigerator":
        fridge = refrigerator.build(client, spec.size, spec.position, bottom, spec.yaw, spec.colour)
        return FixtureBody(spec, fridge.body, bottom, bottom + fridge.geometry.shelf, fridge)
    col, vis = _box(client, (sx / 2, sy / 2, sz / 2), spec.colour)
    body = p.createMultiBody(0, col, vis, [x, y, bottom + sz / 2], physicsClientId=client)
    if spec.kind == "peg":
        rod = p.createVisualShape(p.GEOM_CYLINDER, radius=PEG_ROD_RADIUS, length=PEG_ROD_HEIGHT,
                                  rgbaColor=(0.35, 0.35, 0.35, 1.0), physicsClientId=client)
        # visual only: disks are solid cylinders in this model, so the rod must not collide with them
        p.createMultiBody(0, -1, rod, [x, y, bottom + sz + PEG_ROD_HEIGHT / 2], physicsClientId=client)
    return FixtureBody(spec, body, bottom, bottom + sz)


def build_object(client: int, spec: MovableObject, position: tuple[float, float, float]) -> ObjectBody:
    sx, sy, sz = spec.size
    if spec.shape == "cylinder":
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=sx / 2, height=sz, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=sx / 2, length=sz, rgbaColor=spec.colour,
                                  physicsClientId=client)
    else:
        col, vis = _box(client, (sx / 2, sy / 2, sz / 2), spec.colour)
    body = p.createMultiBody(spec.mass, col, vis, list(position), physicsClientId=client)
    p.changeDynamics(body, -1, lateralFriction=1.0, spinningFriction=0.01, rollingFriction=0.001,
                     restitution=0.0, linearDamping=0.5, angularDamping=0.5, physicsClientId=client)
    return ObjectBody(spec, body)
