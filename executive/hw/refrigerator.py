"""The refrigerator: an articulated PyBullet body (a hollow cabinet, a door on a revolute hinge, a handle).

Authored here from primitive boxes (no meshes, nothing copied): a URDF whose root link is the
cabinet (back, sides, roof, the solid lower part whose top is the shelf things stand on), whose
`door` link turns on the revolute `door_hinge` joint (limits 0 … DOOR_LIMIT) at the right edge of the
front face as the robot sees it, and whose `handle` link (a vertical bar on two standoffs) is fixed
to the door near its free edge. The file is written into the process's private model directory
(`pr2_model.private_file`), like the robot's.

Why articulated rather than a box with a flag: the door is a link that collides (the closed door
stands between the arm and what is inside; the open door is an obstacle beside the station), its
angle is the physical truth perception reads (`angle()`), and opening is the gripper on the handle
pulling it round the hinge (`executive/hw/door.py`).

The model is built in the fixture's frame: +x points from the robot's station into the cabinet (the
fixture's `yaw`), so the front face is at x = −depth; +y is the robot's left. World placement turns
that frame by `yaw` about the fixture's centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

from executive.hw import pr2_model as model
from executive.hw.pr2_model import Shape

WALL = 0.04            # m: cabinet walls and roof
DOOR_THICKNESS = 0.04  # m
DOOR_GAP = 0.003       # m between the closed door and the cabinet's front face
DOOR_LIMIT = 1.92      # rad (110°): the hinge's upper limit
OPEN_ANGLE = 1.66      # rad (95°): where `open` leaves the door (clear of the station)
#: perception's threshold: a door turned further than this is `open` (an arm fits through)
OPEN_THRESHOLD = math.radians(45.0)
SHELF_HEIGHT = 0.78    # m: the shelf inside (what `put … in refrigerator` stands things on)
HANDLE_HEIGHT = 1.0    # m: the handle bar's middle (shoulder height at the default torso)
HANDLE_BAR = 0.02      # m: the bar's square section (the gripper closes on it)
HANDLE_LENGTH = 0.30   # m: the bar's length
HANDLE_STANDOFF = 0.045  # m: door face → bar centre (room for the fingertips behind the bar)
HANDLE_INSET = 0.07    # m: door's free edge → bar centre
STATION_BACK = 0.05    # m: see Refrigerator.station_offset
ELBOW_SPAN = 0.75      # m: base centre → the ready pose's elbow, sideways, plus a margin


@dataclass(frozen=True)
class Geometry:
    """The cabinet's dimensions in its own frame."""

    depth: float   # half the extent along the facing direction
    width: float   # the front face's width
    height: float

    @property
    def shelf(self) -> float:
        return min(SHELF_HEIGHT, 0.45 * self.height)

    @property
    def handle_z(self) -> float:
        return min(HANDLE_HEIGHT, self.height - 0.2)

    @property
    def hinge(self) -> tuple[float, float]:
        """The hinge axis (x, y) in the cabinet frame: the door's middle plane, the face's right edge."""
        return (-self.depth - DOOR_GAP - DOOR_THICKNESS / 2, -self.width / 2)

    @property
    def handle_radius(self) -> float:
        return self.width - HANDLE_INSET


def geometry(size: tuple[float, float, float], yaw: float) -> Geometry:
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    return Geometry(depth=c * size[0] / 2 + s * size[1] / 2, width=c * size[1] + s * size[0], height=size[2])


def _rgba(colour) -> str:
    return " ".join(f"{float(v):.3g}" for v in colour)


def urdf_text(g: Geometry, colour) -> str:
    """The refrigerator as URDF text (a pure function of its geometry and colour)."""
    d, w, h, t = g.depth, g.width, g.height, WALL
    body, trim = _rgba(colour), "0.55 0.57 0.6 1"
    shell = [
        Shape("box", (t, w, h), (d - t / 2, 0, h / 2), color=body),                       # back
        Shape("box", (2 * d - t, t, h), (-t / 2, w / 2 - t / 2, h / 2), color=body),      # left side
        Shape("box", (2 * d - t, t, h), (-t / 2, -w / 2 + t / 2, h / 2), color=body),     # right side
        Shape("box", (2 * d - t, w - 2 * t, t), (-t / 2, 0, h - t / 2), color=body),      # roof
        # the solid lower part (a freezer drawer's volume); its top is the shelf
        Shape("box", (2 * d - t, w - 2 * t, g.shelf), (-t / 2, 0, g.shelf / 2), color=body),
        Shape("box", (2 * d - 2 * t, w - 2 * t, 0.002), (-t, 0, g.shelf + 0.0015), color=trim,
              collide=False),                                                             # the shelf's face
    ]
    hx, hy = g.hinge
    door_h = h - 0.02
    door = [Shape("box", (DOOR_THICKNESS, w, door_h), (0, w / 2, door_h / 2 + 0.01), color="0.85 0.85 0.88 1")]
    bar_x = -(DOOR_THICKNESS / 2 + HANDLE_STANDOFF)
    standoff_len = HANDLE_STANDOFF - HANDLE_BAR / 2
    handle = [Shape("box", (HANDLE_BAR, HANDLE_BAR, HANDLE_LENGTH), (0, 0, 0), color="0.3 0.3 0.32 1")]
    for sz in (-1, 1):
        handle.append(Shape("box", (standoff_len, HANDLE_BAR, HANDLE_BAR),
                            (HANDLE_BAR / 2 + standoff_len / 2, 0, sz * (HANDLE_LENGTH / 2 - HANDLE_BAR / 2)),
                            color="0.3 0.3 0.32 1"))
    parts = ['<?xml version="1.0"?><robot name="refrigerator">',
             model._link("cabinet", 0.0, shell),
             model._link("door", 5.0, door),
             model._joint("door_hinge", "revolute", "cabinet", "door", (hx, hy, 0.0), (0, 0, 1), (0.0, DOOR_LIMIT),
                          effort=200.0),
             model._link("handle", 0.2, handle),
             model._joint("handle_mount", "fixed", "door", "handle", (bar_x, g.handle_radius, g.handle_z))]
    parts.append("</robot>")
    return "\n".join(parts)


