"""PyBullet bodies for a scenario's fixtures and movable objects, built from primitive shapes.

Every body is created up front (DESIGN: restoring a state after adding a body fails), so a world
never adds or removes bodies after construction; undo and resets only move them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pybullet as p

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
    door: int | None = None  # a refrigerator's door (visual only: it never blocks the robot)

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def half_x(self) -> float:
        return self.spec.size[0] / 2

    @property
    def half_y(self) -> float:
        return self.spec.size[1] / 2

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
    col, vis = _box(client, (sx / 2, sy / 2, sz / 2), spec.colour)
    body = p.createMultiBody(0, col, vis, [x, y, bottom + sz / 2], physicsClientId=client)
    if spec.kind == "refrigerator":
        fb = FixtureBody(spec, body, bottom, bottom + sz)
        fb.door = p.createMultiBody(0, -1, p.createVisualShape(
            p.GEOM_BOX, halfExtents=[DOOR_THICKNESS / 2, _face_width(spec) / 2, sz * 0.47],
            rgbaColor=(0.85, 0.85, 0.88, 1.0), physicsClientId=client), [x, y, bottom + sz / 2],
            physicsClientId=client)
        pose_door(client, fb, False)
        return fb
    if spec.kind == "peg":
        rod = p.createVisualShape(p.GEOM_CYLINDER, radius=PEG_ROD_RADIUS, length=PEG_ROD_HEIGHT,
                                  rgbaColor=(0.35, 0.35, 0.35, 1.0), physicsClientId=client)
        # visual only: disks are solid cylinders in this model, so the rod must not collide with them
        p.createMultiBody(0, -1, rod, [x, y, bottom + sz + PEG_ROD_HEIGHT / 2], physicsClientId=client)
    return FixtureBody(spec, body, bottom, bottom + sz)


DOOR_THICKNESS = 0.03


def _face_width(spec: Fixture) -> float:
    c, s = abs(math.cos(spec.yaw)), abs(math.sin(spec.yaw))
    return c * spec.size[1] + s * spec.size[0]


def pose_door(client: int, fb: FixtureBody, is_open: bool) -> None:
    """Closed: flush with the front face (the one the robot faces). Open: swung 100° about the hinge
    on the face's right edge (as the robot sees it), out of the way of the robot's station."""
    spec = fb.spec
    yaw = spec.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    depth = abs(c) * spec.size[0] / 2 + abs(s) * spec.size[1] / 2
    half_w = _face_width(spec) / 2
    x, y = spec.position
    # the face is at -depth along the robot's facing direction; "right" is the robot's -y
    fx, fy = x - (depth + DOOR_THICKNESS / 2) * c, y - (depth + DOOR_THICKNESS / 2) * s
    hx, hy = fx + half_w * s, fy - half_w * c  # hinge: the face's right edge
    angle = math.radians(100.0) if is_open else 0.0
    # door centre: from the hinge, half a width back toward the left, rotated about the hinge
    lx, ly = -half_w * s, half_w * c
    ca, sa = math.cos(-angle), math.sin(-angle)
    cx, cy = hx + ca * lx - sa * ly, hy + sa * lx + ca * ly
    z = fb.bottom + spec.size[2] / 2
    p.resetBasePositionAndOrientation(fb.door, [cx, cy, z], p.getQuaternionFromEuler([0, 0, yaw - angle]),
                                      physicsClientId=client)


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