@dataclass
class Refrigerator:
    """The loaded body and what the rest of `hw/` asks about it."""

    client: int
    body: int
    geometry: Geometry
    centre: tuple[float, float]
    yaw: float
    hinge: int = 0   # joint index of `door_hinge` (the door link's index)
    handle: int = 1  # link index of the handle

    @property
    def links(self) -> tuple[int, ...]:
        """Every link that collides: the cabinet (-1), the door, the handle."""
        return (-1, self.hinge, self.handle)

    def angle(self) -> float:
        """The door's hinge angle (rad; 0 closed), read from PyBullet."""
        return float(p.getJointState(self.body, self.hinge, physicsClientId=self.client)[0])

    def set_angle(self, angle: float) -> None:
        """Turn the door kinematically and hold it there (a position motor, so physics steps to let
        things settle do not swing it)."""
        a = float(np.clip(angle, 0.0, DOOR_LIMIT))
        p.resetJointState(self.body, self.hinge, a, 0.0, physicsClientId=self.client)
        p.setJointMotorControl2(self.body, self.hinge, p.POSITION_CONTROL, targetPosition=a, force=500.0,
                                physicsClientId=self.client)

    def station_offset(self) -> tuple[float, float]:
        """(back, left) metres the robot's station moves from a plain fixture's: back so the ready
        pose's wrists (0.12 m ahead of the base) clear the closed door's handle, left (toward the
        handle, away from the hinge) so the ready pose's right elbow (0.71 m right of the base's
        centre) clears the door standing open at OPEN_ANGLE beside the hinge."""
        return STATION_BACK, max(0.0, ELBOW_SPAN - self.geometry.width / 2)

    def is_open(self) -> bool:
        return self.angle() >= OPEN_THRESHOLD

    # -- frames ------------------------------------------------------------------------------------
    def to_world(self, x: float, y: float) -> tuple[float, float]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.centre[0] + c * x - s * y, self.centre[1] + s * x + c * y)

    def to_local(self, x: float, y: float) -> tuple[float, float]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = x - self.centre[0], y - self.centre[1]
        return (c * dx + s * dy, -s * dx + c * dy)

    def handle_point(self, angle: float) -> tuple[float, float, float]:
        """World position of the handle bar's middle with the door at `angle`."""
        g = self.geometry
        hx, hy = g.hinge
        r, off = g.handle_radius, DOOR_THICKNESS / 2 + HANDLE_STANDOFF
        # closed, the bar is at (hinge − off along x, hinge + r along y); the door turns about +z
        ca, sa = math.cos(angle), math.sin(angle)
        lx, ly = -off, r
        x, y = hx + ca * lx - sa * ly, hy + sa * lx + ca * ly
        return (*self.to_world(x, y), g.handle_z)

    def pull_direction(self, angle: float) -> np.ndarray:
        """World unit vector from the handle bar into the door (the way a gripper holding it points)."""
        c, s = math.cos(self.yaw + angle), math.sin(self.yaw + angle)
        return np.array([c, s, 0.0])


def build(client: int, size: tuple[float, float, float], position: tuple[float, float], bottom: float, yaw: float,
          colour) -> Refrigerator:
    g = geometry(size, yaw)
    path = model.private_file("refrigerator.urdf", urdf_text(g, colour))
    body = p.loadURDF(path, [position[0], position[1], bottom], p.getQuaternionFromEuler([0, 0, yaw]),
                      useFixedBase=True, physicsClientId=client)
    fridge = Refrigerator(client, body, g, (float(position[0]), float(position[1])), float(yaw))
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, j, physicsClientId=client)
        if info[1].decode() == "door_hinge":
            fridge.hinge = j
        if info[12].decode() == "handle":
            fridge.handle = j
    fridge.set_angle(0.0)
    return fridge
